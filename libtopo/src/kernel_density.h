// The leave-one-out kernel density sum both MI estimators share (Eq. 13 with alpha = 1 / (n - 1)).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>
#include <random>
#include <utility>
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

// A spread order of [0, m): the Kronecker sequence floor(m (start + k phi mod 1)), phi the
// golden ratio's fractional part, each term moved on to the next index not yet taken. Any run of
// its terms is spread evenly over [0, m) (before the moves, the gaps between them take at most
// three lengths), and samples come in frame order: a run is a sample stratified over the
// recording's time, along which the motion, and every sum over it, changes smoothly. Measured on
// `synth humanoid`'s 3-D MI over 4 000 frames (seeds 1 and 2), every density evaluated: with 256
// references drawn this way the MI's rms error is 0.023 nat, against 0.060 drawn at random, and
// it halves as they double, where at random it falls by a fifth.
class SpreadOrder {
 public:
  SpreadOrder(size_t m, double start) : taken_(m, false), next_(start) {}
  // Its terms [begin, end), end at most m.
  std::vector<size_t> Run(size_t begin, size_t end) {
    constexpr double kPhi = 0.6180339887498949;
    const size_t m = taken_.size();
    while (order_.size() < end) {
      size_t i = std::min(m - 1, static_cast<size_t>(next_ * static_cast<double>(m)));
      while (taken_[i]) i = i + 1 == m ? 0 : i + 1;
      taken_[i] = true;
      order_.push_back(i);
      next_ += kPhi;
      if (next_ >= 1.0) next_ -= 1.0;
    }
    return {order_.begin() + static_cast<std::ptrdiff_t>(begin), order_.begin() + static_cast<std::ptrdiff_t>(end)};
  }

 private:
  std::vector<bool> taken_;
  std::vector<size_t> order_;
  double next_;
};

// The variance of N / n sum_k y_k as an estimate of the sum of y over all N, where the n values
// y_k were taken at the distinct positions `at`, spread evenly over the N: from their successive
// differences in position order (the estimator of systematic sampling). On a smooth trend it
// can understate the error (kernel_density_test.cc); over the references of `synth humanoid`'s
// MI it overstated it (errors against kExact about 0.36 of the standard error it gave).
inline double SpreadSumVariance(const std::vector<size_t>& at, const std::vector<double>& y, size_t total) {
  const size_t count = at.size();
  if (count < 2) return 0.0;
  std::vector<double> in_order(total, std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < count; ++k) in_order[at[k]] = y[k];
  double squares = 0.0, last = std::numeric_limits<double>::quiet_NaN();
  for (const double v : in_order) {
    if (std::isnan(v)) continue;
    if (!std::isnan(last)) squares += (v - last) * (v - last);
    last = v;
  }
  const double n = static_cast<double>(count), N = static_cast<double>(total);
  return (1.0 - n / N) * N * N / n * squares / (2.0 * (n - 1.0));
}

