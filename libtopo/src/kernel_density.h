// The leave-one-out kernel density sum both MI estimators share (Eq. 13 with alpha = 1 / (n - 1)).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kernel_rows.h"
#include "libtopo/mi_method.h"

namespace topo {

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

// A stratified draw of [0, m) that grows. It starts with `count` equal strata, stratum h
// [floor(h m / count), floor((h + 1) m / count)), each holding one sample uniform in it. Growing
// splits some strata in two: a stratum's sample is uniform in the half it fell in, and a new one
// is drawn uniform in the other half, so the draw is again one uniform sample a stratum. Which
// strata split depends on their sizes and places alone, never on the values drawn (the largest
// first, and among equals an order spread over the recording), so that the sum stays unbiased.
//
// Both of kSampled's draws are stratified: the sums they estimate change smoothly along the
// recording, and over a smooth trend the residuals below state a stratified draw's error, where
// a spread (Kronecker) order's successive differences understated it for the points and
// overstated it for the references (errors against kExact 0.36 of the standard error stated, on
// `synth humanoid`'s MI).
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

// One sample's density from its kernel sum over the others, `others_sum` (itself left out with
// leave_one_out, else in), and its weight d log(density) / d others_sum (0 where the density sits
// on its floor, 1 / n).
struct Density {
  double value, weight;
};
inline Density DensityOf(double others_sum, size_t n, bool leave_one_out) {
  const double nd = static_cast<double>(n);
  if (!leave_one_out) return {(others_sum + 1.0) / nd, 1.0 / (others_sum + 1.0)};
  if (others_sum / (nd - 1.0) < 1.0 / nd) return {1.0 / nd, 0.0};
  return {others_sum / (nd - 1.0), 1.0 / others_sum};
}

// Every sample's exact sum over all others: each sample's kernel over every sample, itself left
// out.
template <typename Samples>
std::vector<double> ExactOthersSums(const Samples& samples, float scale) {
  const size_t m = samples.size();
  std::vector<double> sums(m);
  Eigen::ArrayXf kernel(static_cast<Eigen::Index>(m));
  for (size_t t = 0; t < m; ++t) {
    samples.RowSquaredDistances(t, samples, kernel.data());
    // A term that underflows (below e^-88) is far below the 1 / n bound.
    ExpScaled(kernel.data(), m, scale);
    kernel(static_cast<Eigen::Index>(t)) = 0.0F;
    sums[t] = static_cast<double>(kernel.sum());
  }
  return sums;
}

// A sample that is no drawn reference.
inline constexpr size_t kNotDrawn = std::numeric_limits<size_t>::max();

// kSampled's state: the kernel of every drawn point over every drawn reference, one row a point
// (its columns the references in the order they were drawn), written in place and never cleared
// first, each row with room for `room` columns. The rows live in one buffer a thread, kept from
// one sum to the next and grown (doubling) only past the largest so far: on this VM a fresh page
// costs 5-10 us, and a row a vector of its own was a malloc and fresh pages each time the
// references grew (measured, a quarter of the 2-D MI's time), one buffer a sum, moved as it grew,
// most of a 100 000-frame 3-D MI's time. The buffer stays with its thread, as large as the
// largest sum's draws (4 000 frames: about 1 MB; the 100 000-frame benchmark's peak memory was
// the same with it, 474 MiB).
template <typename Samples>
class SampledKernels {
 public:
  // Room for `room` columns a row to begin with.
  SampledKernels(const Samples& samples, float scale, size_t room)
      : samples_(samples), scale_(scale), room_(std::max<size_t>(room, 1)), row_of_(samples.size(), kNotDrawn),
        column_of_(samples.size(), kNotDrawn) {}
  SampledKernels(const SampledKernels&) = delete;
  SampledKernels& operator=(const SampledKernels&) = delete;
  // Adds the kernel of new `points` over every reference so far, or of the drawn `points` over
  // new `references`.
  void AddPoints(const std::vector<size_t>& points) {
    Reserve((rows_ + points.size()) * room_, rows_ * room_);
    const Samples drawn = samples_.Subset(columns_);
    for (const size_t t : points) {
      row_of_[t] = rows_++;
      Fill(t, drawn, 0);
    }
  }
  void AddReferences(const std::vector<size_t>& references, const std::vector<size_t>& points) {
    const size_t before = columns_.size();
    if (before + references.size() > room_) Widen(std::max(2 * room_, before + references.size()));
    for (const size_t s : references) {
      column_of_[s] = columns_.size();
      columns_.push_back(s);
    }
    const Samples drawn = samples_.Subset(references);
    for (const size_t t : points) Fill(t, drawn, before);
  }
  // Each reference's column; kNotDrawn for other samples.
  size_t ColumnOf(size_t s) const { return column_of_[s]; }
  // Each drawn point's row, numbered in the order they were drawn.
  size_t RowOf(size_t t) const { return row_of_[t]; }
  size_t Rows() const { return rows_; }
  std::span<const float> Row(size_t t) const { return {Buffer().data.get() + row_of_[t] * room_, columns_.size()}; }
  size_t Columns() const { return columns_.size(); }

