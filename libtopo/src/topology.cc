#include "libtopo/topology.h"

#include <algorithm>
#include <cmath>

#include "libtopo/spanning_tree.h"

namespace topo {

Topology RecoverTopology(const std::vector<PoseTrack>& tracks, const TopologyOptions& options) {
  std::vector<std::string> names;
  for (const PoseTrack& track : tracks) names.push_back(track.name);
  return TreeFromWeights(std::move(names), MutualInformationMatrix(tracks, options.mutual_information),
                         options.root);
}

Topology TreeFromWeights(std::vector<std::string> segments, Eigen::MatrixXd weights,
                         std::optional<int> root, const std::vector<std::vector<int>>& rigid_groups) {
  Topology topology;
  topology.segments = std::move(segments);
  topology.mi = std::move(weights);
  const auto n = static_cast<int>(topology.segments.size());
  // Kruskal takes the heaviest edges first: lifting a group's own pairs above every other
  // weight joins each group whole before any edge between bodies.
  Eigen::MatrixXd ranked = topology.mi;
  if (!rigid_groups.empty()) {
    double low = 0.0, high = 0.0;
    for (const double w : ranked.reshaped()) {
      if (!std::isfinite(w)) continue;
      low = std::min(low, w);
      high = std::max(high, w);
    }
    const double lift = high - low + 1.0;
    for (const auto& group : rigid_groups) {
      for (const int i : group) {
        for (const int j : group) {
          if (i != j) ranked(i, j) += lift;
        }
      }
    }
  }
  const std::vector<UndirectedEdge> tree = MaximumSpanningTree(ranked);
  topology.root = root.value_or(TreeCentre(n, tree));
  for (const DirectedEdge& e : RootTree(n, tree, topology.root)) {
    topology.edges.push_back({e.parent, e.child, topology.mi(e.parent, e.child)});
  }
  return topology;
}

}  // namespace topo
