// Known (noise-free) rigid motion: pairs that are exact joints, and the alternatives they give.
#include "libtopo/known_motion.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libtopo/edge_alternatives.h"

namespace {

Eigen::Isometry3d TurnAbout(const Eigen::Vector3d& point, const Eigen::Vector3d& rotation) {
  Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
  if (rotation.norm() > 0) g.linear() = Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix();
  g.translation() = point - g.linear() * point;
  return g;
}

// S0 tumbles through the room; S1 and S3 each turn about the one point p fixed in S0 (as a CMU
// thumb and finger base turn about the hand's end), S2 about a point of S1 300 mm from it. So
// S0-S1, S0-S3, S1-S2 are joints, and S1-S3 is an exact joint too: p is fixed in both.
std::vector<topo::RigidTrack> SharedJointPoint(double noise, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<topo::RigidTrack> tracks(4);
  const Eigen::Vector3d p(200, 0, 0), q(500, 0, 0);
  for (int t = 0; t < 300; ++t) {
    const double s = 0.02 * t;
    const Eigen::Isometry3d body = Eigen::Translation3d(100 * s, 50 * std::sin(s), 0) *
                                   TurnAbout(Eigen::Vector3d::Zero(), {0.3 * std::sin(s), 0.2 * s, 0.1});
    const Eigen::Isometry3d one = body * TurnAbout(p, {0.5 * std::sin(1.3 * s), 0.2, 0.4 * std::cos(s)});
    std::vector<Eigen::Isometry3d> pose = {body, one, one * TurnAbout(q, {0, 0.6 * std::sin(2 * s), 0.3}),
                                           body * TurnAbout(p, {0.2, 0.5 * std::cos(0.7 * s), 0.3 * std::sin(s)})};
    for (size_t k = 0; k < 4; ++k) {
      Eigen::Isometry3d seen = pose[k];
      seen.translation() += noise * Eigen::Vector3d(g(rng), g(rng), g(rng));
      tracks[k].poses.emplace_back(seen);
    }
  }
  return tracks;
}

TEST(ExactJoints, PairsTurningAboutAPointFixedInBothAreExactJoints) {
  const auto exact = topo::ExactJoints(SharedJointPoint(0.0));
  EXPECT_TRUE(exact(0, 1) && exact(0, 3) && exact(1, 2));
  EXPECT_TRUE(exact(1, 3) && exact(3, 1));  // the shared point
  EXPECT_FALSE(exact(0, 2));                // two joints apart
  EXPECT_FALSE(exact(2, 3));
  EXPECT_FALSE(exact(0, 0));
  // A tenth of a millimetre of noise is no exact joint: only noise-free motion holds one.
  EXPECT_FALSE(topo::ExactJoints(SharedJointPoint(0.1)).any());
}

// The tree that hangs S3 from S1 (an exact joint) is told S0-S3, the true edge, as an
// alternative; the edges whose replacements are no exact joints get none.
TEST(ExactJoints, AnExactJointsExactReplacementsAreItsAlternatives) {
  const auto tracks = SharedJointPoint(0.0);
  const auto exact = topo::ExactJoints(tracks);
  const Eigen::MatrixXd weights = Eigen::MatrixXd::Constant(4, 4, 1.0);
  const std::vector<topo::UndirectedEdge> tree = {{0, 1}, {1, 3}, {1, 2}};
  std::vector<std::vector<topo::EdgeAlternative>> alternatives(3);
  alternatives[0].push_back({0, 3, 1.0, 0.4, false});  // as if a resampling had found it
  topo::AddExactJointAlternatives(weights, tree, exact, alternatives);
  ASSERT_EQ(alternatives[1].size(), 1u);
  EXPECT_EQ(std::minmax(alternatives[1][0].a, alternatives[1][0].b), std::minmax(0, 3));
  EXPECT_TRUE(alternatives[1][0].exact_joint);
  ASSERT_EQ(alternatives[0].size(), 1u);  // marked, not listed twice
  EXPECT_TRUE(alternatives[0][0].exact_joint);
  EXPECT_DOUBLE_EQ(alternatives[0][0].share, 0.4);
  EXPECT_TRUE(alternatives[2].empty());
}

}  // namespace
