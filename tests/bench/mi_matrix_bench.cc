// The MI matrix (all pairs of segments, Eqs. 10-16) for N segments over F frames, and the pose
// fits that feed it.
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
  for (auto _ : state) benchmark::DoNotOptimize(topo::MutualInformationMatrix(tracks));
  state.counters["segments"] = static_cast<double>(state.range(0));
  state.counters["frames"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_MutualInformationMatrix)
    ->ArgsProduct({{10, 20}, {200, 1000}})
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


