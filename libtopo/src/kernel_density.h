// The leave-one-out kernel density sum both MI estimators share (Eq. 13 with alpha = 1 / (n - 1)).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "kernel_rows.h"
#include "libtopo/mi_method.h"

namespace topo {

inline std::vector<size_t> AllOf(size_t n) {
  std::vector<size_t> all(n);
  std::iota(all.begin(), all.end(), size_t{0});
  return all;
}

// The rows `indices` of a column-major array, gathered a column at a time (Eigen's indexed view
// gathers a row at a time across the columns: measured, a third of a sampled MI's time).
template <typename Array>
Array RowsOf(const Array& a, const std::vector<size_t>& indices) {
  Array rows(static_cast<Eigen::Index>(indices.size()), a.cols());
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    const auto* from = a.col(c).data();
    auto* to = rows.col(c).data();
    for (size_t k = 0; k < indices.size(); ++k) to[k] = from[indices[k]];
  }
  return rows;
}

// How SumLogDensity sums: MiMethod, its references, and leave-one-out or resubstitution (each
// sample's density with itself included, which is biased low).
struct KernelSumOptions {
  MiMethod method = MiMethod::kSampled;
  SampledSumOptions sampled;
  bool leave_one_out = true;
};

// A kind of motion's summed log density and the variance that drawing its references leaves in
// it (zero when every other sample is summed).
struct LogDensitySum {
  double sum = 0.0;
  double variance = 0.0;
};

namespace kernel_density_detail {

// The sum over the m samples of log density against `drawn` (indices of samples) alone.
//
// Each sample t's density is a mean over the references scaled to all m - 1 others. Its error,
// to first order, is sum_t w_t (others_t' - others_t) with w_t = d log(density_t) / d others_t,
// and others_t' = (m - 1) / r sum_{s drawn} K(t, s). So the summed error is (m - 1) / r times a
// sum over the r drawn references of b_s = sum_t w_t K(t, s): a mean of r draws without
// replacement from m, whose variance is (m - 1)² var(b) / r (1 - r / m). Samples whose density
// sits on its floor (1 / n) carry none of it.
template <typename Samples>
LogDensitySum SumAgainst(const Samples& samples, const std::vector<size_t>& drawn, double log_self, float scale,
                         size_t n, bool leave_one_out) {
  const size_t m = samples.size(), r = drawn.size();
  const Samples references = samples.Subset(drawn);
  std::vector<Eigen::Index> as_reference(m, -1);
  for (size_t k = 0; k < r; ++k) as_reference[drawn[k]] = static_cast<Eigen::Index>(k);
  const double nd = static_cast<double>(n), others = static_cast<double>(m) - 1.0;
  LogDensitySum result;
  Eigen::ArrayXf kernel;
  Eigen::ArrayXf influence = Eigen::ArrayXf::Zero(static_cast<Eigen::Index>(r));
  for (size_t t = 0; t < m; ++t) {
    samples.RowSquaredDistances(t, references, kernel);
    // A term that underflows (below e^-88) is far below the 1 / n bound.
    ExpScaled(kernel.data(), r, scale);
    if (as_reference[t] >= 0) kernel(as_reference[t]) = 0.0F;
    const double summed = static_cast<double>(r) - (as_reference[t] >= 0 ? 1.0 : 0.0);
    const double mean = summed > 0.0 ? static_cast<double>(kernel.sum()) / summed : 0.0;
    const double others_sum = mean * others;
    double density = (others_sum + 1.0) / nd, weight = 1.0 / (others_sum + 1.0);
    if (leave_one_out) {
      density = others_sum / (nd - 1.0);
      weight = 1.0 / others_sum;
      if (density < 1.0 / nd) density = 1.0 / nd, weight = 0.0;
    }
    double log_density = std::log(density);
    if (weight > 0.0 && summed < others) {
      influence += static_cast<float>(weight) * kernel;
      // The log of a sampled mean is low by about var(mean) / (2 mean²) (second order): with 64
      // references, by 0.15-0.2 nat of a 2-D entropy (motion_entropy_test.cc), several standard
      // errors, so it is put back from the drawn values' own variance.
      const double mean_square = static_cast<double>(kernel.square().sum()) / summed;
      const double var_kernel = std::max(0.0, (mean_square - mean * mean) * summed / (summed - 1.0));
      const double var_mean = var_kernel / summed * (1.0 - summed / others);
      log_density += 0.5 * var_mean * (others * weight) * (others * weight);
    }
    result.sum += log_self + log_density;
  }
  if (r < m && r > 1) {
    const Eigen::ArrayXd b = influence.cast<double>();
    const double var_b = (b - b.mean()).square().sum() / static_cast<double>(r - 1);
    const double rd = static_cast<double>(r);
    result.variance = others * others * var_b / rd * (1.0 - rd / static_cast<double>(m));
  }
  return result;
}

}  // namespace kernel_density_detail

