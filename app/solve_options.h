// The options `skeleton` and `batch` share: the segment map and how the solve is done.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "mocap_io/segment_map.h"
#include "pipeline/skeleton_solve.h"

namespace app {

struct SolveArgs {
  std::string segments, markerset;  // a map file, or a built-in marker set
  std::string model = "auto", weights, root, view = "auto";
};

// --segments and --markerset (one excludes the other).
void AddSegmentMapOptions(CLI::App* cmd, SolveArgs& args);
// --model, --weights, --root, --view.
void AddSolveOptions(CLI::App* cmd, SolveArgs& args);

pipeline::SkeletonSolveOptions ToSolveOptions(const SolveArgs& args);

// The map --segments or --markerset names. Throws mocap::IoError.
mocap::SegmentMap ReadSegmentMapArgs(const SolveArgs& args);
// What names the map, for messages: "--markerset cmu41" or the map's path.
std::string SegmentMapSource(const SolveArgs& args);

}  // namespace app
