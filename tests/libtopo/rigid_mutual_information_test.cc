// The MI of 3-D rigid motion: its kernel's distance, the pose-noise figures it thresholds with,
// and the trees it gives.
#include "libtopo/rigid_mutual_information.h"

#include <cmath>
#include <random>
#include <set>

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

// d² as its definition reads: least squares in x of [(R1 - I) / s1; (R2 - I) / s2] x = -[t1 / s1;
// t2 / s2], the estimator's form before the closed one.
double LeastSquaresCentreDistanceSq(const Eigen::Isometry3d& g1, const Eigen::Isometry3d& g2) {
  const double s1 = 2.0 * std::sin(0.5 * Eigen::AngleAxisd(g1.linear()).angle());
  const double s2 = 2.0 * std::sin(0.5 * Eigen::AngleAxisd(g2.linear()).angle());
  Eigen::Matrix<double, 6, 3> a;
  a << (g1.linear() - Eigen::Matrix3d::Identity()) / s1, (g2.linear() - Eigen::Matrix3d::Identity()) / s2;
  Eigen::Matrix<double, 6, 1> b;
  b << -g1.translation() / s1, -g2.translation() / s2;
  const Eigen::Vector3d x = a.completeOrthogonalDecomposition().solve(b);
  return (a * x - b).squaredNorm();
}

Eigen::Isometry3d RandomScrew(std::mt19937_64& rng, double spread) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.05, 3.0);
  return Screw(spread * Eigen::Vector3d(g(rng), g(rng), g(rng)), Eigen::Vector3d(g(rng), g(rng), g(rng)), angle(rng),
               0.1 * spread * g(rng));
}

TEST(SharedCentreDistance, ClosedFormEqualsTheLeastSquaresDefinition) {
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Isometry3d g1 = RandomScrew(rng, 100.0);
    // Every fourth pair shares an axis direction (parallel or antiparallel), the closed form's
    // special case.
    Eigen::Isometry3d g2 = RandomScrew(rng, 100.0);
    if (k % 4 == 0) {
      const Eigen::AngleAxisd turn(g1.linear());
      g2 = Screw(g2.translation(), (k % 8 == 0 ? 1.0 : -1.0) * turn.axis(), 0.7, 3.0);
    }
    const double want = LeastSquaresCentreDistanceSq(g1, g2);
    worst = std::max(worst, std::abs(topo::SharedCentreDistanceSq(g1, g2) - want) / (1.0 + want));
  }
  EXPECT_LT(worst, 1e-4);  // single precision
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
  EXPECT_NEAR(topo::SharedCentreDistanceSq(Screw(c, x, angle, slide), Screw(c, x, 0.9)), (slide / s) * (slide / s), 1e-4);
}

