// Issue #14 asks the pose fits and joint fits to be allocation-free in their inner loops, which
// run a frame at a time: the heap allocations of each stage of the skeleton solve, and of the
// whole solve, counted by a replaced global operator new (this binary's own), may grow with their
// vectors' doublings, never with every frame.
#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libtopo/edge_alternatives.h"
#include "libtopo/joint_centre.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/skeleton_motion.h"
#include "libtopo/spm_fit.h"
#include "mocap_io/segment_map.h"
#include "pipeline/marker_topology.h"
#include "pipeline/segment_points.h"
#include "pipeline/skeleton_solve.h"
#include "synthetic_humanoid.h"
#include "virtual_markers.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// This operator new takes its memory from malloc, so free gives it back; GCC 12 at -O2 sees the
// free inlined after a call of operator new and warns of a mismatch that is none.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace app {
namespace {

template <typename F>
long Count(F&& f) {
  const long before = allocations.load();
  f();
  return allocations.load() - before;
}

// Each stage's allocations on `synth humanoid`'s clip of `frames` frames with 4 markers a segment
// (1 mm noise, 3 % of samples missing), by stage.
std::map<std::string, long> StageAllocations(size_t frames) {
  const mocap::Skeleton clip = SyntheticHumanoid(3, {frames, 120.0, {}});
  const VirtualMarkerSet set = MakeVirtualMarkers(clip, {}, 3);
  const auto segments = mocap::ResolveSegments(set.map, set.recording);
  const auto markers = pipeline::SegmentMarkers(set.recording, segments);
  std::map<std::string, long> count;
  std::vector<topo::RigidTrack> tracks;
  count["pose fits"] = Count([&] {
    for (const auto& s : markers) tracks.push_back(topo::FitRigidTrack(s));
  });
  const auto plane = pipeline::SegmentPointsInPlane(set.recording, segments, {0, 1});
  count["2-D pose fits"] = Count([&] {
    for (const auto& s : plane) topo::FitPoseTrack(s);
  });
  count["joint weights"] = Count([&] { topo::JointWeights(tracks); });
  count["bootstrap"] = Count([&] { topo::BootstrapJointWeights(tracks); });
  const pipeline::MarkerTopology recovered = pipeline::RecoverMarkerTopology(set.recording, segments);
  std::vector<topo::DirectedEdge> edges;
  for (const auto& e : recovered.topology.edges) edges.push_back({e.parent, e.child});
  topo::RecoveredSkeleton skeleton;
  count["joint fits"] = Count([&] { skeleton = topo::BuildSkeleton(recovered.tracks, edges, recovered.topology.root); });
  count["motion fit"] = Count([&] { topo::FitSkeletonMotion(skeleton, recovered.tracks, markers, {}); });
  count["whole solve"] = Count([&] { pipeline::SolveSkeleton({{"trial", set.recording, "trial"}}, set.map); });
  return count;
}

// Over each doubling of the frames, 1 000 to 2 000 and 2 000 to 4 000, a stage allocates fewer
// than 500 more: an inner loop that allocated once a frame would add 1 000 and 2 000 (the motion
// fit's solver, before it kept its scratch, added 20 a frame, the solve's markers a vector a
// segment and frame, 15, and the paper's 2-D pose fits with Ceres 209 a segment and frame).
// Growing vectors add about one allocation each a doubling: a pair's (105 pairs) or a segment's,
// 28-318 here.
TEST(InnerLoopAllocations, NoStageAllocatesAFrame) {
  const std::vector<size_t> frames = {1000, 2000, 4000};
  std::vector<std::map<std::string, long>> counts;
  for (const size_t f : frames) counts.push_back(StageAllocations(f));
  for (const auto& [stage, count] : counts[0]) {
    EXPECT_GT(count, 0) << stage << ": its outputs are allocated, so a count of none is a counter not counting";
    for (size_t d = 1; d < frames.size(); ++d) {
      EXPECT_LT(counts[d].at(stage) - counts[d - 1].at(stage), 500)
          << stage << ": " << counts[d - 1].at(stage) << " allocations over " << frames[d - 1] << " frames, "
          << counts[d].at(stage) << " over " << frames[d];
    }
  }
  EXPECT_EQ(counts[0].size(), 7u);
}

}  // namespace
}  // namespace app