 private:
  struct ThreadBuffer {
    std::unique_ptr<float[]> data;
    size_t size = 0;
  };
  static ThreadBuffer& Buffer() {
    thread_local ThreadBuffer buffer;
    return buffer;
  }
  // Room for `size` floats, the first `kept` kept.
  static void Reserve(size_t size, size_t kept) {
    ThreadBuffer& buffer = Buffer();
    if (size <= buffer.size) return;
    const size_t grown = std::max(size, 2 * buffer.size);
    auto larger = std::make_unique_for_overwrite<float[]>(grown);
    if (kept > 0) std::copy_n(buffer.data.get(), kept, larger.get());
    buffer.data = std::move(larger), buffer.size = grown;
  }
  // Point t's kernel over `drawn`, into its row from column `from`.
  void Fill(size_t t, const Samples& drawn, size_t from) {
    float* row = Buffer().data.get() + row_of_[t] * room_ + from;
    samples_.RowSquaredDistances(t, drawn, row);
    ExpScaled(row, drawn.size(), scale_);
  }
  // Room for `room` columns a row, each row's columns so far kept: rows move to their new place
  // from the last, which never overwrites a row not yet moved.
  void Widen(size_t room) {
    Reserve(rows_ * room, rows_ * room_);
    float* data = Buffer().data.get();
    for (size_t r = rows_; r-- > 1;) {
      const float* from = data + r * room_;
      std::copy_backward(from, from + columns_.size(), data + r * room + columns_.size());
    }
    room_ = room;
  }
  const Samples& samples_;
  float scale_;
  size_t room_, rows_ = 0;
  std::vector<size_t> row_of_, columns_, column_of_;
};

// One drawn point's log density from its row, the references standing for strata of
// `column_sizes` frames (by column): its sum over the others is the stratified estimate
// (m - 1) / W sum_k N_k K(t, s_k) over the references but itself (W = sum of their N_k: its own
// stratum, where it was drawn as a reference, is left out, and the others scaled up to it).
// A sampled mean's log is low by about var(mean) / (2 mean²) (second order): with 64 references
// at random, by 0.15-0.2 nat of a 2-D entropy (measured on motion_entropy_test.cc's twists), so
// that is put back, from the drawn kernel values' own variance. `d_log` is d log(density) /
// d (sum_k N_k K(t, s_k)): how each reference's term moves it.
struct PointDensity {
  double log_density, d_log;
};
inline PointDensity StratifiedLogDensity(std::span<const float> row, const Eigen::ArrayXf& column_sizes,
                                         double total_size, size_t own, size_t m, size_t n, bool leave_one_out) {
  // Single precision sums, vectorised: a few hundred terms, each to its relative 6e-8.
  std::array<float, 3> moments;
  KernelRowMoments(row.data(), column_sizes.data(), row.size(), moments.data());
  double weighted = moments[0], weight = total_size, k1 = moments[1], k2 = moments[2];
  double count = static_cast<double>(row.size());
  if (own != kNotDrawn) {
    const double self = row[own], size = column_sizes(static_cast<Eigen::Index>(own));
    weighted -= size * self;
    weight -= size;
    k1 -= self;
    k2 -= self * self;
    count -= 1.0;
  }
  const double others = static_cast<double>(m) - 1.0, scale = weight > 0.0 ? others / weight : 0.0;
  const Density density = DensityOf(scale * weighted, n, leave_one_out);
  double log_density = std::log(density.value);
  if (density.weight > 0.0 && count > 1.0 && count < others) {
    const double mean = k1 / count;
    const double var_kernel = std::max(0.0, (k2 / count - mean * mean) * count / (count - 1.0));
    const double var_mean = var_kernel / count * (1.0 - count / others);
    log_density += 0.5 * var_mean * (others * density.weight) * (others * density.weight);
  }
  return {log_density, density.weight * scale};
}

}  // namespace kernel_density_detail

