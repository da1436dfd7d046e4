#include "libtopo/motion_entropy.h"

#include <algorithm>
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

// The rule's robust scale from a sorted copy, as the quartiles are defined (interpolated between
// the nearest order statistics), against the selections SilvermanBandwidth makes, at every size
// from 2 up, ties included.
TEST(MotionEntropy, SilvermanBandwidthsQuartilesAreThoseOfTheSortedValues) {
  std::mt19937_64 rng(11);
  std::cauchy_distribution<double> heavy(0.0, 1.0);
  int scale_from_quartiles = 0;
  for (size_t n = 2; n <= 60; ++n) {
    std::vector<double> values(n);
    for (double& v : values) v = n % 7 == 0 ? std::round(heavy(rng)) : heavy(rng);
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const auto quantile = [&](double q) {
      const double pos = q * static_cast<double>(n - 1);
      const auto lo = static_cast<size_t>(std::floor(pos));
      const double above = lo + 1 < n ? sorted[lo + 1] : sorted[lo];
      return sorted[lo] + (pos - static_cast<double>(lo)) * (above - sorted[lo]);
    };
    double mean = 0.0, var = 0.0;
    for (const double v : values) mean += v / static_cast<double>(n);
    for (const double v : values) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / static_cast<double>(n - 1));
    const double iqr = quantile(0.75) - quantile(0.25);
    if (iqr > 0.0 && iqr / 1.349 < sd) ++scale_from_quartiles;
    const double sigma = iqr > 0.0 ? std::min(sd, iqr / 1.349) : sd;
    EXPECT_DOUBLE_EQ(SilvermanBandwidth(values, 2), std::pow(4.0 / (4.0 * static_cast<double>(n)), 1.0 / 6.0) * sigma)
        << n << " values";
  }
  // Heavy tails: the quartiles, not the standard deviation, set nearly every one.
  EXPECT_GE(scale_from_quartiles, 50);
}

TEST(MotionEntropy, ExactJointIsFiniteAndVeryLow) {
  std::vector<ScaledTwist> taus(100, Rotation(0.4, {3.0, 4.0}));
  const double h = ScaledTwistEntropy(taus);
  EXPECT_TRUE(std::isfinite(h));
  EXPECT_LT(h, -20.0);
}

// The estimator before its sums were vectorised, as a scalar double-precision oracle: each pair's
// kernel once, the doubled angles wrapped by remainder.
double ScalarScaledTwistEntropy(const std::vector<ScaledTwist>& taus, const EntropyOptions& options) {
  std::vector<Eigen::Vector2d> centres;
  std::vector<double> angles;
  double identities = 0.0;
  for (const auto& tau : taus) {
    if (tau.kind == MotionKind::kIdentity) identities += 1.0;
    if (tau.kind == MotionKind::kRotationScale) centres.push_back(tau.u);
    if (tau.kind == MotionKind::kTranslation) angles.push_back(2.0 * std::atan2(tau.u.y(), tau.u.x()));
  }
  const double n = static_cast<double>(taus.size());
  const auto log_density = [&](double others, double self) {
    return std::log(options.leave_one_out ? std::max(others / (n - 1.0), self / n) : (others + self) / n);
  };
  double sum = 0.0;
  for (double k = 0; k < identities; ++k) sum += log_density(identities - 1.0, 1.0);
  std::vector<double> xs, ys;
  for (const auto& c : centres) {
    xs.push_back(c.x());
    ys.push_back(c.y());
  }
  const double hx = std::max(options.min_centre_bandwidth, SilvermanBandwidth(xs, 2));
  const double hy = std::max(options.min_centre_bandwidth, SilvermanBandwidth(ys, 2));
  const double self_r = 1.0 / (2.0 * std::numbers::pi * hx * hy);
  for (size_t i = 0; i < centres.size(); ++i) {
    double others = 0.0;
    for (size_t k = 0; k < centres.size(); ++k) {
      const double dx = (centres[i].x() - centres[k].x()) / hx, dy = (centres[i].y() - centres[k].y()) / hy;
      if (k != i) others += self_r * std::exp(-0.5 * (dx * dx + dy * dy));
    }
    sum += log_density(others, self_r);
  }
  double cs = 0.0, sn = 0.0;
  for (const double a : angles) {
    cs += std::cos(a);
    sn += std::sin(a);
  }
  const double m = static_cast<double>(angles.size());
  const double sigma = std::sqrt(-2.0 * std::log(std::clamp(std::hypot(cs, sn) / m, 1e-12, 1.0)));
  const double h = std::clamp(1.06 * sigma * std::pow(m, -0.2), options.min_direction_bandwidth, std::numbers::pi);
  const double self_t = 1.0 / (std::sqrt(2.0 * std::numbers::pi) * h);
  for (size_t i = 0; i < angles.size(); ++i) {
    double others = 0.0;
    for (size_t k = 0; k < angles.size(); ++k) {
      const double d = std::remainder(angles[i] - angles[k], 2.0 * std::numbers::pi) / h;
      if (k != i) others += self_t * std::exp(-0.5 * d * d);
    }
    sum += log_density(others, self_t);
  }
  return -sum / n;
}

