// The options `skeleton` and `batch` share: the segment map and how the solve is done.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "mocap_io/segment_map.h"
#include "pipeline/segments_from_motion.h"
#include "pipeline/skeleton_solve.h"

namespace app {

// --mi, --mi-tolerance and --mi-references: how the MI's kernel sums run over the frames.
struct RigidMiArgs {
  std::string method = "sampled";
  double tolerance = topo::SampledSumOptions{}.tolerance;
  size_t references = topo::SampledSumOptions{}.most;
};

struct SolveArgs {
  // A map file ("auto": the segments found from the motion), or a built-in marker set.
  std::string segments, markerset;
  pipeline::SegmentFindingOptions finding;  // with segments == "auto"
  std::string model = "auto", weights, root, view = "auto";
  RigidMiArgs mi;  // with --weights mi
  bool AutoSegments() const { return segments == "auto"; }
};

// --segments and --markerset (one excludes the other), and the options of --segments auto.
void AddSegmentMapOptions(CLI::App* cmd, SolveArgs& args);
// --model, --weights, --mi, --mi-tolerance, --mi-references, --root, --view.
void AddSolveOptions(CLI::App* cmd, SolveArgs& args);
void AddRigidMiOptions(CLI::App* cmd, RigidMiArgs& args);
topo::RigidMutualInformationOptions ToRigidMiOptions(const RigidMiArgs& args);

pipeline::SkeletonSolveOptions ToSolveOptions(const SolveArgs& args);

// The map --segments (not auto) or --markerset names. Throws mocap::IoError.
mocap::SegmentMap ReadSegmentMapArgs(const SolveArgs& args);
// What names the map, for messages: "--markerset cmu41", the map's path, or "the segments found
// from the motion".
std::string SegmentMapSource(const SolveArgs& args);

}  // namespace app
