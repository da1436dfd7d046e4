// Issue #14 asks the pose fits and joint fits to be allocation-free in their inner loops, which
// run a frame at a time: a stage's heap allocations, counted by a replaced global operator new
// (this binary's own), may grow with its outputs' doublings, never with every frame.
#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <string>

#include <gtest/gtest.h>

#include "libtopo/edge_alternatives.h"
#include "libtopo/joint_centre.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/skeleton_motion.h"
#include "mocap_io/segment_map.h"
#include "pipeline/marker_topology.h"
#include "pipeline/segment_points.h"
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
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
  count["joint weights"] = Count([&] { topo::JointWeights(tracks); });
  count["bootstrap"] = Count([&] { topo::BootstrapJointWeights(tracks); });
  const pipeline::MarkerTopology recovered = pipeline::RecoverMarkerTopology(set.recording, segments);
  std::vector<topo::DirectedEdge> edges;
  for (const auto& e : recovered.topology.edges) edges.push_back({e.parent, e.child});
  topo::RecoveredSkeleton skeleton;
  count["joint fits"] = Count([&] { skeleton = topo::BuildSkeleton(recovered.tracks, edges, recovered.topology.root); });
  count["motion fit"] = Count([&] { topo::FitSkeletonMotion(skeleton, recovered.tracks, markers, {}); });
  return count;
}

// From 1 000 frames to 2 000 a stage allocates fewer than 1 000 / 4 more: a frame's inner loop that
// allocated once would add 1 000 (the motion fit's solver, before it kept its scratch, added 20 000).
// Growing output vectors add about one allocation each a doubling (105 pairs: about 105).
TEST(InnerLoopAllocations, TheFitsAllocateNothingAFrame) {
  const std::map<std::string, long> small = StageAllocations(1000), large = StageAllocations(2000);
  for (const auto& [stage, count] : small) {
    EXPECT_LT(large.at(stage) - count, 250) << stage << ": " << count << " allocations over 1 000 frames, "
                                            << large.at(stage) << " over 2 000";
  }
}

}  // namespace
}  // namespace app
