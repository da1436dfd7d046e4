// `mocaptopo segments INPUT... -o MAP.json`: the rigid segments of unlabelled (or unmapped)
// markers, found from their motion, written as a segment map that skeleton and batch take.
#include <spdlog/spdlog.h>

#include "commands.h"
#include "found_segments.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/io_error.h"
#include "session_files.h"

namespace app {
namespace {

struct SegmentsArgs {
  std::vector<std::string> inputs;
  std::string output;
  pipeline::SegmentFindingOptions finding;
};

int RunSegments(const SegmentsArgs& args) {
  std::vector<pipeline::Trial> trials;
  try {
    mocap::CheckWritable(args.output);
    mocap::CheckNotAnInput(args.output, args.inputs);
    trials = ReadTrials(args.inputs);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  pipeline::FoundSegments found;
  try {
    found = FindTrialSegments(trials, args.finding);
  } catch (const pipeline::SolveError& e) {
    spdlog::error("{}", e.what());
    return e.kind() == pipeline::SolveError::Kind::kTooLittleMotion ? kExitTooLittle : kExitBadInput;
  }
  LogFoundSegments(found, args.finding);
  try {
    const nlohmann::ordered_json json = FoundSegmentsJson(found, args.finding, args.inputs);
    mocap::WriteFileAtomically(args.output, [&](std::ostream& out) { out << json.dump(2) << "\n"; });
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  spdlog::info("segment map -> {}", args.output);
  return kExitOk;
}

}  // namespace

void AddSegmentsCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<SegmentsArgs>();
  CLI::App* cmd = cli.add_subcommand("segments", "Find the rigid segments of markers from their motion (no labels needed)");
  cmd->footer(
      "Markers that keep their distances to each other lie on one rigid segment (Kirk, O'Brien & Forsyth 2005). "
      "Each pair's spread, the standard deviation of its distance over the frames both are seen in, is "
      "taken over every input (the trials of one session: the same markers, matched by label), so two "
      "segments locked in one trial and moving in another come apart. The markers are split by normalised "
      "cuts of the pairs' affinity until every group is rigid (--rigidity), then groups whose union is "
      "still rigid are merged. Segments are named S1, S2, ... largest first. Markers on no segment (one "
      "that keeps its distance to no other, a group under --min-markers) are left out, listed and logged. "
      "A C3D's points that are a model's output rather than markers (Plug-in Gait's angles, forces, moments "
      "and powers, which its POINT type parameters name; 'info' lists them) take no part.\n\n"
      "The map is JSON as --segments takes it, with \"left_out\" and \"found\" (the threshold, the noise "
      "floor, each segment's spread, the count the eigengap of the affinity would give) beside it. Exit "
      "3 when fewer than two segments move against each other.\n\n"
      "Examples:\n  mocaptopo segments Dance.c3d -o dance.segments.json\n"
      "  mocaptopo segments walk.c3d rom.c3d -o subject.segments.json && mocaptopo skeleton walk.c3d rom.c3d "
      "--segments subject.segments.json -o out/\n"
      "  mocaptopo skeleton walk.c3d --segments auto -o walk.bvh   (the same in one step)");
  cmd->add_option("INPUT", args->inputs, "Marker recordings (C3D or TRC): one trial, or a session's trials")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "The segment map to write (JSON)")->required();
  AddSegmentFindingOptions(cmd, args->finding);
  cmd->callback([args, exit_code] { *exit_code = RunSegments(*args); });
}

}  // namespace app
