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

namespace kernel_density_detail {

// Each sample's kernel sums over references order[0, r): of K (s1) and, with r < m, of K² (s2),
// itself left out.
struct RowSums {
  explicit RowSums(size_t m) : s1(m, 0.0), s2(m, 0.0) {}
  std::vector<double> s1, s2;
};

// One sample's density from its sums over `summed` references scaled to all m - 1 others, and
// its weight d log(density) / d others_sum (0 where the density sits on its floor, 1 / n).
struct Density {
  double value, weight;
};
inline Density DensityOf(double s1, double summed, size_t m, size_t n, bool leave_one_out) {
  const double nd = static_cast<double>(n);
  const double others_sum = summed > 0.0 ? s1 / summed * (static_cast<double>(m) - 1.0) : 0.0;
  if (!leave_one_out) return {(others_sum + 1.0) / nd, 1.0 / (others_sum + 1.0)};
  if (others_sum / (nd - 1.0) < 1.0 / nd) return {1.0 / nd, 0.0};
  return {others_sum / (nd - 1.0), 1.0 / others_sum};
}

// Its log. A sampled mean's log is low by about var(mean) / (2 mean²) (second order): with 64
// references, by 0.15-0.2 nat of a 2-D entropy (measured on motion_entropy_test.cc's twists),
// several standard errors, so it is put back from the drawn values' own variance (s2, the sum
// of their squares).
inline double LogDensityOf(double s1, double s2, double summed, size_t m, size_t n, bool leave_one_out) {
  const Density density = DensityOf(s1, summed, m, n, leave_one_out);
  const double others = static_cast<double>(m) - 1.0;
  double value = std::log(density.value);
  if (density.weight > 0.0 && summed < others && summed > 1.0) {
    const double mean = s1 / summed;
    const double var_kernel = std::max(0.0, (s2 / summed - mean * mean) * summed / (summed - 1.0));
    const double var_mean = var_kernel / summed * (1.0 - summed / others);
    value += 0.5 * var_mean * (others * density.weight) * (others * density.weight);
  }
  return value;
}

// Adds to `sums` each sample's kernel over references order[begin, end), where position[t] is
// sample t's place in `order` (its own term is left out), and returns the variance that drawing
// order[0, end) leaves in the summed log density, measured on the references just added.
//
// Each sample t's density is a mean over the references scaled to all m - 1 others. Its error,
// to first order, is w_t (others_t' - others_t) with w_t = d log(density_t) / d others_t, and
// others_t' = (m - 1) / r sum_{s drawn} K(t, s). So the summed error is (m - 1) / r times a sum
// over the r drawn references of b_s = sum_t w_t K(t, s): a mean of r draws without replacement
// from m, whose variance is (m - 1)² var(b) / r (1 - r / m). var(b) is estimated from the
// references order[begin, end), with each w_t from the sums over all of order[0, end).
template <typename Samples>
double AddRowSums(const Samples& samples, const std::vector<size_t>& order, const std::vector<size_t>& position,
                  size_t begin, size_t end, float scale, size_t n, bool leave_one_out, RowSums& sums) {
  const size_t m = samples.size(), r = end - begin;
  const Samples references =
      samples.Subset(std::vector<size_t>(order.begin() + static_cast<std::ptrdiff_t>(begin),
                                         order.begin() + static_cast<std::ptrdiff_t>(end)));
  const bool sampled = end < m;
  Eigen::ArrayXf kernel;
  Eigen::ArrayXf influence = Eigen::ArrayXf::Zero(sampled ? static_cast<Eigen::Index>(r) : 0);
  for (size_t t = 0; t < m; ++t) {
    samples.RowSquaredDistances(t, references, kernel);
    // A term that underflows (below e^-88) is far below the 1 / n bound.
    ExpScaled(kernel.data(), r, scale);
    if (position[t] >= begin && position[t] < end) kernel(static_cast<Eigen::Index>(position[t] - begin)) = 0.0F;
    sums.s1[t] += static_cast<double>(kernel.sum());
    if (!sampled) continue;
    sums.s2[t] += static_cast<double>(kernel.square().sum());  // for the log's bias
    const double summed = static_cast<double>(end) - (position[t] < end ? 1.0 : 0.0);
    const double weight = DensityOf(sums.s1[t], summed, m, n, leave_one_out).weight;
    if (weight > 0.0) influence += static_cast<float>(weight) * kernel;
  }
  if (!sampled || r < 2) return 0.0;
  const Eigen::ArrayXd b = influence.cast<double>();
  const double rd = static_cast<double>(end), others = static_cast<double>(m) - 1.0;
  return others * others * (b - b.mean()).square().sum() / (static_cast<double>(r) - 1.0) / rd *
         (1.0 - rd / static_cast<double>(m));
}

}  // namespace kernel_density_detail

