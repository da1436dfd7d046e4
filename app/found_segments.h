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

// The segments of a trial or of a session's trials. Throws pipeline::SolveError.
pipeline::FoundSegments FindTrialSegments(const std::vector<pipeline::Trial>& trials,
                                          const pipeline::SegmentFindingOptions& options);

// The map as ReadSegmentMap reads it ({"segments": {...}}) with what it was found from beside it:
// "left_out" ([{"label", "reason"}]) and "found" (threshold, noise floor, each segment's spread,
// the eigengap's count, frames, inputs).
nlohmann::ordered_json FoundSegmentsJson(const pipeline::FoundSegments& found,
                                         const pipeline::SegmentFindingOptions& options,
                                         const std::vector<std::string>& inputs);

// Logs the segments (one line each), the markers left out and why, at info level.
void LogFoundSegments(const pipeline::FoundSegments& found, const pipeline::SegmentFindingOptions& options);

}  // namespace app
