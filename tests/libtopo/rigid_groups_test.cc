// Rigid groups: segments that do not move against each other beyond their poses' noise, and the
// tree that joins each group within itself first.
#include "libtopo/rigid_groups.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libtopo/joint_centre.h"
#include "libtopo/topology.h"

namespace {

Eigen::Matrix3d Turn(const Eigen::Vector3d& v) {
  return v.norm() > 0 ? Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

// Four segments of 4 markers each (about 5 cm apart, `spread` times that), seen with `noise_mm` Gaussian noise over
// 300 frames while segment 0 tumbles through the room: 1 is locked to 0 (the same rigid body),
// 2 swings about a joint 200 mm from 0's markers by up to 0.6 rad, 3 slides 80 mm to and fro
// along 0's x axis without turning against it (0's rotation noise, 150 mm away, moves 3's origin
// by about 15 mm rms: a slide of 20 mm would be within the noise).
std::vector<topo::RigidTrack> LockedSwingingAndSliding(std::uint64_t seed, double noise_mm, double spread = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<Eigen::Vector3d> layout = {{40, 0, 0}, {-30, 20, 0}, {0, -30, 40}, {10, 20, -40}};
  const std::vector<Eigen::Vector3d> place = {{0, 0, 0}, {0, 150, 0}, {0, 350, 0}, {150, 0, 0}};
  std::vector<topo::SegmentPoints3d> segments(4, topo::SegmentPoints3d("", layout.size()));
  for (int t = 0; t < 300; ++t) {
    const double s = 0.03 * t;
    const Eigen::Isometry3d body = Eigen::Translation3d(500 * std::sin(0.3 * s), 200 * s, 1000) *
                                   Eigen::Isometry3d(Turn({0.8 * std::sin(s), 0.5 * std::cos(0.7 * s), 0.4 * s}));
    std::vector<Eigen::Isometry3d> pose(4, body);
    const Eigen::Vector3d joint(0, 200, 0);
    pose[2] = body * Eigen::Translation3d(joint) * Eigen::Isometry3d(Turn({0.6 * std::sin(1.3 * s), 0, 0.4 * std::cos(s)})) *
              Eigen::Translation3d(-joint);
    pose[3] = body * Eigen::Translation3d(80 * std::sin(2 * s), 0, 0);
    for (size_t k = 0; k < 4; ++k) {
      const auto frame = segments[k].AddFrame();
      for (size_t m = 0; m < layout.size(); ++m) {
        frame[m] = pose[k] * (place[k] + spread * layout[m]) + noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng));
      }
    }
  }
  std::vector<topo::RigidTrack> tracks;
  for (size_t k = 0; k < 4; ++k) {
    segments[k].name = "s" + std::to_string(k);
    tracks.push_back(topo::FitRigidTrack(segments[k]));
  }
  return tracks;
}

TEST(RigidGroups, ALockedPairIsOneBodyAndAJointOrASlideIsNot) {
  for (const double noise : {1.0, 3.0}) {
    int exact = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const auto stillness = topo::MeasureStillness(LockedSwingingAndSliding(seed, noise), 30);
      exact += topo::RigidGroups({stillness}, 2.0) == std::vector<std::vector<int>>{{0, 1}};
      // The slide does not turn against 0: only its shift parts it from the locked pair.
      EXPECT_LT(stillness.turning(0, 3), 2.0 * stillness.noise_turning(0, 3)) << seed;
      EXPECT_GT(stillness.shift(0, 3), 2.0 * stillness.noise_shift(0, 3)) << seed;
    }
    EXPECT_GE(exact, 19) << noise << " mm";
  }
}

// Why the groups are reported: the joint weight alone prefers the locked pair to the swinging
// joint (a still pair's residual is small anywhere near its markers), whatever the noise and the
// markers' spread. Crediting only the turning beyond the noise would stop that, but it loses the
// true joints that turn within the noise (docs/method.md, "A turning credit that follows the
// noise"), so the flag, not the weight, is what says so.
TEST(RigidGroups, CatchTheLockedPairTheJointWeightPrefers) {
  for (const double noise : {1.0, 3.0}) {
    for (const double spread : {0.5, 2.0}) {
      int preferred = 0, grouped = 0;
      for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const auto tracks = LockedSwingingAndSliding(seed, noise, spread);
        const Eigen::MatrixXd weight = topo::JointWeights(tracks).weight;
        preferred += weight(0, 1) > weight(0, 2);
        // Markers 2.5 cm apart at 3 mm can hide the 80 mm slide too: the group must hold the locked
        // pair and not the swinging segment.
        for (const auto& group : topo::RigidGroups({topo::MeasureStillness(tracks, 30)}, 2.0)) {
          grouped += group.size() >= 2 && group[0] == 0 && group[1] == 1 && !std::count(group.begin(), group.end(), 2);
        }
      }
      EXPECT_GE(preferred, 19) << noise << " mm, spread " << spread;
      EXPECT_GE(grouped, 18) << noise << " mm, spread " << spread;
    }
  }
}

// The predicted noise is the scatter the locked pair shows: on the order of it, not 0, not 10x.
TEST(RigidGroups, TheNoiseFiguresFollowTheMarkerNoise) {
  for (const double noise : {1.0, 3.0}) {
    const auto s = topo::MeasureStillness(LockedSwingingAndSliding(7, noise), 30);
    EXPECT_GT(s.turning(0, 1), 0.3 * s.noise_turning(0, 1)) << noise;
    EXPECT_LT(s.turning(0, 1), 1.5 * s.noise_turning(0, 1)) << noise;
    EXPECT_GT(s.shift(0, 1), 0.3 * s.noise_shift(0, 1)) << noise;
    EXPECT_LT(s.shift(0, 1), 1.5 * s.noise_shift(0, 1)) << noise;
  }
  const auto quiet = topo::MeasureStillness(LockedSwingingAndSliding(7, 1.0), 30);
  const auto loud = topo::MeasureStillness(LockedSwingingAndSliding(7, 3.0), 30);
  EXPECT_NEAR(loud.noise_turning(0, 1) / quiet.noise_turning(0, 1), 3.0, 0.5);
}

