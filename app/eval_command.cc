#include <iostream>
#include <set>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "mocap_io/io_error.h"
#include "topology_json.h"

namespace app {
namespace {

struct EvalArgs {
  std::string result, truth;
};

// An edge without its direction.
std::pair<std::string, std::string> Undirected(const NamedEdge& e) {
  return e.first < e.second ? e : NamedEdge{e.second, e.first};
}

int RunEval(const EvalArgs& args) {
  try {
    const std::vector<NamedEdge> result = ReadEdges(args.result);
    const std::vector<NamedEdge> truth = ReadEdges(args.truth);
    std::set<NamedEdge> found;
    for (const auto& e : result) found.insert(Undirected(e));
    size_t correct = 0;
    for (const auto& e : truth) {
      if (found.count(Undirected(e))) {
        ++correct;
      } else {
        spdlog::info("missed edge {} - {}", e.first, e.second);
      }
    }
    std::cout << correct << " / " << truth.size() << " edges correct\n";
    return kExitOk;
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
}

}  // namespace

void AddEvalCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = cli.add_subcommand("eval", "Compare a recovered topology with the true one: correct edges / total");
  cmd->footer("Compare a recovered topology with the true one: prints correct edges / total, "
              "ignoring edge direction."
      "\n\nExample:\n  mocaptopo eval tree.json truth.json");
  cmd->add_option("RESULT", args->result, "Topology JSON written by 'topology --json'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("TRUTH", args->truth,
                  R"(True edges: {"edges": [{"parent": a, "child": b}, ...]} or [[a, b], ...])")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->callback([args, exit_code] { *exit_code = RunEval(*args); });
}

}  // namespace app
