#include "libtopo/edge_alternatives.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "libtopo/spanning_tree.h"

namespace {

bool Lists(const std::vector<topo::EdgeAlternative>& list, int a, int b) {
  return std::any_of(list.begin(), list.end(),
                     [&](const topo::EdgeAlternative& x) { return std::minmax(x.a, x.b) == std::minmax(a, b); });
}

// Chest 0, Shoulder 1 (still against the chest), Neck 2 and UpperArm 3 hung from the shoulder,
// Head 4 from the neck. The neck's joint with the chest weighs 0.15 less than with the shoulder:
// a difference of noise floors, listed; the upper arm's 1.0 less: the data tell it, not listed.
TEST(StillNeighbourAlternatives, AJointBesideAStillPairMayBeTheOtherMembers) {
  Eigen::MatrixXd weights = Eigen::MatrixXd::Constant(5, 5, 0.0);
  const auto set = [&](int a, int b, double w) { weights(a, b) = weights(b, a) = w; };
  set(0, 1, 4.0);
  set(1, 2, 3.0);
  set(0, 2, 2.85);
  set(1, 3, 3.0);
  set(0, 3, 2.0);
  set(2, 4, 5.0);
  set(1, 4, 4.9);  // beside no still edge: never listed, however near
  set(0, 4, std::numeric_limits<double>::quiet_NaN());
  const std::vector<topo::UndirectedEdge> tree = {{0, 1}, {1, 2}, {1, 3}, {2, 4}};
  const std::vector<bool> still = {true, false, false, false};
  std::vector<std::vector<topo::EdgeAlternative>> alternatives(tree.size());
  topo::AddStillNeighbourAlternatives(weights, tree, still, 0.2, alternatives);

  ASSERT_EQ(alternatives[1].size(), 1u);
  EXPECT_TRUE(Lists(alternatives[1], 0, 2));
  EXPECT_EQ(alternatives[1][0].still_with, 0);
  EXPECT_DOUBLE_EQ(alternatives[1][0].weight, 2.85);
  EXPECT_DOUBLE_EQ(alternatives[1][0].share, 0.0);
  EXPECT_TRUE(alternatives[2].empty());  // 1.0 below: decided
  EXPECT_TRUE(alternatives[3].empty());
  EXPECT_TRUE(alternatives[0].empty());  // the still edge itself has no still neighbour

  // Every listed edge is a replacement of its tree edge (it crosses the cut).
  const auto replacements = topo::ReplacementEdges(5, tree);
  for (size_t e = 0; e < tree.size(); ++e) {
    for (const auto& alt : alternatives[e]) {
      EXPECT_TRUE(std::any_of(replacements[e].begin(), replacements[e].end(), [&](const topo::UndirectedEdge& r) {
        return std::minmax(r.first, r.second) == std::minmax(alt.a, alt.b);
      })) << alt.a << "-" << alt.b;
    }
  }

  // A wider gap lists the upper arm's too; a gap of 0 none.
  std::vector<std::vector<topo::EdgeAlternative>> wide(tree.size());
  topo::AddStillNeighbourAlternatives(weights, tree, still, 1.5, wide);
  EXPECT_TRUE(Lists(wide[2], 0, 3));
  std::vector<std::vector<topo::EdgeAlternative>> none(tree.size());
  topo::AddStillNeighbourAlternatives(weights, tree, still, 0.0, none);
  for (const auto& list : none) EXPECT_TRUE(list.empty());
}

// At the far end too, and one the bootstrap listed already is marked, not listed twice.
TEST(StillNeighbourAlternatives, MarksWhatTheBootstrapListedAndLooksAtBothEnds) {
  Eigen::MatrixXd weights = Eigen::MatrixXd::Constant(4, 4, 1.0);
  // Tree 0-1, 1-2, 2-3 with 2-3 still: the edge 1-2 may be 1-3; the edge 0-1 has no still neighbour.
  const std::vector<topo::UndirectedEdge> tree = {{0, 1}, {1, 2}, {2, 3}};
  std::vector<std::vector<topo::EdgeAlternative>> alternatives(tree.size());
  alternatives[1].push_back({1, 3, 1.0, 0.4, false});  // as if a resampling had found it
  topo::AddStillNeighbourAlternatives(weights, tree, {false, false, true}, 0.2, alternatives);
  ASSERT_EQ(alternatives[1].size(), 1u);
  EXPECT_EQ(alternatives[1][0].still_with, 3);
  EXPECT_DOUBLE_EQ(alternatives[1][0].share, 0.4);
  EXPECT_TRUE(alternatives[0].empty());
  EXPECT_TRUE(alternatives[2].empty());
}

}  // namespace
