#include "pipeline/segment_points.h"

namespace pipeline {

std::vector<topo::SegmentPoints2d> SegmentPointsInPlane(const mocap::MarkerRecording& recording,
                                                        const mocap::ResolvedSegments& segments,
                                                        std::pair<int, int> axes) {
  std::vector<topo::SegmentPoints2d> result;
  for (const auto& segment : segments.segments) {
    topo::SegmentPoints2d& track = result.emplace_back(topo::SegmentPoints2d{segment.name, {}});
    track.frames.resize(recording.NumFrames());
    for (size_t t = 0; t < recording.NumFrames(); ++t) {
      for (const size_t p : segment.points) {
        if (recording.Present(t, p)) {
          track.frames[t].emplace_back(Eigen::Vector2d(recording.At(t, p, axes.first), recording.At(t, p, axes.second)));
        } else {
          track.frames[t].emplace_back(std::nullopt);
        }
      }
    }
  }
  return result;
}

std::vector<topo::SegmentPoints3d> SegmentMarkers(const mocap::MarkerRecording& recording,
                                                  const mocap::ResolvedSegments& segments) {
  std::vector<topo::SegmentPoints3d> result;
  for (const auto& segment : segments.segments) {
    topo::SegmentPoints3d& track = result.emplace_back(segment.name, segment.points.size());
    track.Reserve(recording.NumFrames());
    for (size_t t = 0; t < recording.NumFrames(); ++t) {
      const auto frame = track.AddFrame();
      for (size_t k = 0; k < segment.points.size(); ++k) {
        const size_t p = segment.points[k];
        if (recording.Present(t, p)) frame[k] = Eigen::Vector3d(recording.At(t, p, 0), recording.At(t, p, 1), recording.At(t, p, 2));
      }
    }
  }
  return result;
}

}  // namespace pipeline
