#include "found_segments.h"

#include <cmath>

#include <spdlog/spdlog.h>

namespace app {
namespace {

const char* SpreadUnit(const pipeline::SegmentFindingOptions& options) {
  return options.rigidity_mm > 0.0 ? "mm" : "noise floors";
}

}  // namespace

std::vector<CLI::Option*> AddSegmentFindingOptions(CLI::App* cmd, pipeline::SegmentFindingOptions& options,
                                                   const std::string& context) {
  std::vector<CLI::Option*> added;
  added.push_back(cmd->add_option("--min-markers", options.min_markers,
                  "Fewest markers a segment may have: smaller rigid groups are left out and listed" + context)
      ->capture_default_str()
      ->check(CLI::Range(1, 1000)));
  added.push_back(cmd->add_option("--segments-count", options.segments_count,
                  "Split into exactly this many groups (before those under --min-markers are left out) instead "
                  "of as many as the rigidity test finds" + context)
      ->check(CLI::Range(2, 100000)));
  auto* rigidity = cmd->add_option(
      "--rigidity", options.rigidity,
      "How far a rigid group's pairs may vary their distance, in noise floors: the 90th percentile of "
      "its pairs' spreads (the standard deviation of a pair's distance over time), each pair measured "
      "in its markers' own floor (a marker's third-smallest spread to another). Larger merges more: "
      "skin markers that slide may want 1.5-2" + context);
  rigidity->capture_default_str()->check(CLI::PositiveNumber);
  added.push_back(rigidity);
  added.push_back(cmd->add_option("--rigidity-mm", options.rigidity_mm,
                                  "The same threshold in millimetres, for every pair alike, instead of --rigidity" + context)
                      ->check(CLI::PositiveNumber)
                      ->excludes(rigidity));
  return added;
}

pipeline::FoundSegments FindTrialSegments(const std::vector<pipeline::Trial>& trials,
                                          const pipeline::SegmentFindingOptions& options) {
  std::vector<const mocap::MarkerRecording*> recordings;
  std::string names;
  for (const pipeline::Trial& trial : trials) {
    recordings.push_back(&trial.recording);
    names += (names.empty() ? "" : ", ") + trial.name;
  }
  try {
    return pipeline::FindSegments(recordings, options);
  } catch (const pipeline::SolveError& e) {
    // Named as the solve names a trial's faults, so that a user with many files knows which.
    throw pipeline::SolveError(e.kind(), names + ": " + e.what());
  }
}

nlohmann::ordered_json FoundSegmentsJson(const pipeline::FoundSegments& found,
                                         const pipeline::SegmentFindingOptions& options,
                                         const std::vector<std::string>& inputs) {
  nlohmann::ordered_json segments = nlohmann::ordered_json::object(), spread = nlohmann::ordered_json::object();
  for (size_t s = 0; s < found.map.segments.size(); ++s) {
    segments[found.map.segments[s].name] = found.map.segments[s].labels;
    spread[found.map.segments[s].name] = found.spread[s];
  }
  nlohmann::ordered_json left_out = nlohmann::ordered_json::array();
  for (const auto& m : found.left_out) left_out.push_back({{"label", m.label}, {"reason", m.reason}});
  return {{"segments", segments},
          {"left_out", left_out},
          {"found",
           {{"from", inputs},
            {"frames", found.frames},
            {"count_from", options.segments_count > 0 ? "--segments-count" : "rigidity test"},
            {"rigidity", found.rigidity},
            {"spread_unit", SpreadUnit(options)},
            {"noise_floor_mm", found.noise_floor_mm},
            {"spread", spread},
            {"eigengap_segments", found.eigengap_segments},
            {"weakest_parting",
             {{"segments", {found.weakest_parting.a, found.weakest_parting.b}},
              {"z", std::isnan(found.weakest_parting.z) ? nlohmann::ordered_json() : nlohmann::ordered_json(found.weakest_parting.z)}}},
            {"min_markers", options.min_markers}}}};
}

void LogFoundSegments(const pipeline::FoundSegments& found, const pipeline::SegmentFindingOptions& options) {
  spdlog::info("{} segments found from the motion of {} frames (rigidity {:.3g} {}, noise floor {:.2f} mm; the "
               "eigengap would give {})",
               found.map.segments.size(), found.frames, found.rigidity, SpreadUnit(options), found.noise_floor_mm,
               found.eigengap_segments);
  for (size_t s = 0; s < found.map.segments.size(); ++s) {
    std::string labels;
    for (const auto& label : found.map.segments[s].labels) labels += (labels.empty() ? "" : " ") + label;
    spdlog::info("  {}: {} markers, spread {:.3g}: {}", found.map.segments[s].name, found.map.segments[s].labels.size(),
                 found.spread[s], labels);
  }
  for (const auto& m : found.left_out) spdlog::warn("marker {} left out: {}", m.label, m.reason);
  const auto& parting = found.weakest_parting;
  if (parting.z < kWeakPartingZ) {
    spdlog::warn("the motion barely parts segments {} and {}: rigid fits of the two beat one rigid body's by only "
                 "{:.1f} standard deviations of what noise alone gives (below {:.0f}, segments found from virtual "
                 "markers were often mixed), so their markers may be one segment's or mixed between them; trials "
                 "that turn the two against each other, or less noise, decide it",
                 parting.a, parting.b, parting.z, kWeakPartingZ);
  }
  // Measured on virtual-marker sessions at 1 mm noise (docs/method.md): from 141 frames, the
  // chest and shoulders, which turn little against each other, were told apart in 4 of 30; from
  // 1 200 frames or more, in all but one of 90.
  if (found.frames < 500) {
    spdlog::warn("segments found from only {} frames: segments that turn little against each other may be merged "
                 "or mixed; give more trials of the session",
                 found.frames);
  }
  size_t placed = 0;
  for (const auto& s : found.map.segments) placed += s.labels.size();
  // Measured on 01_01.c3d: at the default 1.1, 21 of its 42 skin markers are left out; at 2, 4.
  if (options.rigidity_mm <= 0.0 && 4 * found.left_out.size() > placed + found.left_out.size()) {
    spdlog::warn("{} of {} markers are left out: markers on skin slide against each other more than the noise "
                 "floors allow at --rigidity {:.3g}; try --rigidity 2",
                 found.left_out.size(), placed + found.left_out.size(), options.rigidity);
  }
}

}  // namespace app
