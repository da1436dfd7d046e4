#include "pipeline/marker_topology.h"

#include "pipeline/segment_points.h"

namespace pipeline {

std::vector<topo::RigidTrack> FitMarkerTracks(const mocap::MarkerRecording& recording,
                                              const mocap::ResolvedSegments& segments) {
  const std::vector<topo::SegmentPoints3d> markers = SegmentMarkers(recording, segments);
  std::vector<topo::RigidTrack> tracks(markers.size());
#pragma omp parallel for schedule(dynamic)
  for (size_t s = 0; s < markers.size(); ++s) tracks[s] = topo::FitRigidTrack(markers[s]);
  return tracks;
}

std::vector<std::string> SegmentNames(const std::vector<topo::RigidTrack>& tracks) {
  std::vector<std::string> names;
  for (const auto& t : tracks) names.push_back(t.name);
  return names;
}

std::optional<int> SegmentIndex(const std::vector<topo::RigidTrack>& tracks, const std::string& root) {
  for (size_t s = 0; s < tracks.size(); ++s) {
    if (tracks[s].name == root) return static_cast<int>(s);
  }
  return std::nullopt;
}

MarkerTopology RecoverMarkerTopology(const mocap::MarkerRecording& recording,
                                     const mocap::ResolvedSegments& segments,
                                     const std::string& root, const topo::JointFitOptions& options) {
  MarkerTopology result;
  result.tracks = FitMarkerTracks(recording, segments);
  result.joints = topo::JointWeights(result.tracks, options);
  result.topology =
      topo::TreeFromWeights(SegmentNames(result.tracks), result.joints.weight, SegmentIndex(result.tracks, root));
  return result;
}

}  // namespace pipeline
