// `batch` on an archive of 8 synthetic sessions (4 trials each: 120 + 3 x 300 frames, 15
// segments), every session solved (--force), with 1 and with 2 threads in all (-j): what -j buys.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "batch.h"
#include "mocap_io/segment_map.h"
#include "mocap_io/trc.h"
#include "synthetic_session.h"

namespace {

namespace fs = std::filesystem;

const fs::path& Archive() {
  static const fs::path root = [] {
    const fs::path dir = fs::temp_directory_path() / "mocaptopo_batch_bench";
    fs::remove_all(dir);
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const fs::path folder = dir / "archive" / ("subject" + std::to_string(seed));
      fs::create_directories(folder);
      const app::SyntheticSession session = app::MakeSyntheticSession(seed);
      for (const auto& trial : session.trials) {
        std::ofstream out(folder / (trial.name + ".trc"));
        mocap::WriteTrc(out, trial.markers.recording, trial.name + ".trc");
      }
      std::ofstream map(folder / "segments.json");
      mocap::WriteSegmentMap(map, session.map);
    }
    return dir;
  }();
  return root;
}

void BM_Batch(benchmark::State& state) {
  app::BatchOptions options;
  options.root = (Archive() / "archive").string();
  options.output = (Archive() / ("out-j" + std::to_string(state.range(0)))).string();
  options.jobs = static_cast<int>(state.range(0));
  options.force = true;
  for (auto _ : state) {
    const app::BatchResult result = app::RunBatch(options);
    if (!result.AllDone()) state.SkipWithError("a session failed");
  }
  state.SetItemsProcessed(state.iterations() * 8);  // sessions
}
BENCHMARK(BM_Batch)->ArgName("jobs")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
