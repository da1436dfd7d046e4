#include "libtopo/topology.h"

#include "libtopo/spanning_tree.h"

namespace topo {

Topology RecoverTopology(const std::vector<PoseTrack>& tracks, const TopologyOptions& options) {
  std::vector<std::string> names;
  for (const PoseTrack& track : tracks) names.push_back(track.name);
  return TreeFromWeights(std::move(names), MutualInformationMatrix(tracks, options.mutual_information),
                         options.root);
}

Topology TreeFromWeights(std::vector<std::string> segments, Eigen::MatrixXd weights,
                         std::optional<int> root) {
  Topology topology;
  topology.segments = std::move(segments);
  topology.mi = std::move(weights);
  const auto n = static_cast<int>(topology.segments.size());
  const std::vector<UndirectedEdge> tree = MaximumSpanningTree(topology.mi);
  topology.root = root.value_or(TreeCentre(n, tree));
  for (const DirectedEdge& e : RootTree(n, tree, topology.root)) {
    topology.edges.push_back({e.parent, e.child, topology.mi(e.parent, e.child)});
  }
  return topology;
}

}  // namespace topo
