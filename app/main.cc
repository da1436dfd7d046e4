// mocaptopo: recovers the articulated topology of a moving body from its rigid segments' motion.
#include <malloc.h>

#include <string>
#include <string_view>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "module_symbol.h"
#include "mocaptopo_version.h"

namespace {

// The subcommand: the first argument that is not a flag (the program's own flags take no value).
std::string_view Subcommand(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    if (argv[k][0] != '-') return argv[k];
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  // Freed buffers stay in the heap for the next ones rather than going back to the kernel: glibc
  // maps large blocks afresh each time, and every fresh page faults in again, which on this VM was
  // a fifth of `skeleton`'s time (issue #14). Peak memory is what the largest step holds either way.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App cli{
      "mocaptopo: which rigid segments of a moving body are jointed to which.\n"
      "Taycher, Fisher & Darrell, \"Recovering Articulated Model Topology from Observed Rigid "
      "Motion\", NIPS 2002."};
  cli.require_subcommand(1);
  cli.fallthrough();  // -v and -q work after the subcommand too
  int verbosity = 0;
  bool quiet = false;
  cli.add_flag("-v,--verbose", verbosity, "More log output (repeat for debug detail)");
  cli.add_flag("-q,--quiet", quiet, "Only errors");

  // Logging goes to stderr so that standard output stays the command's own.
  auto logger = spdlog::stderr_color_mt("mocaptopo");
  logger->set_pattern("%^[%l]%$ %v");
  spdlog::set_default_logger(logger);
  cli.parse_complete_callback([&] {
    spdlog::set_level(quiet            ? spdlog::level::err
                      : verbosity >= 2 ? spdlog::level::trace
                      : verbosity == 1 ? spdlog::level::debug
                                       : spdlog::level::info);
  });

  int exit_code = app::kExitOk;
  app::AddInfoCommand(cli, &exit_code);
  // `info` runs without the module, whose libraries (the solver's, assimp's) would be most of its
  // time (issue #14); anything else, --help included, has every command.
  if (Subcommand(argc, argv) != "info") {
    // The module app/CMakeLists.txt builds: every other command.
    std::string why, module;
    const auto add_commands = reinterpret_cast<const char* (*)(const char*, CLI::App*, int*)>(
        app::ModuleSymbol(MOCAPTOPO_COMMANDS_MODULE, "mocaptopo_add_commands_of", why, &module));
    if (add_commands == nullptr) {
      spdlog::error("mocaptopo: cannot load its commands module: {}", why);
      return app::kExitBadInput;
    }
    if (const char* other = add_commands(MOCAPTOPO_VERSION, &cli, &exit_code)) {
      spdlog::error("mocaptopo {}: its commands module {} is of version {}: run the program of that build, or "
                    "copy this program's own module beside it",
                    MOCAPTOPO_VERSION, module, other);
      return app::kExitBadInput;
    }
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" that succeed; every other one is a usage error.
    return cli.exit(e) == 0 ? app::kExitOk : app::kExitUsage;
  }
  return exit_code;
}
