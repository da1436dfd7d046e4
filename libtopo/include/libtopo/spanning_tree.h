// The topology as the maximum spanning tree of the weight graph (Taycher et al. 2002, Section 4,
// after Chow & Liu 1968), and a root that turns it into a hierarchy.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace topo {

using UndirectedEdge = std::pair<int, int>;

// The maximum spanning tree of the complete graph whose edge (i, j) weighs weights(i, j), by
// Kruskal's algorithm (Boost.Graph). Requires a square, symmetric matrix; returns N - 1 edges.
std::vector<UndirectedEdge> MaximumSpanningTree(const Eigen::MatrixXd& weights);

// The tree's centre: the node whose height, as root, is least (the lowest index among ties).
int TreeCentre(int num_nodes, const std::vector<UndirectedEdge>& edges);

// For each tree edge, the edges that could replace it and keep a tree: those across the cut its
// removal makes (i < j in each).
std::vector<std::vector<UndirectedEdge>> ReplacementEdges(int num_nodes, const std::vector<UndirectedEdge>& tree);

// For each tree edge, its weight's margin over the best edge that could replace it (the
// heaviest non-tree edge across the cut the edge's removal makes); +infinity where none can.
std::vector<double> EdgeMargins(const Eigen::MatrixXd& weights, const std::vector<UndirectedEdge>& tree);

struct DirectedEdge {
  int parent = 0;
  int child = 0;
};

// The tree hung from `root`: each edge directed from parent to child, in breadth-first order.
// Requires a spanning tree over num_nodes nodes.
std::vector<DirectedEdge> RootTree(int num_nodes, const std::vector<UndirectedEdge>& edges,
                                   int root);

}  // namespace topo