// A stratified draw of [0, m) that grows. It starts with `count` equal strata, stratum h
// [floor(h m / count), floor((h + 1) m / count)), each holding one sample uniform in it. Growing
// splits some strata in two: a stratum's sample is uniform in the half it fell in, and a new one
// is drawn uniform in the other half, so the draw is again one uniform sample a stratum. Which
// strata split depends on their sizes and places alone, never on the values drawn (the largest
// first, and among equals an order spread over the recording), so that the sum stays unbiased.
//
// Why not SpreadOrder here: the log densities summed over the points change smoothly along the
// recording, and the successive differences of a spread draw understate the error it leaves on
// a smooth trend (its gaps take three lengths, which a sum with equal weights does not see;
// kernel_density_test.cc), where a stratified draw's residuals from the local line state it.
class StratifiedDraw {
 public:
  StratifiedDraw(size_t m, size_t count, std::uint64_t seed) : m_(m), rng_(seed) {
    count = std::min(count, m);
    for (size_t h = 0; h < count; ++h) {
      lo_.push_back(h * m / count);
      hi_.push_back((h + 1) * m / count);
      at_.push_back(Uniform(lo_.back(), hi_.back()));
    }
  }
  // One sample a stratum, in stratum order.
  const std::vector<size_t>& at() const { return at_; }
  bool all() const { return at_.size() == m_; }
  // Stratum h: its first sample and one past its last.
  std::pair<size_t, size_t> Stratum(size_t h) const { return {lo_[h], hi_[h]}; }
  double Size(size_t h) const { return static_cast<double>(hi_[h] - lo_[h]); }
  // Every stratum's size, in stratum order.
  std::vector<double> Sizes() const {
    std::vector<double> sizes;
    for (size_t h = 0; h < at_.size(); ++h) sizes.push_back(Size(h));
    return sizes;
  }
  // Splits `count` strata (all that can split, where fewer can); returns the samples added.
  std::vector<size_t> Grow(size_t count) {
    constexpr double kPhi = 0.6180339887498949;
    const size_t n = at_.size();
    // (size, place in the spread order, stratum) of each stratum that can split.
    std::vector<std::tuple<size_t, double, size_t>> order;
    for (size_t h = 0; h < n; ++h) {
      const double spread = static_cast<double>(h) * kPhi;
      if (hi_[h] - lo_[h] >= 2) order.emplace_back(hi_[h] - lo_[h], spread - std::floor(spread), h);
    }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
      return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) > std::get<0>(b) : std::get<1>(a) < std::get<1>(b);
    });
    order.resize(std::min(count, order.size()));
    std::vector<bool> split(n, false);
    for (const auto& stratum : order) split[std::get<2>(stratum)] = true;
    std::vector<size_t> lo, hi, at, added;
    for (size_t h = 0; h < n; ++h) {
      if (!split[h]) {
        lo.push_back(lo_[h]), hi.push_back(hi_[h]), at.push_back(at_[h]);
        continue;
      }
      const size_t mid = lo_[h] + (hi_[h] - lo_[h]) / 2;
      const bool low = at_[h] < mid;
      added.push_back(low ? Uniform(mid, hi_[h]) : Uniform(lo_[h], mid));
      lo.insert(lo.end(), {lo_[h], mid});
      hi.insert(hi.end(), {mid, hi_[h]});
      at.insert(at.end(), {low ? at_[h] : added.back(), low ? added.back() : at_[h]});
    }
    lo_ = std::move(lo), hi_ = std::move(hi), at_ = std::move(at);
    return added;
  }
  // The variance of sum_h Size(h) y_h (y by stratum) as an estimate of the sum of y over all m:
  // sum_h Size(h)² v_h, v_h the variance of one draw in stratum h (none in a stratum of one),
  // from the residual e of y_c (c = h, or at an end its neighbour) from the line through its
  // neighbours at the strata's centres x: e = y_c - a y_{c-1} - b y_{c+1}, a = (x_{c+1} - x_c) /
  // (x_{c+1} - x_{c-1}), b = 1 - a, whose mean square is v (1 + a² + b²) where the strata's
  // means lie on a line and their v are alike. Strata collapsed in pairs, each pair a stratum of
  // two draws, keep the trend between the pair's means, which the draw does not have: measured
  // on `synth humanoid`'s MI, they stated the points' error at 1 / 0.7 of it. Fewer than three
  // strata do not measure it: infinite, so that the draw grows.
  double SumVariance(const std::vector<double>& y) const {
    if (all()) return 0.0;
    if (y.size() < 3) return std::numeric_limits<double>::infinity();
    const auto centre = [&](size_t h) { return 0.5 * static_cast<double>(lo_[h] + hi_[h]); };
    double variance = 0.0;
    for (size_t h = 0; h < y.size(); ++h) {
      if (hi_[h] - lo_[h] < 2) continue;
      const size_t c = std::clamp<size_t>(h, 1, y.size() - 2);
      const double a = (centre(c + 1) - centre(c)) / (centre(c + 1) - centre(c - 1)), b = 1.0 - a;
      const double e = y[c] - a * y[c - 1] - b * y[c + 1];
      variance += Size(h) * Size(h) * e * e / (1.0 + a * a + b * b);
    }
    return variance;
  }

 private:
  size_t Uniform(size_t lo, size_t hi) { return std::uniform_int_distribution<size_t>(lo, hi - 1)(rng_); }
  size_t m_;
  std::mt19937_64 rng_;
  std::vector<size_t> lo_, hi_, at_;
};