// The noise figures the estimator thresholds with match the scatter of real fits.
TEST(RigidPoseNoise, MatchesTheScatterOfFittedPoses) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<Eigen::Vector3d> model = {{60, 0, 0}, {0, 40, 0}, {-30, -20, 50}, {10, -40, -30}};
  topo::SegmentPoints3d segment{"S", model.size()};
  for (int t = 0; t < 2000; ++t) {
    std::vector<std::optional<Eigen::Vector3d>> frame;
    for (const auto& m : model) frame.emplace_back(m + 2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    segment.AddFrame(frame);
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

// The estimator as first written, one pair of samples at a time with the least-squares d²: the
// oracle kExact (closed form, single precision) must equal within rounding.
double ScalarMotionEntropy(const std::vector<Eigen::Isometry3d>& motions, const topo::PoseNoise& noise) {
  const topo::RigidMutualInformationOptions options;
  const double n = static_cast<double>(motions.size());
  std::vector<Eigen::Isometry3d> rotations;
  std::vector<Eigen::Vector3d> shifts;
  double identities = 0.0, log_theta = 0.0;
  for (const auto& g : motions) {
    const double theta = Eigen::AngleAxisd(g.linear()).angle();
    if (theta > options.rotation_sigmas * noise.angle && theta > 0.0) {
      rotations.push_back(g);
      log_theta += std::log(theta);
    } else if (g.translation().norm() > options.shift_sigmas * noise.shift) {
      shifts.push_back(g.translation().normalized());
    } else {
      identities += 1.0;
    }
  }
  // One kind's leave-one-out log densities from its pairwise d², Silverman's bandwidth on the
  // median pair.
  auto kind = [&](size_t m, auto d2, int dims, double floor) {
    std::vector<double> upper;
    for (size_t t = 0; t < m; ++t) {
      for (size_t u = t + 1; u < m; ++u) upper.push_back(d2(t, u));
    }
    if (upper.empty()) return m == 0 ? 0.0 : std::log(1.0 / n) - 0.5 * dims * std::log(2.0 * M_PI * floor * floor);
    std::nth_element(upper.begin(), upper.begin() + upper.size() / 2, upper.end());
    const double sigma = std::sqrt(upper[upper.size() / 2] / (2.0 * (dims == 3 ? 2.366 : 0.455)));
    const double h = std::max(floor, sigma * std::pow(4.0 / (static_cast<double>(m) * (dims + 2.0)), 1.0 / (dims + 4.0)));
    double sum = 0.0;
    for (size_t t = 0; t < m; ++t) {
      double acc = 0.0;
      for (size_t u = 0; u < m; ++u) {
        if (u != t) acc += std::exp(-d2(t, u) / (2.0 * h * h));
      }
      sum += -0.5 * dims * std::log(2.0 * M_PI * h * h) + std::log(std::max(acc / (n - 1.0), 1.0 / n));
    }
    return sum;
  };
  double log_density = identities * std::log(std::max((identities - 1.0) / (n - 1.0), 1.0 / n));
  log_density += kind(rotations.size(), [&](size_t t, size_t u) { return LeastSquaresCentreDistanceSq(rotations[t], rotations[u]); },
                      3, options.min_centre_bandwidth);
  log_density += kind(shifts.size(), [&](size_t t, size_t u) {
    const double angle = std::acos(std::clamp(std::abs(shifts[t].dot(shifts[u])), 0.0, 1.0));
    return angle * angle;
  }, 1, options.min_direction_bandwidth);
  return -log_density / n + 5.0 * log_theta / n;
}

// The motions of chain segment `child` in segment `parent`'s frame since frame 0 (Eq. 16), or
// of `child` in the world when parent < 0 (Eq. 15).
std::vector<Eigen::Isometry3d> Motions(const std::vector<topo::RigidTrack>& tracks, int parent, int child) {
  auto pose = [&](size_t t) {
    return parent < 0 ? *tracks[child].poses[t] : tracks[parent].poses[t]->inverse() * *tracks[child].poses[t];
  };
  std::vector<Eigen::Isometry3d> motions;
  for (size_t t = 0; t < tracks[child].poses.size(); ++t) motions.push_back(pose(t) * pose(0).inverse());
  return motions;
}

TEST(RigidMotionEntropy, ExactEqualsTheScalarEstimator) {
  const auto tracks = topo_test::RigidChain(3, 300, 3, 0.002);
  topo::RigidMutualInformationOptions exact;
  exact.method = topo::MiMethod::kExact;
  const topo::PoseNoise noise{0.003, 1.0};
  for (const auto& [parent, child] : std::vector<std::pair<int, int>>{{-1, 0}, {-1, 2}, {0, 1}, {0, 2}, {1, 2}}) {
    const auto motions = Motions(tracks, parent, child);
    const double want = ScalarMotionEntropy(motions, noise);
    EXPECT_NEAR(topo::RigidMotionEntropy(motions, noise, exact), want, 1e-4 * std::abs(want)) << parent << "," << child;
  }
  // A still segment that only slides: identities and translations, no rotation.
  std::vector<Eigen::Isometry3d> slides;
  for (int t = 0; t < 200; ++t) slides.push_back(Eigen::Isometry3d(Eigen::Translation3d(t % 3 == 0 ? 0.0 : 0.5 * t, 0.1 * (t % 7), 0)));
  EXPECT_NEAR(topo::RigidMotionEntropy(slides, noise, exact), ScalarMotionEntropy(slides, noise), 1e-6);
}

std::set<std::pair<int, int>> Joints(const topo::Topology& tree) {
  std::set<std::pair<int, int>> joints;
  for (const auto& e : tree.edges) joints.emplace(std::min(e.parent, e.child), std::max(e.parent, e.child));
  return joints;
}

// kSampled against kExact on 4 000 frames: the same trees, every MI within four of its standard
// errors (1.22 tolerances, as in mutual_information_test.cc; a joint's MI is 13-21 nats here),
// and nine in ten within two.
TEST(RigidMotionEntropy, SampledIsCloseToExactAndGivesTheSameTrees) {
  topo::RigidMutualInformationOptions exact, sampled;
  exact.method = topo::MiMethod::kExact;
  const double standard_error = 1.22 * sampled.sampled.tolerance;
  double worst = 0.0;
  int same_trees = 0, pairs = 0, within_two = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto tracks = topo_test::RigidChain(5, 4000, 200 + seed, 0.002);
    for (auto& t : tracks) t.rms = 0.002 * 300.0;
    const Eigen::MatrixXd a = topo::RigidMutualInformationMatrix(tracks, exact);
    const Eigen::MatrixXd b = topo::RigidMutualInformationMatrix(tracks, sampled);
    for (int i = 0; i < a.rows(); ++i) {
      for (int j = i + 1; j < a.cols(); ++j, ++pairs) within_two += std::abs(a(i, j) - b(i, j)) <= 2.0 * standard_error;
    }
    worst = std::max(worst, (a - b).cwiseAbs().maxCoeff());
    std::vector<std::string> names;
    for (const auto& t : tracks) names.push_back(t.name);
    same_trees += Joints(topo::TreeFromWeights(names, a)) == Joints(topo::TreeFromWeights(names, b));
  }
  EXPECT_LT(worst, 4.0 * standard_error);
  EXPECT_GE(within_two, 0.9 * pairs);
  EXPECT_EQ(same_trees, 4);
}

// The sampled entropies stay within their stated standard error (the tolerance) where the
// points and references are drawn from smooth motion, as in a recording: over 20 seeds of a
// chain turning for 4 000 frames, a jointed and an unjointed pair each, within twice the
// tolerance in at least 36 of the 40 and never beyond four times it.
TEST(RigidMotionEntropy, SampledStaysWithinItsToleranceOnSmoothMotion) {
  topo::RigidMutualInformationOptions exact, sampled;
  exact.method = topo::MiMethod::kExact;
  const topo::PoseNoise noise{0.003, 1.0};
  const double tolerance = sampled.sampled.tolerance;
  int within_two = 0;
  for (std::uint64_t seed = 300; seed < 320; ++seed) {
    const auto tracks = topo_test::RigidChain(3, 4000, seed, 0.002);
    for (const auto& [parent, child] : std::vector<std::pair<int, int>>{{0, 1}, {0, 2}}) {
      const auto motions = Motions(tracks, parent, child);
      const double error =
          std::abs(topo::RigidMotionEntropy(motions, noise, sampled) - topo::RigidMotionEntropy(motions, noise, exact));
      within_two += error <= 2.0 * tolerance;
      EXPECT_LE(error, 4.0 * tolerance) << "seed " << seed << ", " << parent << "-" << child;
    }
  }
  EXPECT_GE(within_two, 36);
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
