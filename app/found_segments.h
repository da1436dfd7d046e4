// The segments found from the motion (pipeline::FindSegments) as the command line shows and
// writes them: `segments`, and `skeleton` / `batch` with --segments auto.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pipeline/segments_from_motion.h"
#include "pipeline/skeleton_solve.h"

namespace app {

// --min-markers, --segments-count, --rigidity, --rigidity-mm; `context` ends each one's help
// (for skeleton and batch: that they apply with --segments auto). Returns the options.
std::vector<CLI::Option*> AddSegmentFindingOptions(CLI::App* cmd, pipeline::SegmentFindingOptions& options,
                                                   const std::string& context = "");

// The segments of a trial or of a session's trials. Throws pipeline::SolveError, its message
// led by the trials' names.
pipeline::FoundSegments FindTrialSegments(const std::vector<pipeline::Trial>& trials,
                                          const pipeline::SegmentFindingOptions& options);

// The map as ReadSegmentMap reads it ({"segments": {...}}) with what it was found from beside it:
// "left_out" ([{"label", "reason"}]) and "found" (threshold, noise floor, each segment's spread,
// the eigengap's count, frames, inputs).
nlohmann::ordered_json FoundSegmentsJson(const pipeline::FoundSegments& found,
                                         const pipeline::SegmentFindingOptions& options,
                                         const std::vector<std::string>& inputs);

// Below this two-body z (FoundSegments::weakest_parting) the log warns that the motion barely
// parts two of the segments found. Chosen on the virtual-marker sessions of seeds 1-10
// (docs/method.md, "Unlabelled markers"): the 8 sessions with segments mixed had 1.5-17, the 30
// with all segments found 71 or more.
inline constexpr double kWeakPartingZ = 20.0;

// Logs the segments (one line each), the markers left out and why, at info level; warns of what
// the motion barely decides.
void LogFoundSegments(const pipeline::FoundSegments& found, const pipeline::SegmentFindingOptions& options);

}  // namespace app
