#include "libtopo/topology.h"

#include "libtopo/spanning_tree.h"

namespace topo {

Topology RecoverTopology(const std::vector<PoseTrack>& tracks, const TopologyOptions& options) {
  Topology topology;
  for (const PoseTrack& track : tracks) topology.segments.push_back(track.name);
  topology.mi = MutualInformationMatrix(tracks, options.mutual_information);
  const auto n = static_cast<int>(tracks.size());
  const std::vector<UndirectedEdge> tree = MaximumSpanningTree(topology.mi);
  topology.root = options.root.value_or(TreeCentre(n, tree));
  for (const DirectedEdge& e : RootTree(n, tree, topology.root)) {
    topology.edges.push_back({e.parent, e.child, topology.mi(e.parent, e.child)});
  }
  return topology;
}

}  // namespace topo