// Each sample's kernel sums over the references drawn so far, of K (s1) and of K² (s2), itself
// left out; `summed`, how many references those are.
struct RowSums {
  explicit RowSums(size_t m) : s1(m, 0.0), s2(m, 0.0), summed(m, 0.0) {}
  std::vector<double> s1, s2, summed;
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
inline double LogDensityOf(const RowSums& sums, size_t t, size_t m, size_t n, bool leave_one_out) {
  return LogDensityOf(sums.s1[t], sums.s2[t], sums.summed[t], m, n, leave_one_out);
}

// Adds to `sums` the kernel of each sample in `points` over the references `references` (a
// sample drawn as its own reference is left out), and returns the variance that drawing
// references as these were, `drawn` in all, leaves in the estimate sum over `points` of
// `point_weights` times log density, measured on `references` (0, and not measured, where
// `point_weights` is empty).
//
// Each sample t's density is a mean over the references scaled to all m - 1 others. Its error,
// to first order, is w_t (others_t' - others_t) with w_t = d log(density_t) / d others_t, and
// others_t' = (m - 1) / r sum_{s drawn} K(t, s). So the summed error is (m - 1) / r times a sum
// over the r drawn references of b_s = sum_t point_weight_t w_t K(t, s): a sum over references
// spread evenly over the m, whose variance is (m - 1)² / m² times SpreadSumVariance's of b.
template <typename Samples>
double AddRowSums(const Samples& samples, const std::vector<size_t>& points, const std::vector<double>& point_weights,
                  const std::vector<size_t>& references, size_t drawn, float scale, size_t n, bool leave_one_out,
                  RowSums& sums) {
  const size_t m = samples.size(), r = references.size();
  const Samples drawn_samples = samples.Subset(references);
  const bool sampled = drawn < m, measured = sampled && !point_weights.empty();
  std::vector<size_t> place(m, r);  // each sample's place among `references`, r where it is not one
  for (size_t k = 0; k < r; ++k) place[references[k]] = k;
  Eigen::ArrayXf kernel;
  Eigen::ArrayXf influence = Eigen::ArrayXf::Zero(measured ? static_cast<Eigen::Index>(r) : 0);
  for (size_t k = 0; k < points.size(); ++k) {
    const size_t t = points[k];
    samples.RowSquaredDistances(t, drawn_samples, kernel);
    // A term that underflows (below e^-88) is far below the 1 / n bound.
    ExpScaled(kernel.data(), r, scale);
    sums.summed[t] += static_cast<double>(r);
    if (place[t] < r) {
      kernel(static_cast<Eigen::Index>(place[t])) = 0.0F;
      sums.summed[t] -= 1.0;
    }
    sums.s1[t] += static_cast<double>(kernel.sum());
    if (!sampled) continue;
    sums.s2[t] += static_cast<double>(kernel.square().sum());  // for the log's bias
    if (!measured) continue;
    const double weight = DensityOf(sums.s1[t], sums.summed[t], m, n, leave_one_out).weight;
    if (weight > 0.0) influence += static_cast<float>(weight * point_weights[k]) * kernel;
  }
  if (!measured || r < 2) return 0.0;
  const std::vector<double> b(influence.begin(), influence.end());
  // SpreadSumVariance is of m / r sum b over these r; the estimate scales by (m - 1) / drawn,
  // and a variance measured on r of the drawn holds for all of them as r / drawn.
  const double md = static_cast<double>(m), rd = static_cast<double>(r), dd = static_cast<double>(drawn);
  const double scatter = SpreadSumVariance(references, b, m) / (1.0 - rd / md);
  return scatter * ((md - 1.0) / md) * ((md - 1.0) / md) * rd / dd * (1.0 - dd / md);
}

}  // namespace kernel_density_detail

