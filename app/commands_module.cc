// The commands that need the solver, assimp or OpenMP, as the module the program loads when one
// of them runs (main.cc): `info` starts without their libraries.
#include "commands.h"
#include "mocaptopo_version.h"

extern "C" __attribute__((visibility("default"))) void mocaptopo_add_commands(CLI::App* cli, int* exit_code) {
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
}
