#include "session_files.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include <Eigen/Core>
#include <spdlog/spdlog.h>

#include "libtopo/order_statistics.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"
#include "topology_json.h"

namespace app {
namespace {

// A body's markers span decimetres to metres in a frame: a hand, a small animal, a person, a
// horse. Far outside that the file's units are likely wrong (metres stored as millimetres make
// a person 1.8 mm tall), which the solve would not say: the reader's warning does.
constexpr double kLeastBodyMm = 20.0, kMostBodyMm = 50000.0;

// The median, over up to 200 frames spread over the recording, of the diagonal of the box
// around the frame's markers; NaN with no frame of two markers.
double MedianSpanMm(const mocap::MarkerRecording& r) {
  const size_t frames = r.NumFrames(), stride = std::max<size_t>(1, frames / 200);
  std::vector<double> spans;
  for (size_t f = 0; f < frames; f += stride) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    size_t seen = 0;
    for (size_t p = 0; p < r.NumPoints(); ++p) {
      if (!r.Present(f, p)) continue;
      const Eigen::Vector3d x(r.At(f, p, 0), r.At(f, p, 1), r.At(f, p, 2));
      lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
      ++seen;
    }
    if (seen >= 2) spans.push_back((hi - lo).norm());
  }
  return topo::SelectUpperMedian(spans);
}

}  // namespace

pipeline::Trial ReadTrial(const std::string& path, std::vector<std::string>* warnings) {
  mocap::LoadedRecording loaded = mocap::LoadRecording(path);
  if (loaded.format == mocap::FileFormat::kBvh || loaded.recording.dims != 3) {
    throw mocap::IoError(path, "", "a skeleton needs 3-D labelled markers (C3D or TRC); for a BVH use 'topology'");
  }
  // A model's computed angles, forces, moments and powers stored as points (Plug-in Gait's) are
  // not markers: found segments would be made of them.
  if (const size_t computed = loaded.recording.LeaveOutPoints(loaded.computed_labels); computed > 0) {
    spdlog::info("{}: {} points are a model's computed angles, forces, moments or powers (the file's POINT "
                 "type parameters), not markers: left out",
                 path, computed);
  }
  if (const double span = MedianSpanMm(loaded.recording); span < kLeastBodyMm || span > kMostBodyMm) {
    const bool small = span < kLeastBodyMm;
    const std::string& units = loaded.recording.file_units;
    loaded.warnings.push_back(
        span == 0.0 ? "its markers all sit at one point in most frames: the file may hold no positions"
                    : fmt::format("its markers span {:.3g} mm in a frame (median over frames), far {} than a body: the "
                                  "file's units ({}) may be wrong{}",
                                  span, small ? "less" : "more", units.empty() ? "unstated" : units,
                                  small ? " (metres stored as millimetres?)" : ""));
  }
  if (warnings) *warnings = std::move(loaded.warnings);
  return {std::filesystem::path(path).stem().string(), std::move(loaded.recording), path};
}

std::vector<pipeline::Trial> ReadTrials(const std::vector<std::string>& paths) {
  const std::vector<std::string> names = TrialNames(paths);
  std::vector<pipeline::Trial> trials;
  for (size_t i = 0; i < paths.size(); ++i) {
    std::vector<std::string> warnings;
    trials.push_back(ReadTrial(paths[i], &warnings));
    trials.back().name = names[i];
    for (const auto& w : warnings) spdlog::warn("{}: {}", paths[i], w);
    spdlog::info("{}: {} frames, {} markers", paths[i], trials.back().recording.NumFrames(),
                 trials.back().recording.NumPoints());
  }
  return trials;
}

std::vector<std::string> TrialNames(const std::vector<std::string>& paths, const std::vector<std::string>& reserved) {
  const auto lower = [](std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
    return text;
  };
  std::vector<std::string> names;
  std::map<std::string, int> seen;  // lower-cased name -> how many so far
  for (const std::string& name : reserved) seen[lower(name)] = 1;
  for (const std::string& path : paths) {
    const std::string stem = std::filesystem::path(path).stem().string();
    const int n = ++seen[lower(stem)];
    names.push_back(n == 1 ? stem : stem + "_" + std::to_string(n));
  }
  return names;
}

std::vector<std::string> WriteSessionOutputs(const std::string& directory, const pipeline::SkeletonSolution& solution,
                                             const nlohmann::json& report) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw mocap::IoError(directory, "", "cannot create the folder: " + error.message());
  std::vector<std::string> written;
  for (size_t i = 0; i < solution.trials.size(); ++i) {
    if (!solution.trials[i].rejected.empty()) continue;
    const std::string path = (std::filesystem::path(directory) / (solution.trials[i].name + ".bvh")).string();
    const mocap::Skeleton bvh = solution.TrialBvh(i);
    mocap::WriteFileAtomically(path, [&](std::ostream& out) { mocap::WriteBvh(out, bvh); });
    written.push_back(path);
  }
  const std::string json = (std::filesystem::path(directory) / "skeleton.json").string();
  WriteJson(json, report);
  written.push_back(json);
  return written;
}

}  // namespace app
