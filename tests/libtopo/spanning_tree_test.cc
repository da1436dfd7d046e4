#include "libtopo/spanning_tree.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace topo {
namespace {

TEST(SpanningTree, MaximumTreeOfHandMadeWeights) {
  // Heavy edges 0-1 (9), 1-2 (8), 1-3 (7), 3-4 (6); every other edge lighter.
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(5, 5, 1.0);
  w(0, 1) = w(1, 0) = 9;
  w(1, 2) = w(2, 1) = 8;
  w(1, 3) = w(3, 1) = 7;
  w(3, 4) = w(4, 3) = 6;
  w(0, 2) = w(2, 0) = 5;  // closes a cycle with heavier edges: must be left out
  std::vector<UndirectedEdge> edges = MaximumSpanningTree(w);
  std::sort(edges.begin(), edges.end());
  const std::vector<UndirectedEdge> expected{{0, 1}, {1, 2}, {1, 3}, {3, 4}};
  EXPECT_EQ(edges, expected);
}

TEST(SpanningTree, NegativeWeightsStillGiveTheMaximum) {
  Eigen::MatrixXd w(3, 3);
  w << 0, -1, -5, -1, 0, -2, -5, -2, 0;
  std::vector<UndirectedEdge> edges = MaximumSpanningTree(w);
  std::sort(edges.begin(), edges.end());
  EXPECT_EQ(edges, (std::vector<UndirectedEdge>{{0, 1}, {1, 2}}));
}

TEST(SpanningTree, CentreOfAPathIsItsMiddle) {
  const std::vector<UndirectedEdge> path{{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  EXPECT_EQ(TreeCentre(5, path), 2);
  const std::vector<UndirectedEdge> star{{0, 3}, {1, 3}, {2, 3}};
  EXPECT_EQ(TreeCentre(4, star), 3);
}

TEST(SpanningTree, RootTreeDirectsEveryEdgeAwayFromTheRoot) {
  const std::vector<UndirectedEdge> edges{{0, 1}, {1, 2}, {1, 3}, {3, 4}};
  const std::vector<DirectedEdge> directed = RootTree(5, edges, 3);
  ASSERT_EQ(directed.size(), 4u);
  std::vector<int> parent(5, -1);
  for (const DirectedEdge& e : directed) parent[e.child] = e.parent;
  EXPECT_EQ(parent, (std::vector<int>{1, 3, 1, -1, 3}));
  // Breadth first: a parent appears as a child before it appears as a parent.
  EXPECT_EQ(directed.front().parent, 3);
}

}  // namespace
}  // namespace topo
