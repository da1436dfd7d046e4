// The vectorised kernel loops against the library functions they stand in for.
#include "kernel_rows.h"

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace {

// Single precision's rounding of a log2(e) alone leaves 6e-8 |a| relative: the bound is that and
// the polynomial's 3e-7.
TEST(ExpScaled, MatchesExpToSinglePrecisionAndIsZeroBelowItsRange) {
  std::vector<float> x;
  for (int k = 0; k <= 100000; ++k) x.push_back(0.0009F * static_cast<float>(k));  // 0 to 90
  std::vector<float> y = x;
  topo::ExpScaled(y.data(), y.size(), -1.0F);
  double worst = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double want = std::exp(-static_cast<double>(x[k]));
    if (x[k] < 87.0F) worst = std::max(worst, std::abs(y[k] - want) / want / (3.0 + x[k]));
    if (x[k] > 88.1F) {
      EXPECT_EQ(y[k], 0.0F) << x[k];
    }
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(y[0], 1.0F);
  // The scale goes with the argument: exp(-0.5 * 4) = exp(-2).
  std::vector<float> four{4.0F};
  topo::ExpScaled(four.data(), 1, -0.5F);
  EXPECT_NEAR(four[0], std::exp(-2.0), 1e-6 * std::exp(-2.0));
}

// From the turns of rounding (1e-16) to a half turn, each log to the single-precision rounding of
// theta (3e-7) and of the log itself (|log theta| 6e-8), and a long sum to the same per term.
TEST(SumLogTurnAngles, MatchesLogOfTheAngleFromTinyToAHalfTurn) {
  std::vector<double> s, c, want;
  for (int k = 0; k <= 20000; ++k) {
    const double theta = std::exp(std::log(1e-16) + (std::log(std::acos(-1.0)) - std::log(1e-16)) * k / 20000.0);
    s.push_back(std::sin(theta / 2.0));
    c.push_back(std::cos(theta / 2.0));
    want.push_back(std::log(theta));
  }
  double worst = 0.0, total = 0.0, bound = 0.0;
  for (size_t k = 0; k < s.size(); ++k) {
    const double allowed = 3e-7 + 1.2e-7 * std::abs(want[k]);
    worst = std::max(worst, std::abs(topo::SumLogTurnAngles(&s[k], &c[k], 1) - want[k]) / allowed);
    total += want[k];
    bound += allowed;
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_NEAR(topo::SumLogTurnAngles(s.data(), c.data(), s.size()), total, bound);
  // An angle below single precision's range counts at its least normal.
  const double tiny_s = 1e-45, one = 1.0;
  EXPECT_NEAR(topo::SumLogTurnAngles(&tiny_s, &one, 1), std::log(1.17549435e-38), 1.2e-7 * 88.0);
}

// Lengths that fill the eight lanes, leave a tail, and are all tail, against sums in double.
TEST(KernelRowMoments, SumsWeightedPlainAndSquaredAtEveryLength) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> uniform(0.0F, 1.0F);
  for (const size_t n : {0U, 1U, 7U, 8U, 9U, 300U, 1027U}) {
    std::vector<float> k(n), w(n), b(n, 0.5F);
    double weighted = 0.0, plain = 0.0, squares = 0.0;
    for (size_t r = 0; r < n; ++r) {
      k[r] = uniform(rng);
      w[r] = 1.0F + std::floor(3.0F * uniform(rng));
      weighted += static_cast<double>(w[r]) * k[r];
      plain += k[r];
      squares += static_cast<double>(k[r]) * k[r];
    }
    std::array<float, 3> moments{-1.0F, -1.0F, -1.0F};
    topo::KernelRowMoments(k.data(), w.data(), n, moments.data());
    EXPECT_NEAR(moments[0], weighted, 1e-6 * (1.0 + weighted)) << n;
    EXPECT_NEAR(moments[1], plain, 1e-6 * (1.0 + plain)) << n;
    EXPECT_NEAR(moments[2], squares, 1e-6 * (1.0 + squares)) << n;
    topo::AddScaled(b.data(), k.data(), n, 2.0F);
    for (size_t r = 0; r < n; ++r) ASSERT_FLOAT_EQ(b[r], 0.5F + 2.0F * k[r]);
  }
}

TEST(AxisAngleSquared, MatchesTheAngleBetweenAxesIncludingTinyOnes) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d u = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  std::vector<Eigen::Vector3d> others;
  for (int k = 0; k < 3000; ++k) {
    // Spread over every angle, and a third within a milliradian, where acos in single precision
    // would be off by its whole size.
    const Eigen::Vector3d v = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    others.push_back(k % 3 == 0 ? (u + 1e-3 * std::abs(g(rng)) * v.cross(u).normalized()).normalized() : v);
  }
  std::vector<float> xs, ys, zs;
  for (const auto& v : others) {
    xs.push_back(static_cast<float>(v.x()));
    ys.push_back(static_cast<float>(v.y()));
    zs.push_back(static_cast<float>(v.z()));
  }
  const std::vector<const float*> columns{xs.data(), ys.data(), zs.data()};
  const std::vector<float> uf{static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())};
  std::vector<float> out(others.size());
  topo::AxisAngleSquared(columns.data(), uf.data(), others.size(), out.data());
  double worst = 0.0;
  for (size_t k = 0; k < others.size(); ++k) {
    const double angle = std::acos(std::min(1.0, std::abs(u.dot(others[k]))));
    // Single precision's unit vectors are themselves off by about 1e-7 rad.
    worst = std::max(worst, std::abs(std::sqrt(static_cast<double>(out[k])) - angle) / (angle + 1e-5));
  }
  EXPECT_LT(worst, 1e-2);
}