// Sum over the m samples of one kind of motion of log density, each counted against all n motions
// so that kinds mix with no weights of their own: sum_s!=t K(t, s) / (n - 1), where K(t, s) =
// exp(log_self + scale d²(t, s)) and exp(log_self) = K(0). A sample alone in its neighbourhood
// is bounded by its own weight K(0) / n.
//
// kExact sums over every other sample, at every sample. kSampled estimates that sum twice over,
// both ways with samples spread evenly over the recording (from a fixed seed): the density is
// evaluated at some samples (`points`, a StratifiedDraw) and the sum over them scaled to all m;
// each density is a mean over drawn references (a SpreadOrder) scaled to all m - 1 others, the
// self term left out inside that sum, never subtracted afterwards. Each way's variance is
// measured from the draw itself (AddRowSums; StratifiedDraw::SumVariance of the points' log
// densities). While a way's variance
// in the kind's share of the entropy (sum / n) exceeds tolerance² (m / n) / 2, so that the kinds
// of one entropy and both ways add up to at most tolerance², that way draws more (below), up to
// all m points and sampled.most references, and both are measured again.
//
// Samples provide size(), Subset(indices) and RowSquaredDistances(t, others, d2): d² of sample t
// from each of `others`, in single precision (the kernel needs d² to a relative 1e-7, not to an
// absolute one).
template <typename Samples>
double SumLogDensity(const Samples& samples, double log_self, float scale, size_t n, const KernelSumOptions& options) {
  using kernel_density_detail::AddRowSums;
  const size_t m = samples.size();
  if (m == 0) return 0.0;
  const SampledSumOptions& sampled = options.sampled;
  kernel_density_detail::RowSums sums(m);
  if (options.method == MiMethod::kExact || m <= std::max<size_t>({sampled.exact_up_to, sampled.first, 2})) {
    const std::vector<size_t> all = AllOf(m);
    AddRowSums(samples, all, {}, all, m, scale, n, options.leave_one_out, sums);
    double sum = 0.0;
    for (size_t t = 0; t < m; ++t) {
      sum += log_self + kernel_density_detail::LogDensityOf(sums, t, m, n, options.leave_one_out);
    }
    return sum;
  }
  std::mt19937_64 rng(m);
  const size_t most = std::min(m, sampled.most);
  kernel_density_detail::SpreadOrder reference_order(m, std::uniform_real_distribution<double>(0.0, 1.0)(rng));
  kernel_density_detail::StratifiedDraw points(m, sampled.first_points, rng());
  const double nd = static_cast<double>(n), md = static_cast<double>(m);
  const double allowed = 0.5 * sampled.tolerance * sampled.tolerance * md * nd;  // of the sum, each way
  size_t r = std::min(sampled.first, most);
  double reference_variance = AddRowSums(samples, points.at(), points.Sizes(), reference_order.Run(0, r), r, scale, n,
                                         options.leave_one_out, sums);
  while (true) {
    std::vector<double> logs;
    double sum = 0.0;
    for (size_t h = 0; h < points.at().size(); ++h) {
      logs.push_back(log_self + kernel_density_detail::LogDensityOf(sums, points.at()[h], m, n, options.leave_one_out));
      sum += points.Size(h) * logs.back();
    }
    const double point_variance = points.SumVariance(logs);
    const bool more_points = point_variance > allowed;
    const bool more_references = r < most && reference_variance > allowed;
    if (!more_points && !more_references) return sum;
    if (more_points) {
      // The points' variance falls as n^-2 to n^-3 over smooth motion (measured on `synth
      // humanoid`'s MI): they grow as n^-2 would need, with the references' margin, by a
      // quarter at least and twice at most.
      const double factor = std::clamp(std::sqrt(1.25 * point_variance / allowed), 1.25, 2.0);
      const auto count = static_cast<size_t>(std::ceil((factor - 1.0) * static_cast<double>(points.at().size())));
      const std::vector<size_t> added = points.Grow(count);
      AddRowSums(samples, added, {}, reference_order.Run(0, r), r, scale, n, options.leave_one_out, sums);
    }
    if (more_references) {
      // The references' variance falls faster than as 1 / r over a spread draw (measured on
      // `synth humanoid`'s MI, as r^-0.7 to r^-1.6 by its own measure): they grow as 1 / r
      // would need, with a margin for the variance's own scatter, by a quarter at least and
      // four times at most; where it falls slower, the next measurement asks for more.
      const double factor = std::clamp(1.25 * reference_variance / allowed, 1.25, 4.0);
      const size_t more = std::min(most, static_cast<size_t>(std::ceil(factor * static_cast<double>(r))));
      reference_variance = AddRowSums(samples, points.at(), points.Sizes(), reference_order.Run(r, more), more, scale, n,
                                      options.leave_one_out, sums);
      r = more;
    }
  }
}

}  // namespace topo
