#include "libtopo/order_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace {

float NthElementMedian(std::vector<float> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

// Against nth_element at every size from 1 to 300 and at 4 096, on squared distances, values of
// both signs and many magnitudes, ties (rounded values, one value repeated), zeros of both signs
// and infinities.
TEST(UpperMedian, IsTheOrderStatisticNthElementGives) {
  std::mt19937_64 rng(12);
  std::normal_distribution<float> g(0.0F, 1.0F);
  std::uniform_real_distribution<float> exponent(-30.0F, 30.0F);
  int compared = 0;
  for (int kind = 0; kind < 5; ++kind) {
    for (size_t n = 1; n <= 300 || n == 4096; n = n == 300 ? 4096 : n == 4096 ? 4097 : n + 1) {
      std::vector<float> values(n);
      for (float& v : values) {
        switch (kind) {
          case 0: v = g(rng) * g(rng); break;                                      // both signs
          case 1: v = g(rng) * g(rng) + g(rng) * g(rng); break;                    // squared-distance like
          case 2: v = std::copysign(std::exp2(exponent(rng)), g(rng)); break;      // many magnitudes
          case 3: v = std::round(g(rng) * 2.0F); break;                            // ties
          default: v = n % 3 == 0 ? 5.0F : (g(rng) > 1.5F ? std::numeric_limits<float>::infinity() : -0.0F); break;
        }
      }
      const float expected = NthElementMedian(values);
      EXPECT_EQ(topo::UpperMedian(values), expected) << "kind " << kind << ", " << n << " values";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 5 * 301);
}

// Selection gives the sorted order's k-th value, ties and all, and no median of nothing.
TEST(SelectKth, IsTheSortedValueAtK) {
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<int> small(-20, 20);
  for (size_t n = 1; n <= 60; ++n) {
    std::vector<double> values(n);
    for (double& v : values) v = 0.5 * small(rng);
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    for (size_t k = 0; k < n; ++k) {
      std::vector<double> shuffled = values;
      EXPECT_EQ(topo::SelectKth(shuffled, k), sorted[k]) << n << " values, k " << k;
    }
    std::vector<double> shuffled = values;
    EXPECT_EQ(topo::SelectUpperMedian(shuffled), sorted[n / 2]) << n << " values";
  }
  EXPECT_TRUE(std::isnan(topo::SelectUpperMedian(std::span<double>{})));
}

}  // namespace
