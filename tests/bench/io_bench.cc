// Reading the largest shared C3D and BVH files (and a TRC): parse throughput in MB/s, from
// bytes already in memory so that the disk is not what is measured.
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "mocap_io/bvh.h"
#include "mocap_io/c3d.h"
#include "mocap_io/trc.h"
#include "shared_samples.h"

namespace {

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void BM_ParseC3d(benchmark::State& state, const char* file) {
  const std::string bytes = Slurp(SharedSamples() / "c3d" / file);
  if (bytes.empty()) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  for (auto _ : state) benchmark::DoNotOptimize(mocap::ParseC3d({data, bytes.size()}, file));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}
// The largest file, mostly analog samples (skipped), and one that is all 3-D points.
BENCHMARK_CAPTURE(BM_ParseC3d, FunctionalLHip, "others/FunctionalLHip.c3d")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ParseC3d, Cmu0101, "../cmu/01_01.c3d")->Unit(benchmark::kMillisecond);

void BM_ParseBvh(benchmark::State& state, const char* file) {
  const std::string text = Slurp(SharedSamples() / "bvh/bandai" / file);
  if (text.empty()) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  for (auto _ : state) benchmark::DoNotOptimize(mocap::ParseBvh(text, file));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK_CAPTURE(BM_ParseBvh, DanceShort, "dataset-1_dance-short_normal_001.bvh")->Unit(benchmark::kMillisecond);

void BM_ParseTrc(benchmark::State& state, const char* file) {
  const std::string text = Slurp(SharedSamples() / "trc" / file);
  if (text.empty()) return state.SkipWithError("shared samples not found (set MOCAP_SHARED)");
  for (auto _ : state) benchmark::DoNotOptimize(mocap::ParseTrc(text, file));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK_CAPTURE(BM_ParseTrc, Gait, "Gait.trc")->Unit(benchmark::kMillisecond);

}  // namespace
