// The sampled sums' stratified draws, and the variance they state.
#include "kernel_density.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace {

using topo::kernel_density_detail::StratifiedDraw;

// Values along the recording: scatter at random, or a smooth trend.
struct Values {
  std::vector<double> scatter, trend;
  double Total(const std::vector<double>& y) const {
    double total = 0.0;
    for (const double v : y) total += v;
    return total;
  }
};
Values SomeValues(size_t total) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  Values values;
  for (size_t t = 0; t < total; ++t) {
    values.scatter.push_back(3.0 + normal(rng));
    const double x = static_cast<double>(t) / static_cast<double>(total);
    values.trend.push_back(std::sin(6.0 * std::numbers::pi * x) + 0.5 * x);
  }
  return values;
}

// A stratified draw holds one sample a stratum at every size, nested as it grows by any count,
// its strata tiling the recording, and ends with every sample.
TEST(StratifiedDraw, HoldsOneSampleAStratumAsItGrows) {
  for (const size_t m : {1000U, 3999U}) {
    for (const double factor : {2.0, 1.3}) {
      StratifiedDraw draw(m, 100, 3);
      std::vector<size_t> before = draw.at();
      while (!draw.all()) {
        const auto count = static_cast<size_t>(std::ceil((factor - 1.0) * static_cast<double>(before.size())));
        const std::vector<size_t> added = draw.Grow(count);
        const std::vector<size_t>& at = draw.at();
        ASSERT_EQ(at.size(), before.size() + added.size());
        if (!draw.all()) {
          ASSERT_EQ(added.size(), count);
        }
        size_t next = 0;
        for (size_t h = 0; h < at.size(); ++h) {
          const auto [lo, hi] = draw.Stratum(h);
          ASSERT_EQ(lo, next);
          ASSERT_TRUE(at[h] >= lo && at[h] < hi) << m << " " << h;
          next = hi;
        }
        EXPECT_EQ(next, m);
        std::vector<size_t> kept = at;
        std::sort(kept.begin(), kept.end());
        for (const size_t t : before) EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), t));
        before = at;
      }
      std::vector<size_t> every(m);
      std::iota(every.begin(), every.end(), size_t{0});
      EXPECT_EQ(draw.at(), every);
    }
  }
}

// Over many stratified draws of 200 of 4 000, with equal strata and with a third of them split:
// the stated variance is the mean squared error, on scatter and on a smooth trend (residuals
// from the local line take out the trend between strata, which the draw does not have). Fewer
// than three strata state no variance they could hold.
TEST(StratifiedDraw, StatesTheErrorOfScatterAndOfASmoothTrend) {
  constexpr size_t kTotal = 4000, kDrawn = 200;
  constexpr int kDraws = 400;
  const Values values = SomeValues(kTotal);
  for (const bool smooth : {false, true}) {
    const std::vector<double>& y = smooth ? values.trend : values.scatter;
    for (const size_t split : {size_t{0}, kDrawn / 3}) {
      double squared_error = 0.0, stated = 0.0;
      for (int draw = 0; draw < kDraws; ++draw) {
        StratifiedDraw drawn(kTotal, kDrawn, 100 + static_cast<std::uint64_t>(draw));
        drawn.Grow(split);
        std::vector<double> at_y;
        double sum = 0.0;
        for (size_t h = 0; h < drawn.at().size(); ++h) {
          at_y.push_back(y[drawn.at()[h]]);
          sum += drawn.Size(h) * at_y.back();
        }
        const double error = sum - values.Total(y);
        squared_error += error * error / kDraws;
        stated += drawn.SumVariance(at_y) / kDraws;
      }
      EXPECT_NEAR(stated / squared_error, 1.0, 0.2) << (smooth ? "trend" : "scatter") << ", " << split << " split";
    }
  }
  const StratifiedDraw two(kTotal, 2, 1);
  EXPECT_EQ(two.SumVariance({values.trend[two.at()[0]], values.trend[two.at()[1]]}),
            std::numeric_limits<double>::infinity());
}

}  // namespace
