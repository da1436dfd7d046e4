// The paper's 2-D MI matrix (all pairs of segments, Eqs. 10-16) for N segments over F frames, its
// sums exact or sampled, and the pose fits that feed it.
#include <benchmark/benchmark.h>

#include "libtopo/mutual_information.h"
#include "libtopo/spm_fit.h"
#include "libtopo/synthetic_body.h"

namespace {

topo::SyntheticRecording Body(int segments, int frames) {
  return topo::SimulatePreset({"random", segments, frames, 1.0}, 1);
}

void BM_MutualInformationMatrix(benchmark::State& state) {
  const auto rec = Body(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<topo::PoseTrack> tracks;
  for (const auto& segment : rec.points) tracks.push_back(topo::FitPoseTrack(segment));
  topo::MutualInformationOptions options;
  options.entropy.method = state.range(2) ? topo::MiMethod::kSampled : topo::MiMethod::kExact;
  for (auto _ : state) benchmark::DoNotOptimize(topo::MutualInformationMatrix(tracks, options));
  state.SetLabel(std::to_string(state.range(0)) + " segments, " + std::to_string(state.range(1)) + " frames, " +
                 topo::ToString(options.entropy.method));
}
BENCHMARK(BM_MutualInformationMatrix)
    ->ArgNames({"segments", "frames", "sampled"})
    ->Args({10, 200, 0})
    ->Args({20, 1000, 0})
    ->Args({15, 4000, 0})
    ->Args({15, 4000, 1})
    ->Args({15, 20000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FitPoseTracks(benchmark::State& state) {
  const auto rec = Body(20, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& segment : rec.points) benchmark::DoNotOptimize(topo::FitPoseTrack(segment));
  }
  state.SetItemsProcessed(state.iterations() * 20 * state.range(0));  // poses fitted
}
BENCHMARK(BM_FitPoseTracks)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace


