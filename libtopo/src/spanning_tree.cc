#include "libtopo/spanning_tree.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <queue>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/kruskal_min_spanning_tree.hpp>

namespace topo {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;

std::vector<std::vector<int>> Adjacency(int num_nodes, const std::vector<UndirectedEdge>& edges) {
  std::vector<std::vector<int>> adjacent(num_nodes);
  for (const auto& [a, b] : edges) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  return adjacent;
}

// Breadth-first distances from `source`.
std::vector<int> Depths(const std::vector<std::vector<int>>& adjacent, int source) {
  std::vector<int> depth(adjacent.size(), -1);
  std::queue<int> queue;
  depth[source] = 0;
  queue.push(source);
  while (!queue.empty()) {
    const int node = queue.front();
    queue.pop();
    for (const int next : adjacent[node]) {
      if (depth[next] < 0) {
        depth[next] = depth[node] + 1;
        queue.push(next);
      }
    }
  }
  return depth;
}

}  // namespace

std::vector<UndirectedEdge> MaximumSpanningTree(const Eigen::MatrixXd& weights) {
  const auto n = static_cast<int>(weights.rows());
  Graph graph(n);
  // Kruskal's minimum tree over negated weights is the maximum tree.
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) boost::add_edge(i, j, -weights(i, j), graph);
  }
  std::vector<Graph::edge_descriptor> tree;
  boost::kruskal_minimum_spanning_tree(graph, std::back_inserter(tree));
  std::vector<UndirectedEdge> edges;
  edges.reserve(tree.size());
  for (const auto& e : tree) {
    const auto a = static_cast<int>(boost::source(e, graph));
    const auto b = static_cast<int>(boost::target(e, graph));
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  return edges;
}

int TreeCentre(int num_nodes, const std::vector<UndirectedEdge>& edges) {
  const auto adjacent = Adjacency(num_nodes, edges);
  int best = 0, best_height = std::numeric_limits<int>::max();
  for (int node = 0; node < num_nodes; ++node) {
    const std::vector<int> depth = Depths(adjacent, node);
    const int height = *std::max_element(depth.begin(), depth.end());
    if (height < best_height) {
      best = node;
      best_height = height;
    }
  }
  return best;
}

std::vector<DirectedEdge> RootTree(int num_nodes, const std::vector<UndirectedEdge>& edges,
                                   int root) {
  const auto adjacent = Adjacency(num_nodes, edges);
  std::vector<DirectedEdge> directed;
  std::vector<bool> seen(num_nodes, false);
  std::queue<int> queue;
  seen[root] = true;
  queue.push(root);
  while (!queue.empty()) {
    const int node = queue.front();
    queue.pop();
    for (const int next : adjacent[node]) {
      if (!seen[next]) {
        seen[next] = true;
        directed.push_back({node, next});
        queue.push(next);
      }
    }
  }
  return directed;
}

std::vector<std::vector<UndirectedEdge>> ReplacementEdges(int num_nodes, const std::vector<UndirectedEdge>& tree) {
  std::vector<std::vector<UndirectedEdge>> replacements;
  for (size_t e = 0; e < tree.size(); ++e) {
    // The side of the cut that holds tree[e].first, without the edge itself.
    std::vector<UndirectedEdge> rest = tree;
    rest.erase(rest.begin() + static_cast<long>(e));
    const std::vector<int> depth = Depths(Adjacency(num_nodes, rest), tree[e].first);
    std::vector<UndirectedEdge>& across = replacements.emplace_back();
    for (int i = 0; i < num_nodes; ++i) {
      for (int j = i + 1; j < num_nodes; ++j) {
        const bool crosses = (depth[i] >= 0) != (depth[j] >= 0);
        if (crosses && !(i == std::min(tree[e].first, tree[e].second) && j == std::max(tree[e].first, tree[e].second))) {
          across.emplace_back(i, j);
        }
      }
    }
  }
  return replacements;
}

std::vector<double> EdgeMargins(const Eigen::MatrixXd& weights, const std::vector<UndirectedEdge>& tree) {
  const std::vector<std::vector<UndirectedEdge>> replacements = ReplacementEdges(static_cast<int>(weights.rows()), tree);
  std::vector<double> margins;
  for (size_t e = 0; e < tree.size(); ++e) {
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& [i, j] : replacements[e]) best = std::max(best, weights(i, j));
    margins.push_back(weights(tree[e].first, tree[e].second) - best);
  }
  return margins;
}

}  // namespace topo
