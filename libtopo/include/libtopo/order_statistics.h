// Order statistics: the k-th smallest and the median of doubles by selection, and the median of
// many floats found faster than std::nth_element finds it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace topo {

// The k-th smallest of `values` (k from 0, below size()), by selection: linear, not n log n.
// Reorders `values`.
inline double SelectKth(std::span<double> values, std::size_t k) {
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

// The upper median of `values` (the one at size() / 2 in sorted order), NaN for none. Reorders
// `values`.
inline double SelectUpperMedian(std::span<double> values) {
  return values.empty() ? NAN : SelectKth(values, values.size() / 2);
}

// The upper median of `values` (none NaN): the value std::nth_element puts at size() / 2, by
// one pass counting the values' leading 12 bits and a selection among those that share the
// median's. A float's bits, with the sign bit set for positive values and every bit flipped for
// negative ones, order as unsigned integers as the floats do. nth_element over all of them,
// mispredicting half its comparisons, took a tenth of a sampled 3-D MI's time (4 096 values a
// bandwidth).
inline float UpperMedian(std::span<const float> values) {
  const std::size_t rank = values.size() / 2;
  const auto leading_bits = [](float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return ((bits & 0x80000000U) != 0 ? ~bits : bits | 0x80000000U) >> 20;
  };
  std::vector<std::uint32_t> counts(std::size_t{1} << 12, 0);
  for (const float v : values) ++counts[leading_bits(v)];
  std::uint32_t bin = 0;
  std::size_t below = 0;
  while (below + counts[bin] <= rank) below += counts[bin++];
  std::vector<float> in_bin;
  in_bin.reserve(counts[bin]);
  for (const float v : values) {
    if (leading_bits(v) == bin) in_bin.push_back(v);
  }
  std::nth_element(in_bin.begin(), in_bin.begin() + static_cast<std::ptrdiff_t>(rank - below), in_bin.end());
  return in_bin[rank - below];
}

}  // namespace topo