// Sum over the m samples of one kind of motion of log density, each counted against all n motions
// so that kinds mix with no weights of their own: sum_s!=t K(t, s) / (n - 1), where K(t, s) =
// exp(log_self + scale d²(t, s)) and exp(log_self) = K(0). A sample alone in its neighbourhood
// is bounded by its own weight K(0) / n.
//
// kExact sums over every other sample. kSampled sums over references drawn at random (a fixed
// seed) and scales each mean to all m - 1 others; the self term is left out inside that sum,
// never subtracted afterwards. It first draws sampled.first references (at most sampled.most)
// and measures the variance they leave (AddRowSums). While the kind's share of the entropy
// (sum / n) is less certain than the tolerance allows it, sampled.tolerance sqrt(m / n) (so that
// the kinds of one entropy add up to at most the tolerance), it draws as many more as that
// variance says are needed, up to sampled.most in all, and measures the variance again on those.
//
// Samples provide size(), Subset(indices) and RowSquaredDistances(t, others, d2): d² of sample t
// from each of `others`, in single precision (the kernel needs d² to a relative 1e-7, not to an
// absolute one).
template <typename Samples>
double SumLogDensity(const Samples& samples, double log_self, float scale, size_t n, const KernelSumOptions& options) {
  const size_t m = samples.size();
  if (m == 0) return 0.0;
  const SampledSumOptions& sampled = options.sampled;
  std::vector<size_t> order = AllOf(m);
  size_t r = m;
  if (options.method == MiMethod::kSampled && m > std::max<size_t>({sampled.exact_up_to, sampled.first, 2})) {
    std::mt19937_64 rng(m);
    std::shuffle(order.begin(), order.end(), rng);
    r = std::min(sampled.first, sampled.most);
  }
  std::vector<size_t> position(m);
  for (size_t k = 0; k < m; ++k) position[order[k]] = k;
  kernel_density_detail::RowSums sums(m);
  double variance =
      kernel_density_detail::AddRowSums(samples, order, position, 0, r, scale, n, options.leave_one_out, sums);
  const double nd = static_cast<double>(n), md = static_cast<double>(m);
  const double allowed = sampled.tolerance * sampled.tolerance * md * nd;  // of the sum
  const size_t most = std::min(m, sampled.most);
  while (r < most && variance > allowed) {
    // var ~ 1 / r - 1 / m: the references that bring it to the allowed variance, with a margin
    // for the variance's own scatter, and at least twice as many as now.
    const double per_inverse_r = variance / (1.0 / static_cast<double>(r) - 1.0 / md);
    const auto wanted = static_cast<size_t>(std::ceil(1.0 / (allowed / (1.25 * per_inverse_r) + 1.0 / md)));
    const size_t more = std::min(most, std::max(wanted, 2 * r));
    variance =
        kernel_density_detail::AddRowSums(samples, order, position, r, more, scale, n, options.leave_one_out, sums);
    r = more;
  }
  double sum = 0.0;
  for (size_t t = 0; t < m; ++t) {
    const double summed = static_cast<double>(r) - (position[t] < r ? 1.0 : 0.0);
    sum += log_self +
           kernel_density_detail::LogDensityOf(sums.s1[t], sums.s2[t], summed, m, n, options.leave_one_out);
  }
  return sum;
}

}  // namespace topo
