// The main job's stages on the largest shared marker recording, CMU 01_01.c3d (2751 frames, 41
// markers, 15 segments with the cmu41 preset): 3-D pose fits, the joint weights of every pair,
// the 3-D MI of every pair, the whole topology recovery, placing the tree's 14 joints (least
// squares, then refined by the pose noise), and fitting the skeleton's motion to the markers.
#include <benchmark/benchmark.h>

#include "libtopo/edge_alternatives.h"
#include "libtopo/joint_centre.h"
#include "libtopo/known_motion.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/skeleton_motion.h"
#include "pipeline/marker_topology.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "pipeline/rigid_bodies.h"
#include "pipeline/segment_points.h"
#include "synthetic_humanoid.h"
#include "shared_samples.h"

namespace {

struct Cmu0101 {
  mocap::MarkerRecording recording;
  mocap::ResolvedSegments segments;
};

const Cmu0101* LoadCmu0101() {
  static const Cmu0101* loaded = [] () -> Cmu0101* {
    const auto path = SharedSamples() / "cmu/01_01.c3d";
    if (!std::filesystem::exists(path)) return nullptr;
    auto* data = new Cmu0101{mocap::LoadRecording(path.string()).recording, {}};
    data->segments = mocap::ResolveSegments(mocap::SegmentMapPreset("cmu41"), data->recording);
    return data;
  }();
  return loaded;
}

std::vector<topo::RigidTrack> FitAll(const Cmu0101& data) {
  std::vector<topo::RigidTrack> tracks;
  for (const auto& segment : pipeline::SegmentMarkers(data.recording, data.segments)) {
    tracks.push_back(topo::FitRigidTrack(segment));
  }
  return tracks;
}

void BM_RigidPoseFits(benchmark::State& state) {
  const Cmu0101* data = LoadCmu0101();
  if (!data) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  for (auto _ : state) benchmark::DoNotOptimize(FitAll(*data));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(data->recording.NumFrames() * data->segments.segments.size()));
}
BENCHMARK(BM_RigidPoseFits)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_JointWeights(benchmark::State& state) {
  const Cmu0101* data = LoadCmu0101();
  if (!data) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  const auto tracks = FitAll(*data);
  for (auto _ : state) benchmark::DoNotOptimize(topo::JointWeights(tracks));
}
BENCHMARK(BM_JointWeights)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RigidMutualInformation(benchmark::State& state) {
  const Cmu0101* data = LoadCmu0101();
  if (!data) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  const auto tracks = FitAll(*data);
  topo::RigidMutualInformationOptions options;
  options.method = state.range(0) ? topo::MiMethod::kSampled : topo::MiMethod::kExact;
  for (auto _ : state) benchmark::DoNotOptimize(topo::RigidMutualInformationMatrix(tracks, options));
  state.SetLabel(state.range(0) ? "sampled" : "exact");
}
BENCHMARK(BM_RigidMutualInformation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The 3-D MI of the 15 segments of `synth humanoid`'s clip, from its known motion (exact poses),
// over 4 000 and 100 000 frames (120 Hz: half a minute and a quarter of an hour), exact (4 000
// only: it is quadratic) and sampled.
void BM_RigidMutualInformationHumanoid(benchmark::State& state) {
  const auto frames = static_cast<size_t>(state.range(0));
  const mocap::Skeleton clip = app::SyntheticHumanoid(1, {frames, 120.0, {}});
  const topo::PreparedBodies bodies = topo::PrepareKnownMotion(pipeline::KnownBodies(clip));
  topo::RigidMutualInformationOptions options;
  options.method = state.range(1) ? topo::MiMethod::kSampled : topo::MiMethod::kExact;
  for (auto _ : state) benchmark::DoNotOptimize(topo::RigidMutualInformationMatrix(bodies.tracks, options));
  state.SetLabel(std::to_string(bodies.tracks.size()) + " segments, " + topo::ToString(options.method));
}
BENCHMARK(BM_RigidMutualInformationHumanoid)
    ->Args({4000, 0})
    ->Args({4000, 1})
    ->Args({100000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The joint weights' block bootstrap (each edge's alternatives: 20 replicas of every pair) over
// the 15 segments of `synth humanoid`'s clip, 10 000 and 100 000 frames: linear in frames is 10x.
void BM_BootstrapJointWeightsHumanoid(benchmark::State& state) {
  const mocap::Skeleton clip = app::SyntheticHumanoid(1, {static_cast<size_t>(state.range(0)), 120.0, {}});
  const topo::PreparedBodies bodies = topo::PrepareKnownMotion(pipeline::KnownBodies(clip));
  for (auto _ : state) benchmark::DoNotOptimize(topo::BootstrapJointWeights(bodies.tracks));
}
BENCHMARK(BM_BootstrapJointWeightsHumanoid)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RecoverMarkerTopology(benchmark::State& state) {
  const Cmu0101* data = LoadCmu0101();
  if (!data) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  for (auto _ : state) benchmark::DoNotOptimize(pipeline::RecoverMarkerTopology(data->recording, data->segments));
}
BENCHMARK(BM_RecoverMarkerTopology)->Unit(benchmark::kMillisecond)->UseRealTime();

// The recovered tree's edges, parent to child.
std::vector<topo::DirectedEdge> TreeEdges(const pipeline::MarkerTopology& recovered) {
  std::vector<topo::DirectedEdge> edges;
  for (const auto& e : recovered.topology.edges) edges.push_back({e.parent, e.child});
  return edges;
}

void BM_BuildSkeleton(benchmark::State& state) {
  const Cmu0101* data = LoadCmu0101();
  if (!data) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  const pipeline::MarkerTopology recovered = pipeline::RecoverMarkerTopology(data->recording, data->segments);
  const std::vector<topo::DirectedEdge> edges = TreeEdges(recovered);
  for (auto _ : state) {
    benchmark::DoNotOptimize(topo::BuildSkeleton(recovered.tracks, edges, recovered.topology.root));
  }
}
BENCHMARK(BM_BuildSkeleton)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FitSkeletonMotion(benchmark::State& state) {
  const Cmu0101* data = LoadCmu0101();
  if (!data) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  const pipeline::MarkerTopology recovered = pipeline::RecoverMarkerTopology(data->recording, data->segments);
  const topo::RecoveredSkeleton built = topo::BuildSkeleton(recovered.tracks, TreeEdges(recovered), recovered.topology.root);
  const std::vector<topo::SegmentPoints3d> markers = pipeline::SegmentMarkers(data->recording, data->segments);
  for (auto _ : state) {
    state.PauseTiming();
    topo::RecoveredSkeleton skeleton = built;
    state.ResumeTiming();
    topo::FitSkeletonMotion(skeleton, recovered.tracks, markers, {});
    benchmark::DoNotOptimize(skeleton.poses);
  }
}
BENCHMARK(BM_FitSkeletonMotion)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