// The pair loops (one pair of samples a slot, for the bandwidths' median) give what the row loops
// give for the same two samples, bit for bit: both compute one formula.
TEST(PairSquaredDistances, EqualTheRowLoopsForTheSamePairs) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  constexpr std::size_t n = 200;
  std::vector<std::vector<double>> lines(topo::kAxisLineFeatures, std::vector<double>(n));
  std::vector<std::vector<float>> units(3, std::vector<float>(n));
  for (std::size_t r = 0; r < n; ++r) {
    for (int c = 0; c < topo::kAxisLineFeatures; ++c) lines[c][r] = g(rng);
    Eigen::Vector3f u(static_cast<float>(g(rng)), static_cast<float>(g(rng)), static_cast<float>(g(rng)));
    u.normalize();
    for (int c = 0; c < 3; ++c) units[c][r] = u[c];
  }
  std::vector<const double*> line_columns;
  for (const auto& c : lines) line_columns.push_back(c.data());
  std::vector<const float*> unit_columns;
  for (const auto& c : units) unit_columns.push_back(c.data());
  std::vector<std::size_t> a, b;
  std::uniform_int_distribution<std::size_t> any(0, n - 1);
  for (int k = 0; k < 500; ++k) a.push_back(any(rng)), b.push_back(any(rng));
  std::vector<float> pairs(a.size()), row(n);
  topo::AxisLinePairSquaredDistances(line_columns.data(), a.data(), b.data(), a.size(), 1e-9, pairs.data());
  for (std::size_t k = 0; k < a.size(); ++k) {
    std::vector<double> features;
    for (const auto& c : lines) features.push_back(c[a[k]]);
    topo::AxisLineSquaredDistances(line_columns.data(), features.data(), n, 1e-9, row.data());
    ASSERT_EQ(pairs[k], row[b[k]]) << "pair " << k;
  }
  topo::AxisAnglePairSquared(unit_columns.data(), a.data(), b.data(), a.size(), pairs.data());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const float u[3] = {units[0][a[k]], units[1][a[k]], units[2][a[k]]};
    topo::AxisAngleSquared(unit_columns.data(), u, n, row.data());
    ASSERT_EQ(pairs[k], row[b[k]]) << "pair " << k;
  }
}

}  // namespace
