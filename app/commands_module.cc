// The commands that need the solver, assimp or OpenMP, as the module the program loads when one
// of them runs (main.cc): `info` starts without their libraries.
#include <string_view>

#include "commands.h"
#include "mocaptopo_version.h"

// Adds the commands to a program of this module's own version, and returns NULL; to a program
// of another, adds nothing and returns the module's version. A program copied out of its build
// finds the build's module of the day, whose commands would run in its name (a saved binary
// compared with a new build ran the new code).
extern "C" __attribute__((visibility("default"))) const char* mocaptopo_add_commands_of(const char* program_version,
                                                                                      CLI::App* cli, int* exit_code) {
  if (std::string_view(program_version) != MOCAPTOPO_VERSION) return MOCAPTOPO_VERSION;
  // The release and, built from a git checkout, the commit: what batch's resume keys carry.
  cli->set_version_flag("--version", MOCAPTOPO_VERSION);
  app::AddSkeletonCommand(*cli, exit_code);
  app::AddBatchCommand(*cli, exit_code);
  app::AddSegmentsCommand(*cli, exit_code);
  app::AddConvertCommand(*cli, exit_code);
  app::AddSynthCommand(*cli, exit_code);
  app::AddVirtualMarkersCommand(*cli, exit_code);
  app::AddTopologyCommand(*cli, exit_code);
  app::AddEvalCommand(*cli, exit_code);
  return nullptr;
}
