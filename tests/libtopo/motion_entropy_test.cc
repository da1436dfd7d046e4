#include "libtopo/motion_entropy.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace topo {
namespace {

ScaledTwist Rotation(double theta, const Eigen::Vector2d& centre) {
  ScaledTwist tau;
  tau.kind = MotionKind::kRotationScale;
  tau.theta = theta;
  tau.u = centre;
  tau.omega = 1.0;
  return tau;
}

ScaledTwist Translation(double theta, double angle) {
  ScaledTwist tau;
  tau.kind = MotionKind::kTranslation;
  tau.theta = theta;
  tau.u = {std::cos(angle), std::sin(angle)};
  return tau;
}

std::vector<ScaledTwist> GaussianCentres(std::mt19937_64& rng, int n, double sx, double sy) {
  std::normal_distribution<double> x(10.0, sx), y(-4.0, sy);
  std::vector<ScaledTwist> taus;
  for (int i = 0; i < n; ++i) taus.push_back(Rotation(0.5, {x(rng), y(rng)}));
  return taus;
}

// H = log(2 pi e) + log(sx sy) for a 2-D Gaussian with independent axes.
double GaussianEntropy(double sx, double sy) {
  return std::log(2.0 * std::numbers::pi * std::numbers::e) + std::log(sx * sy);
}

TEST(MotionEntropy, GaussianSampleOf500WithinThreePercentOfAnalytic) {
  int within = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    std::mt19937_64 rng(seed);
    const double h = ScaledTwistEntropy(GaussianCentres(rng, 500, 3.0, 2.0));
    const double truth = GaussianEntropy(3.0, 2.0);
    if (std::abs(h - truth) <= 0.03 * std::abs(truth)) ++within;
  }
  EXPECT_GE(within, 48) << "of 50 seeds";
}

TEST(MotionEntropy, ResubstitutionIsBiasedLowAgainstLeaveOneOut) {
  std::mt19937_64 rng(4);
  const auto taus = GaussianCentres(rng, 300, 1.0, 1.0);
  EntropyOptions resubstitution;
  resubstitution.leave_one_out = false;
  EXPECT_LT(ScaledTwistEntropy(taus, resubstitution), ScaledTwistEntropy(taus) - 0.05);
}

TEST(MotionEntropy, ConcentratedCentresHaveLowerEntropy) {
  std::mt19937_64 rng(5);
  EXPECT_LT(ScaledTwistEntropy(GaussianCentres(rng, 200, 0.5, 0.5)),
            ScaledTwistEntropy(GaussianCentres(rng, 200, 5.0, 5.0)) - 4.0);
}

TEST(MotionEntropy, KindsAreFarApart) {
  // Half rotations, half translations: the kinds' densities do not mix, so the entropy is the
  // average of the parts' plus log 2 for the choice of kind.
  std::mt19937_64 rng(6);
  std::normal_distribution<double> angle(0.3, 0.05);
  auto rotations = GaussianCentres(rng, 400, 1.0, 1.0);
  std::vector<ScaledTwist> translations;
  for (int i = 0; i < 400; ++i) translations.push_back(Translation(2.0, angle(rng)));
  std::vector<ScaledTwist> mixed = rotations;
  mixed.insert(mixed.end(), translations.begin(), translations.end());
  const double expected =
      0.5 * (ScaledTwistEntropy(rotations) + ScaledTwistEntropy(translations)) + std::log(2.0);
  EXPECT_NEAR(ScaledTwistEntropy(mixed), expected, 0.01);
}

TEST(MotionEntropy, TranslationDirectionsBothWaysAlongAnAxisAreOneDirection) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<ScaledTwist> one_way, both_ways;
  for (int i = 0; i < 200; ++i) {
    one_way.push_back(Translation(1.0, 0.4 + noise(rng)));
    both_ways.push_back(Translation(1.0, 0.4 + noise(rng) + (i % 2) * std::numbers::pi));
  }
  EXPECT_NEAR(ScaledTwistEntropy(one_way), ScaledTwistEntropy(both_ways), 0.1);
}

TEST(MotionEntropy, IdentitiesFormOneAtom) {
  // All identities: each has density (n - 1) / (n - 1) = 1, entropy 0.
  const std::vector<ScaledTwist> identities(50);
  EXPECT_NEAR(ScaledTwistEntropy(identities), 0.0, 1e-12);
  // A quarter identities among rotations: the identities add -1/4 log(1/4)-ish.
  std::mt19937_64 rng(8);
  auto taus = GaussianCentres(rng, 300, 1.0, 1.0);
  const double rotations_only = ScaledTwistEntropy(taus);
  taus.insert(taus.end(), 100, ScaledTwist{});
  const double p = 0.25;
  const double expected = -p * std::log(p) + (1 - p) * (rotations_only - std::log(1 - p));
  EXPECT_NEAR(ScaledTwistEntropy(taus), expected, 0.02);
}

TEST(MotionEntropy, Eq12SubtractsTheMeanLogDetA) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> theta(0.1, 1.0);
  auto taus = GaussianCentres(rng, 100, 1.0, 1.0);
  double mean_log_theta = 0.0;
  for (auto& tau : taus) {
    tau.theta = theta(rng);
    mean_log_theta += std::log(tau.theta) / 100.0;
  }
  // log det A = -3 log theta for rotations (Eq. 6).
  EXPECT_NEAR(TwistEntropy(taus) - ScaledTwistEntropy(taus), 3.0 * mean_log_theta, 1e-12);
}

TEST(MotionEntropy, SilvermanBandwidthFollowsTheRule) {
  std::mt19937_64 rng(10);
  std::normal_distribution<double> g(0.0, 2.0);
  std::vector<double> values(1000);
  for (double& v : values) v = g(rng);
  // (4 / (n (d + 2)))^(1 / (d + 4)) sigma with d = 2: n^(-1/6) sigma.
  EXPECT_NEAR(SilvermanBandwidth(values, 2), std::pow(1000.0, -1.0 / 6.0) * 2.0, 0.1);
  // One far outlier barely moves it: the robust scale uses the interquartile range.
  const double before = SilvermanBandwidth(values, 2);
  values.push_back(1e6);
  EXPECT_NEAR(SilvermanBandwidth(values, 2), before, 0.02);
}

TEST(MotionEntropy, ExactJointIsFiniteAndVeryLow) {
  std::vector<ScaledTwist> taus(100, Rotation(0.4, {3.0, 4.0}));
  const double h = ScaledTwistEntropy(taus);
  EXPECT_TRUE(std::isfinite(h));
  EXPECT_LT(h, -20.0);
}

}  // namespace
}  // namespace topo
