#include "pipeline/segment_points.h"

namespace pipeline {
namespace {

// One track a segment, frame by frame, each present marker made into a point by `point`.
template <typename Track, typename MakePoint>
std::vector<Track> Tracks(const mocap::MarkerRecording& recording,
                          const mocap::ResolvedSegments& segments, MakePoint point) {
  std::vector<Track> result;
  for (const auto& segment : segments.segments) {
    Track track{segment.name, {}};
    track.frames.resize(recording.NumFrames());
    for (size_t t = 0; t < recording.NumFrames(); ++t) {
      for (const size_t p : segment.points) {
        if (recording.Present(t, p)) {
          track.frames[t].emplace_back(point(t, p));
        } else {
          track.frames[t].emplace_back(std::nullopt);
        }
      }
    }
    result.push_back(std::move(track));
  }
  return result;
}

}  // namespace

std::vector<topo::SegmentPoints2d> SegmentPointsInPlane(const mocap::MarkerRecording& recording,
                                                        const mocap::ResolvedSegments& segments,
                                                        std::pair<int, int> axes) {
  return Tracks<topo::SegmentPoints2d>(recording, segments, [&](size_t t, size_t p) {
    return Eigen::Vector2d(recording.At(t, p, axes.first), recording.At(t, p, axes.second));
  });
}

std::vector<topo::SegmentPoints3d> SegmentMarkers(const mocap::MarkerRecording& recording,
                                                  const mocap::ResolvedSegments& segments) {
  return Tracks<topo::SegmentPoints3d>(recording, segments, [&](size_t t, size_t p) {
    return Eigen::Vector3d(recording.At(t, p, 0), recording.At(t, p, 1), recording.At(t, p, 2));
  });
}

}  // namespace pipeline
