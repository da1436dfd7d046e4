#include "libtopo/motion_entropy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace topo {
namespace {

double Quantile(std::vector<double> sorted, double q) {
  std::sort(sorted.begin(), sorted.end());
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

double WrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// The log of the leave-one-out density at each sample of one kind, from that kind's kernel
// matrix sums. `kernel_sum[i]` holds sum_{k != i} K(x_i, x_k) and `self` is K(x_i, x_i).
// Each density counts against all n samples (Eq. 13 with alpha = 1 / (n - 1)), so the mixture
// of kinds needs no separate weights. A sample alone in its neighbourhood is bounded by its own
// resubstitution weight K(0) / n rather than scored as impossible.
double SumLogDensity(const std::vector<double>& kernel_sum, double self, size_t n,
                     bool leave_one_out) {
  double sum = 0.0;
  const double nd = static_cast<double>(n);
  for (const double s : kernel_sum) {
    const double density =
        leave_one_out ? std::max(s / (nd - 1.0), self / nd) : (s + self) / nd;
    sum += std::log(density);
  }
  return sum;
}

// K_R: a product Gaussian on the centres (u_x, u_y), bandwidth per axis by Silverman's rule.
double CentreLogDensitySum(const std::vector<Eigen::Vector2d>& centres, size_t n,
                           const EntropyOptions& options) {
  const size_t m = centres.size();
  double hx = options.min_centre_bandwidth, hy = options.min_centre_bandwidth;
  if (m >= 2) {
    std::vector<double> xs(m), ys(m);
    for (size_t i = 0; i < m; ++i) {
      xs[i] = centres[i].x();
      ys[i] = centres[i].y();
    }
    hx = std::max(hx, SilvermanBandwidth(xs, 2));
    hy = std::max(hy, SilvermanBandwidth(ys, 2));
  }
  const double self = 1.0 / (2.0 * std::numbers::pi * hx * hy);
  std::vector<double> kernel_sum(m, 0.0);
  for (size_t i = 0; i < m; ++i) {
    for (size_t k = i + 1; k < m; ++k) {
      const double dx = (centres[i].x() - centres[k].x()) / hx;
      const double dy = (centres[i].y() - centres[k].y()) / hy;
      const double kernel = self * std::exp(-0.5 * (dx * dx + dy * dy));
      kernel_sum[i] += kernel;
      kernel_sum[k] += kernel;
    }
  }
  return SumLogDensity(kernel_sum, self, n, options.leave_one_out);
}

// K_T: a Gaussian on the direction of translation. A prismatic joint slides both ways along its
// axis, so its displacements against frame t1 point in two opposite directions; the kernel
// compares axes (the doubled angle 2 psi) so that both ways count as one direction.
double DirectionLogDensitySum(const std::vector<double>& axis_angles, size_t n,
                              const EntropyOptions& options) {
  const size_t m = axis_angles.size();
  double h = options.min_direction_bandwidth;
  if (m >= 2) {
    // Circular standard deviation sqrt(-2 ln R) in place of the linear one.
    double cs = 0.0, sn = 0.0;
    for (const double a : axis_angles) {
      cs += std::cos(a);
      sn += std::sin(a);
    }
    const double r = std::clamp(std::hypot(cs, sn) / static_cast<double>(m), 1e-12, 1.0);
    const double sigma = std::sqrt(-2.0 * std::log(r));
    h = std::clamp(1.06 * sigma * std::pow(static_cast<double>(m), -0.2), h, std::numbers::pi);
  }
  const double self = 1.0 / (std::sqrt(2.0 * std::numbers::pi) * h);
  std::vector<double> kernel_sum(m, 0.0);
  for (size_t i = 0; i < m; ++i) {
    for (size_t k = i + 1; k < m; ++k) {
      const double d = WrapAngle(axis_angles[i] - axis_angles[k]) / h;
      const double kernel = self * std::exp(-0.5 * d * d);
      kernel_sum[i] += kernel;
      kernel_sum[k] += kernel;
    }
  }
  return SumLogDensity(kernel_sum, self, n, options.leave_one_out);
}

}  // namespace

double SilvermanBandwidth(std::span<const double> values, int dims) {
  const auto n = static_cast<double>(values.size());
  double mean = 0.0;
  for (const double v : values) mean += v;
  mean /= n;
  double var = 0.0;
  for (const double v : values) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / (n - 1.0));
  std::vector<double> copy(values.begin(), values.end());
  const double iqr = Quantile(copy, 0.75) - Quantile(copy, 0.25);
  const double sigma = iqr > 0.0 ? std::min(sd, iqr / 1.349) : sd;
  const double d = dims;
  return std::pow(4.0 / (n * (d + 2.0)), 1.0 / (d + 4.0)) * sigma;
}

double ScaledTwistEntropy(std::span<const ScaledTwist> taus, const EntropyOptions& options) {
  const size_t n = taus.size();
  std::vector<Eigen::Vector2d> centres;
  std::vector<double> axis_angles;
  size_t identities = 0;
  for (const ScaledTwist& tau : taus) {
    switch (tau.kind) {
      case MotionKind::kIdentity:
        ++identities;
        break;
      case MotionKind::kRotationScale:
        centres.push_back(tau.u);
        break;
      case MotionKind::kTranslation:
        axis_angles.push_back(2.0 * std::atan2(tau.u.y(), tau.u.x()));
        break;
    }
  }
  // Condition 4: an identity is the same distance from everything, so the identities form one
  // atom of unit kernel weight, whose leave-one-out density is (n_I - 1) / (n - 1).
  const std::vector<double> identity_sums(identities, static_cast<double>(identities) - 1.0);
  const double log_density_sum = SumLogDensity(identity_sums, 1.0, n, options.leave_one_out) +
                                 CentreLogDensitySum(centres, n, options) +
                                 DirectionLogDensitySum(axis_angles, n, options);
  return -log_density_sum / static_cast<double>(n);
}

double TwistEntropy(std::span<const ScaledTwist> taus, const EntropyOptions& options) {
  double log_det_sum = 0.0;
  for (const ScaledTwist& tau : taus) {
    if (tau.kind != MotionKind::kIdentity) log_det_sum += LogDetA(tau);
  }
  return ScaledTwistEntropy(taus, options) - log_det_sum / static_cast<double>(taus.size());
}

}  // namespace topo
