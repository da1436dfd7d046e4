// Articulated topology from segment poses: the MI graph, its maximum spanning tree and a root.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "libtopo/mutual_information.h"
#include "libtopo/pose_track.h"

namespace topo {

struct TopologyOptions {
  MutualInformationOptions mutual_information;
  // Index of the root segment; the tree's centre when unset.
  std::optional<int> root;
};

struct TopologyEdge {
  int parent = 0;
  int child = 0;
  double weight = 0.0;
};

struct Topology {
  std::vector<std::string> segments;
  Eigen::MatrixXd mi;              // rows and columns in the order of `segments`
  int root = 0;
  std::vector<TopologyEdge> edges;  // parent before child, breadth first from the root
};

// Requires at least 2 tracks, all with one pose slot per frame.
Topology RecoverTopology(const std::vector<PoseTrack>& tracks, const TopologyOptions& options = {});

// The maximum spanning tree of any symmetric weight matrix (stored in `mi`), hung from `root`
// (the tree's centre when unset). The segments of each rigid group (topo::RigidGroups: one body
// in this recording) are joined among themselves first, by their heaviest edges, so that the
// edges between bodies compete body against body.
Topology TreeFromWeights(std::vector<std::string> segments, Eigen::MatrixXd weights,
                         std::optional<int> root = std::nullopt,
                         const std::vector<std::vector<int>>& rigid_groups = {});

}  // namespace topo