// Rotations about scattered centres, translations along two axes both ways, and identities.
std::vector<ScaledTwist> MixedTwists(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> x(200.0, 30.0), y(-50.0, 5.0), axis(0.3, 0.1);
  std::uniform_int_distribution<int> kind(0, 9);
  std::vector<ScaledTwist> taus;
  for (int i = 0; i < n; ++i) {
    const int k = kind(rng);
    if (k < 6) taus.push_back(Rotation(0.5, {x(rng), y(rng)}));
    else if (k < 9) taus.push_back(Translation(2.0, axis(rng) + (k == 8 ? std::numbers::pi : 0.0) + (i % 3 == 0 ? 1.5 : 0.0)));
    else taus.emplace_back();
  }
  return taus;
}

TEST(MotionEntropy, ExactSumsEqualTheScalarEstimator) {
  for (std::uint64_t seed = 21; seed <= 24; ++seed) {
    const auto taus = MixedTwists(seed, 700);
    EntropyOptions exact;
    exact.method = MiMethod::kExact;
    EXPECT_NEAR(ScaledTwistEntropy(taus, exact), ScalarScaledTwistEntropy(taus, exact), 1e-4) << "seed " << seed;
    exact.leave_one_out = false;
    EXPECT_NEAR(ScaledTwistEntropy(taus, exact), ScalarScaledTwistEntropy(taus, exact), 1e-4) << "seed " << seed;
  }
  // An exact joint: every centre the same to rounding, on the bandwidth's 1e-6 floor.
  std::vector<ScaledTwist> joint(300, Rotation(0.4, {321.5, -87.25}));
  for (size_t k = 0; k < joint.size(); k += 2) joint[k].u.x() += 1e-7;
  EntropyOptions exact;
  exact.method = MiMethod::kExact;
  EXPECT_NEAR(ScaledTwistEntropy(joint, exact), ScalarScaledTwistEntropy(joint, {}), 1e-4);
}

// Up to SampledSumOptions::exact_up_to samples a kind is summed exactly. Beyond, the drawn
// references keep each entropy within its stated standard error (the tolerance): over 20 seeds of
// 6 000 twists, within twice the tolerance in at least 17 (about 19 expected) and never beyond four
// times it, at the default tolerance and at a fifth of it.
TEST(MotionEntropy, SampledSumsAreExactUpToTheirLimitAndWithinTheToleranceBeyond) {
  EntropyOptions exact, sampled;
  exact.method = MiMethod::kExact;
  const auto small = MixedTwists(31, 900);  // no kind has more than 1 024 samples
  EXPECT_DOUBLE_EQ(ScaledTwistEntropy(small, sampled), ScaledTwistEntropy(small, exact));
  for (const double tolerance : {sampled.sampled.tolerance, sampled.sampled.tolerance / 5.0}) {
    sampled.sampled.tolerance = tolerance;
    int within_two = 0;
    for (std::uint64_t seed = 32; seed < 52; ++seed) {
      const auto taus = MixedTwists(seed, 6000);
      const double error = std::abs(ScaledTwistEntropy(taus, sampled) - ScaledTwistEntropy(taus, exact));
      within_two += error <= 2.0 * tolerance;
      EXPECT_LE(error, 4.0 * tolerance) << "seed " << seed << ", tolerance " << tolerance;
    }
    EXPECT_GE(within_two, 17) << "tolerance " << tolerance;
  }
}

}  // namespace
}  // namespace topo
