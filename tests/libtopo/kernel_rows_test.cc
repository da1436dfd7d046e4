// The vectorised kernel loops against the library functions they stand in for.
#include "kernel_rows.h"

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

}  // namespace
