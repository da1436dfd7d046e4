// The MI of 3-D rigid motion: its kernel's distance, the pose-noise figures it thresholds with,
// and the trees it gives.
#include "libtopo/rigid_mutual_information.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "libtopo/topology.h"
#include "rigid_chain.h"

namespace {

// A rotation by angle about the axis through `point` along `axis`, then a slide along it.
Eigen::Isometry3d Screw(const Eigen::Vector3d& point, const Eigen::Vector3d& axis, double angle, double slide = 0.0) {
  Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
  g.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  g.translation() = point - g.linear() * point + slide * axis.normalized();
  return g;
}

TEST(SharedCentreDistance, ZeroForRotationsAboutOnePoint) {
  const Eigen::Vector3d c(100, -40, 250);
  EXPECT_LT(topo::SharedCentreDistanceSq(Screw(c, {1, 0, 0}, 0.3), Screw(c, {0, 1, 1}, -0.7)), 1e-12);
}

TEST(SharedCentreDistance, ParallelAxesMeetHalfWay) {
  // The 2-D case: centres u1, u2 in the plane; the best point is midway, |u1 - u2|² / 2 in all,
  // whatever the angles.
  const Eigen::Vector3d u1(0, 0, 0), u2(30, 40, 0), z(0, 0, 1);
  EXPECT_NEAR(topo::SharedCentreDistanceSq(Screw(u1, z, 0.2), Screw(u2, z, 1.1)), 2500.0 / 2.0, 1e-6);
}

TEST(SharedCentreDistance, ASlideCountsAgainstSharing) {
  const Eigen::Vector3d c(0, 0, 0), x(1, 0, 0);
  const double angle = 0.4, slide = 5.0;
  const double s = 2.0 * std::sin(angle / 2.0);
  // Both about the same axis, one sliding: its slide over s is left over.
  EXPECT_NEAR(topo::SharedCentreDistanceSq(Screw(c, x, angle, slide), Screw(c, x, 0.9)), (slide / s) * (slide / s), 1e-6);
}

// The noise figures the estimator thresholds with match the scatter of real fits.
TEST(RigidPoseNoise, MatchesTheScatterOfFittedPoses) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<Eigen::Vector3d> model = {{60, 0, 0}, {0, 40, 0}, {-30, -20, 50}, {10, -40, -30}};
  topo::SegmentPoints3d segment{"S", {}};
  for (int t = 0; t < 2000; ++t) {
    std::vector<std::optional<Eigen::Vector3d>> frame;
    for (const auto& m : model) frame.emplace_back(m + 2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    segment.frames.push_back(frame);
  }
  const topo::RigidTrack track = topo::FitRigidTrack(segment);
  // The segment never moves: every fitted pose's scatter about the mean pose is noise. (The
  // model's frame is that of a noisy first fit, so the mean pose is near, not at, the identity.)
  std::vector<Eigen::Vector3d> turns;
  Eigen::Vector3d mean_turn = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
  for (const auto& p : track.poses) {
    const Eigen::AngleAxisd turn(track.poses[0]->linear().transpose() * p->linear());
    turns.push_back(turn.angle() * turn.axis());
    mean_turn += turns.back() / 2000.0;
    mean += p->translation() / 2000.0;
  }
  double angle_sq = 0.0, shift_sq = 0.0;
  for (size_t t = 0; t < turns.size(); ++t) {
    angle_sq += (turns[t] - mean_turn).squaredNorm() / 2000.0;
    shift_sq += (track.poses[t]->translation() - mean).squaredNorm() / 2000.0;
  }
  const topo::PoseNoise noise = topo::RigidPoseNoise(track);
  EXPECT_NEAR(noise.angle, std::sqrt(angle_sq), 0.15 * std::sqrt(angle_sq));
  EXPECT_NEAR(noise.shift, std::sqrt(shift_sq), 0.15 * std::sqrt(shift_sq));
}

TEST(RigidMutualInformation, RecoversRandomChains) {
  int exact = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto tracks = topo_test::RigidChain(6, 150, seed, 0.002);
    for (auto& t : tracks) t.rms = 0.002 * 300.0;  // the jitter, as a fit would report it
    const Eigen::MatrixXd mi = topo::RigidMutualInformationMatrix(tracks);
    EXPECT_LT((mi - mi.transpose()).norm(), 1e-9);
    std::vector<std::string> names;
    for (const auto& t : tracks) names.push_back(t.name);
    const topo::Topology tree = topo::TreeFromWeights(names, mi);
    bool all = true;
    for (const auto& e : tree.edges) all &= std::abs(e.parent - e.child) == 1;
    exact += all;
  }
  EXPECT_GE(exact, 18);
}

TEST(RigidMutualInformation, ExactJointsAreFiniteAndPairsWithoutCommonFramesRankLowest) {
  auto tracks = topo_test::RigidChain(3, 60, 5);
  Eigen::MatrixXd mi = topo::RigidMutualInformationMatrix(tracks);
  EXPECT_TRUE(mi.allFinite());
  EXPECT_GT(mi(0, 1), mi(0, 2));
  EXPECT_GT(mi(1, 2), mi(0, 2));
  for (size_t t = 0; t < 60; ++t) (t < 30 ? tracks[0] : tracks[2]).poses[t].reset();
  mi = topo::RigidMutualInformationMatrix(tracks);
  EXPECT_EQ(mi(0, 2), mi.minCoeff());
  EXPECT_LT(mi(0, 2), mi(0, 1));
}

}  // namespace
