// The topology of one recording's labelled markers by the joint weights alone (no skeleton):
// the steps SolveSkeleton takes first, for the tests, benchmarks and one-clip virtual-marker
// experiments that measure the tree by itself.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libtopo/joint_centre.h"
#include "libtopo/rigid_fit.h"
#include "libtopo/topology.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"

namespace pipeline {

struct MarkerTopology {
  std::vector<topo::RigidTrack> tracks;  // one per resolved segment, in its order
  topo::PairwiseJoints joints;           // joint-centre weights of every pair
  topo::Topology topology;               // the maximum spanning tree of `joints.weight`
};

// Every resolved segment's rigid poses (FitRigidTrack), fitted in parallel, in its order.
std::vector<topo::RigidTrack> FitMarkerTracks(const mocap::MarkerRecording& recording,
                                              const mocap::ResolvedSegments& segments);

// The tracks' names, in their order.
std::vector<std::string> SegmentNames(const std::vector<topo::RigidTrack>& tracks);

// The index of the segment named `root`, if one is.
std::optional<int> SegmentIndex(const std::vector<topo::RigidTrack>& tracks, const std::string& root);

// FitMarkerTracks, then the joint weight of every pair and its tree, rooted at `root` when it
// names a segment (default "Pelvis"), else at the tree's centre.
MarkerTopology RecoverMarkerTopology(const mocap::MarkerRecording& recording,
                                     const mocap::ResolvedSegments& segments,
                                     const std::string& root = "Pelvis",
                                     const topo::JointFitOptions& options = {});

}  // namespace pipeline
