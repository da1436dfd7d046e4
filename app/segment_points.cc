#include "segment_points.h"

#include <spdlog/spdlog.h>

namespace app {

std::vector<topo::SegmentPoints2d> SegmentPoints(const mocap::MarkerRecording& recording,
                                                 const mocap::SegmentMap& map) {
  const mocap::ResolvedSegments resolved = mocap::ResolveSegments(map, recording, 2);
  for (const std::string& name : resolved.dropped) {
    spdlog::warn("segment {} left out: a pose needs at least 2 of its markers", name);
  }
  if (!resolved.unknown.empty()) {
    spdlog::info("{} labels in no segment ignored", resolved.unknown.size());
  }
  std::vector<topo::SegmentPoints2d> result;
  for (const auto& segment : resolved.segments) {
    topo::SegmentPoints2d points{segment.name, {}};
    points.frames.resize(recording.NumFrames());
    for (size_t t = 0; t < recording.NumFrames(); ++t) {
      for (const size_t p : segment.points) {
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