// Sum over the m samples of one kind of motion of log density, each counted against all n motions
// so that kinds mix with no weights of their own: sum_s!=t K(t, s) / (n - 1), where K(t, s) =
// exp(log_self + scale d²(t, s)) and exp(log_self) = K(0). A sample alone in its neighbourhood
// is bounded by its own weight K(0) / n.
//
// kExact sums over every other sample, at every sample. kSampled estimates that sum twice over,
// both ways by stratified draws over the recording (StratifiedDraw, from a fixed seed): the
// density is evaluated at some samples (the points) and their sum is the stratified estimate of
// the sum over all m; each density is the stratified estimate of the kernel sum over some
// references (the self term left out inside that sum, never subtracted afterwards). Each way's
// variance is measured from the draw itself, from residuals along the recording:
// - the points': StratifiedDraw::SumVariance of their log densities;
// - the references': the summed error is, to first order, sum_k N_k b_k - sum_s b_s, with b_s =
//   sum_t N_t d_log_t K(t, s) over the points t, a stratified estimate over the references, whose
//   variance is StratifiedDraw::SumVariance of b.
// While a way's variance in the kind's share of the entropy (sum / n) exceeds tolerance² (m / n)
// / 2, so that the kinds of one entropy and both ways add up to at most tolerance², that way
// draws more (below), up to all m points and sampled.most references, and both are measured
// again.
//
// Samples provide size(), Subset(indices) and RowSquaredDistances(t, others, d2): d² of sample t
// from each of `others`, in single precision (the kernel needs d² to a relative 1e-7, not to an
// absolute one).
template <typename Samples>
double SumLogDensity(const Samples& samples, double log_self, float scale, size_t n, const KernelSumOptions& options) {
  using namespace kernel_density_detail;
  const size_t m = samples.size();
  if (m == 0) return 0.0;
  const SampledSumOptions& sampled = options.sampled;
  if (options.method == MiMethod::kExact || m <= std::max<size_t>({sampled.exact_up_to, sampled.first, 2})) {
    double sum = 0.0;
    for (const double others : ExactOthersSums(samples, scale)) {
      sum += log_self + std::log(DensityOf(others, n, options.leave_one_out).value);
    }
    return sum;
  }
  std::mt19937_64 rng(m);
  const size_t most = std::min(m, sampled.most);
  StratifiedDraw points(m, sampled.first_points, rng());
  StratifiedDraw references(m, std::min(sampled.first, most), rng());
  SampledKernels<Samples> kernels(samples, scale, 2 * references.at().size());
  kernels.AddReferences(references.at(), {});
  kernels.AddPoints(points.at());
  const double nd = static_cast<double>(n), md = static_cast<double>(m);
  const double allowed = 0.5 * sampled.tolerance * sampled.tolerance * md * nd;  // of the sum, each way
  // Each drawn point's density by its row, known for the rows before `known_rows` until the
  // references change: a round that adds points alone reuses the others'.
  std::vector<PointDensity> density_of_row;
  size_t known_rows = 0;
  Eigen::ArrayXf column_sizes;
  while (true) {
    if (static_cast<size_t>(column_sizes.size()) != kernels.Columns()) {
      column_sizes.resize(static_cast<Eigen::Index>(kernels.Columns()));
      for (size_t h = 0; h < references.at().size(); ++h) {
        const auto column = static_cast<Eigen::Index>(kernels.ColumnOf(references.at()[h]));
        column_sizes(column) = static_cast<float>(references.Size(h));
      }
      known_rows = 0;
    }
    density_of_row.resize(kernels.Rows());
    std::vector<double> logs;
    Eigen::ArrayXf b = Eigen::ArrayXf::Zero(column_sizes.size());
    double sum = 0.0;
    for (size_t h = 0; h < points.at().size(); ++h) {
      const size_t t = points.at()[h];
      const std::span<const float> row = kernels.Row(t);
      const size_t own = kernels.ColumnOf(t);
      PointDensity& density = density_of_row[kernels.RowOf(t)];
      if (kernels.RowOf(t) >= known_rows) {
        density = StratifiedLogDensity(row, column_sizes, md, own, m, n, options.leave_one_out);
      }
      logs.push_back(log_self + density.log_density);
      sum += points.Size(h) * logs.back();
      const auto coefficient = static_cast<float>(points.Size(h) * density.d_log);
      if (coefficient == 0.0F) continue;
      AddScaled(b.data(), row.data(), row.size(), coefficient);
      if (own != kNotDrawn) b(static_cast<Eigen::Index>(own)) -= coefficient * row[own];
    }
    known_rows = kernels.Rows();
    std::vector<double> b_by_stratum;
    for (const size_t s : references.at()) b_by_stratum.push_back(b(static_cast<Eigen::Index>(kernels.ColumnOf(s))));
    const double point_variance = points.SumVariance(logs);
    const double reference_variance = references.at().size() < most ? references.SumVariance(b_by_stratum) : 0.0;
    const bool more_points = point_variance > allowed, more_references = reference_variance > allowed;
    if (!more_points && !more_references) return sum;
    // Over smooth motion the points' variance fell as n^-2 to n^-3 (measured on `synth
    // humanoid`'s MI): each draw grows as n^-2 would need, with a margin of a quarter for the
    // variance's own scatter, by a quarter at least and twice at most.
    const auto grown = [&](double variance, size_t size) {
      const double factor = std::clamp(std::sqrt(1.25 * variance / allowed), 1.25, 2.0);
      return static_cast<size_t>(std::ceil((factor - 1.0) * static_cast<double>(size)));
    };
    if (more_points) kernels.AddPoints(points.Grow(grown(point_variance, points.at().size())));
    if (more_references) {
      const size_t r = references.at().size();
      kernels.AddReferences(references.Grow(std::min(grown(reference_variance, r), most - r)), points.at());
    }
  }
}

}  // namespace topo
