#include "marker_topology.h"

#include "segment_points.h"

namespace app {

MarkerTopology RecoverMarkerTopology(const mocap::MarkerRecording& recording,
                                     const mocap::ResolvedSegments& segments,
                                     const std::string& root, const topo::JointFitOptions& options) {
  const std::vector<topo::SegmentPoints3d> markers = SegmentMarkers(recording, segments);
  MarkerTopology result;
  result.tracks.resize(markers.size());
#pragma omp parallel for schedule(dynamic)
  for (size_t s = 0; s < markers.size(); ++s) result.tracks[s] = topo::FitRigidTrack(markers[s]);
  result.joints = topo::JointWeights(result.tracks, options);
  std::vector<std::string> names;
  std::optional<int> root_index;
  for (const auto& t : result.tracks) {
    if (t.name == root) root_index = static_cast<int>(names.size());
    names.push_back(t.name);
  }
  result.topology = topo::TreeFromWeights(names, result.joints.weight, root_index);
  return result;
}

}  // namespace app