// About the mean relative pose, a still pair's motion is its noise in every recording: measured
// away from the first frame instead, that one frame's own error moved the figure by a factor of
// up to 1.4 either way, and a threshold had to sit far above 1 to hold every still pair.
TEST(RigidGroups, AStillPairMovesAsItsNoiseWhateverItsFirstFrame) {
  for (const double noise : {1.0, 3.0}) {
    int close = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const auto s = topo::MeasureStillness(LockedSwingingAndSliding(seed, noise), 30);
      const double turning = s.turning(0, 1) / s.noise_turning(0, 1), shift = s.shift(0, 1) / s.noise_shift(0, 1);
      close += turning > 0.85 && turning < 1.15 && shift > 0.85 && shift < 1.15;
    }
    EXPECT_GE(close, 38) << noise << " mm, of 40";
  }
}

TEST(RigidGroups, PairsWithTooFewCommonFramesAreNeverStill) {
  auto tracks = LockedSwingingAndSliding(3, 1.0);
  for (size_t t = 20; t < tracks[1].poses.size(); ++t) tracks[1].poses[t].reset();
  const auto stillness = topo::MeasureStillness(tracks, 30);
  EXPECT_EQ(stillness.frames(0, 1), 0);
  EXPECT_EQ(stillness.turning(0, 1), 0.0);
  EXPECT_GT(stillness.noise_turning(0, 1), 0.0);  // an edge between them would be undetermined
  EXPECT_TRUE(topo::RigidGroups({stillness}, 2.0).empty());
}

// Stillness figures set by hand: every pair measured over 100 frames, with noise 1, moving
// `motion` (turning and shift alike) against each other.
topo::RelativeStillness Figures(const Eigen::MatrixXd& motion) {
  const auto n = motion.rows();
  topo::RelativeStillness s;
  s.turning = s.shift = motion;
  s.noise_turning = s.noise_shift = Eigen::MatrixXd::Ones(n, n);
  s.frames = Eigen::MatrixXi::Constant(n, n, 100);
  return s;
}

// 1 is still against 0 and against 2, but 0 and 2 move against each other (1 is a noisy segment,
// still against everything): 1 joins its stiller partner alone, never chaining 0 and 2.
TEST(RigidGroups, ANoisySegmentDoesNotChainMovingBodiesTogether) {
  Eigen::MatrixXd m(3, 3);
  m << 0, 0.5, 5,  //
      0.5, 0, 1,   //
      5, 1, 0;
  EXPECT_EQ(topo::RigidGroups({Figures(m)}, 2.0), (std::vector<std::vector<int>>{{0, 1}}));
  m(0, 2) = m(2, 0) = 1.5;
  EXPECT_EQ(topo::RigidGroups({Figures(m)}, 2.0), (std::vector<std::vector<int>>{{0, 1, 2}}));
}

// A session's pair is one body only if every trial that sees it holds it still.
TEST(RigidGroups, OneTrialThatMovesAPairPartsIt) {
  Eigen::MatrixXd still(2, 2), moving(2, 2);
  still << 0, 0.5, 0.5, 0;
  moving << 0, 3, 3, 0;
  EXPECT_EQ(topo::RigidGroups({Figures(still), Figures(still)}, 2.0), (std::vector<std::vector<int>>{{0, 1}}));
  EXPECT_TRUE(topo::RigidGroups({Figures(still), Figures(moving)}, 2.0).empty());
  topo::RelativeStillness unseen = Figures(moving);
  unseen.frames.setZero();  // a trial in which the pair is never posed together says nothing
  EXPECT_EQ(topo::RigidGroups({Figures(still), unseen}, 2.0), (std::vector<std::vector<int>>{{0, 1}}));
  EXPECT_TRUE(topo::RigidGroups({unseen}, 2.0).empty());
}

// A rigid group's own edges are taken first, however low their weights: then the edges between
// bodies compete, a body's heaviest edge to the rest winning.
TEST(TreeFromWeights, JoinsEachRigidGroupWithinItselfFirst) {
  Eigen::MatrixXd w(4, 4);
  w << 0, 5, -3, 1,  //
      5, 0, 4, 6,    //
      -3, 4, 0, 2,   //
      1, 6, 2, 0;
  const auto edges = [](const topo::Topology& t) {
    std::vector<std::pair<int, int>> e;
    for (const auto& x : t.edges) e.emplace_back(std::min(x.parent, x.child), std::max(x.parent, x.child));
    std::sort(e.begin(), e.end());
    return e;
  };
  const auto names = std::vector<std::string>{"a", "b", "c", "d"};
  EXPECT_EQ(edges(topo::TreeFromWeights(names, w, 0)), (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {1, 3}}));
  const topo::Topology grouped = topo::TreeFromWeights(names, w, 0, {{0, 2}});
  EXPECT_EQ(edges(grouped), (std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {1, 3}}));
  // The reported weights stay the data's own.
  for (const auto& e : grouped.edges) EXPECT_EQ(e.weight, w(e.parent, e.child));
}

}  // namespace
