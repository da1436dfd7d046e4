// The leave-one-out kernel density sum both MI estimators share (Eq. 13 with alpha = 1 / (n - 1)).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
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

// How SumLogDensity sums: MiMethod, its reference count, and leave-one-out or resubstitution
// (each sample's density with itself included, which is biased low).
struct KernelSumOptions {
  MiMethod method = MiMethod::kSampled;
  size_t reference_frames = kDefaultReferenceFrames;
  bool leave_one_out = true;
};

// Sum over the m samples of one kind of motion of log density, each counted against all n motions
// so that kinds mix with no weights of their own: sum_s!=t K(t, s) / (n - 1), where K(t, s) =
// exp(log_self + scale d²(t, s)) and exp(log_self) = K(0). A sample alone in its neighbourhood
// is bounded by its own weight K(0) / n. With kSampled the sum over s runs over the references
// and is scaled to all m - 1 others of its kind; the self term is left out inside that sum, never
// subtracted afterwards.
//
// Samples provide size(), Subset(indices) and RowSquaredDistances(t, others, d2): d² of sample t
// from each of `others`, in single precision (the kernel needs d² to a relative 1e-7, not to an
// absolute one).
template <typename Samples>
double SumLogDensity(const Samples& samples, double log_self, float scale, size_t n, const KernelSumOptions& options) {
  const size_t m = samples.size();
  if (m == 0) return 0.0;
  std::vector<size_t> drawn = AllOf(m);
  if (options.method == MiMethod::kSampled && m > options.reference_frames) {
    std::mt19937_64 rng(m);
    std::vector<size_t> picked;
    std::sample(drawn.begin(), drawn.end(), std::back_inserter(picked), options.reference_frames, rng);
    drawn = std::move(picked);
  }
  const Samples references = samples.Subset(drawn);
  std::vector<Eigen::Index> as_reference(m, -1);
  for (size_t r = 0; r < drawn.size(); ++r) as_reference[drawn[r]] = static_cast<Eigen::Index>(r);
  const double nd = static_cast<double>(n), others = static_cast<double>(m) - 1.0;
  double sum = 0.0;
  Eigen::ArrayXf kernel;
  for (size_t t = 0; t < m; ++t) {
    samples.RowSquaredDistances(t, references, kernel);
    // A term that underflows (below e^-88) is far below the 1 / n bound.
    ExpScaled(kernel.data(), drawn.size(), scale);
    if (as_reference[t] >= 0) kernel(as_reference[t]) = 0.0F;
    const double summed = static_cast<double>(drawn.size()) - (as_reference[t] >= 0 ? 1.0 : 0.0);
    // The log of a sampled mean is biased low by about var(mean) / (2 mean²), so a sampled entropy
    // is high (0.009 nat on 6 000 2-D twists). Correcting it from the drawn values' variance moved
    // no MI of 01_01.c3d by more than 0.001 nat, against 0.06 of sampling error, so it is not done.
    const double others_sum = summed > 0.0 ? static_cast<double>(kernel.sum()) * others / summed : 0.0;
    const double density = options.leave_one_out ? std::max(others_sum / (nd - 1.0), 1.0 / nd) : (others_sum + 1.0) / nd;
    sum += log_self + std::log(density);
  }
  return sum;
}

}  // namespace topo