// Sum over the m samples of one kind of motion of log density, each counted against all n motions
// so that kinds mix with no weights of their own: sum_s!=t K(t, s) / (n - 1), where K(t, s) =
// exp(log_self + scale d²(t, s)) and exp(log_self) = K(0). A sample alone in its neighbourhood
// is bounded by its own weight K(0) / n.
//
// kExact sums over every other sample. kSampled sums over references drawn at random (a fixed
// seed) and scales each mean to all m - 1 others; the self term is left out inside that sum,
// never subtracted afterwards. It first draws sampled.first references, measures the variance
// they leave (SumAgainst), and if the kind's share of the entropy (sum / n) is then less certain
// than the tolerance allows it, sampled.tolerance sqrt(m / n) (so that the kinds of one entropy
// add up to at most the tolerance), draws as many as that variance says are needed, at most
// sampled.most, and sums again over those.
//
// Samples provide size(), Subset(indices) and RowSquaredDistances(t, others, d2): d² of sample t
// from each of `others`, in single precision (the kernel needs d² to a relative 1e-7, not to an
// absolute one).
template <typename Samples>
LogDensitySum SumLogDensity(const Samples& samples, double log_self, float scale, size_t n,
                            const KernelSumOptions& options) {
  const size_t m = samples.size();
  if (m == 0) return {};
  const SampledSumOptions& sampled = options.sampled;
  if (options.method == MiMethod::kExact || m <= std::max<size_t>({sampled.exact_up_to, sampled.first, 2})) {
    return kernel_density_detail::SumAgainst(samples, AllOf(m), log_self, scale, n, options.leave_one_out);
  }
  std::vector<size_t> order = AllOf(m);
  std::mt19937_64 rng(m);
  std::shuffle(order.begin(), order.end(), rng);
  const auto first = [&](size_t r) {
    return std::vector<size_t>(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(std::min(r, m)));
  };
  LogDensitySum result =
      kernel_density_detail::SumAgainst(samples, first(sampled.first), log_self, scale, n, options.leave_one_out);
  const double nd = static_cast<double>(n);
  const double allowed = sampled.tolerance * sampled.tolerance * static_cast<double>(m) * nd;  // of the sum
  if (result.variance <= allowed || sampled.most <= sampled.first) return result;
  // var ~ 1 / r - 1 / m: the references that bring it to the allowed variance, with a margin for
  // the variance's own scatter.
  const double md = static_cast<double>(m);
  const double per_inverse_r = result.variance / (1.0 / static_cast<double>(sampled.first) - 1.0 / md);
  const double inverse_r = allowed / (1.25 * per_inverse_r) + 1.0 / md;
  const auto wanted = static_cast<size_t>(std::ceil(1.0 / inverse_r));
  const size_t r = std::min({m, sampled.most, std::max(wanted, 2 * sampled.first)});
  return kernel_density_detail::SumAgainst(samples, first(r), log_self, scale, n, options.leave_one_out);
}

}  // namespace topo
