#include "segment_points.h"

#include <map>

#include <spdlog/spdlog.h>

namespace app {

std::vector<topo::SegmentPoints2d> SegmentPoints(const mocap::MarkerRecording& recording,
                                                 const mocap::SegmentMap& map) {
  std::map<std::string, size_t> index;
  for (size_t p = 0; p < recording.NumPoints(); ++p) index[recording.labels[p]] = p;
  std::vector<topo::SegmentPoints2d> result;
  for (const auto& segment : map.segments) {
    std::vector<size_t> columns;
    for (const auto& label : segment.labels) {
      const auto it = index.find(label);
      if (it == index.end()) {
        spdlog::warn("segment {}: no marker '{}' in the recording", segment.name, label);
      } else {
        columns.push_back(it->second);
      }
    }
    if (columns.size() < 2) {
      spdlog::warn("segment {} left out: a pose needs at least 2 markers, it has {}", segment.name,
                   columns.size());
      continue;
    }
    topo::SegmentPoints2d points{segment.name, {}};
    points.frames.resize(recording.NumFrames());
    for (size_t t = 0; t < recording.NumFrames(); ++t) {
      for (const size_t p : columns) {
        if (recording.Present(t, p)) {
          points.frames[t].emplace_back(Eigen::Vector2d(recording.At(t, p, 0), recording.At(t, p, 1)));
        } else {
          points.frames[t].emplace_back(std::nullopt);
        }
      }
    }
    result.push_back(std::move(points));
  }
  return result;
}

}  // namespace app
