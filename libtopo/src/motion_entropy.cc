#include "libtopo/motion_entropy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "libtopo/order_statistics.h"
#include "kernel_density.h"
#include "kernel_rows.h"

namespace topo {
namespace {

// The value at fractional position `pos` of the sorted `values`, interpolated between the two
// nearest order statistics, found by selection (linear, not n log n). Reorders `values`.
double ValueAtSortedPosition(std::span<double> values, double pos) {
  const auto lo = static_cast<size_t>(std::floor(pos));
  const double below = SelectKth(values, lo);
  const double above = lo + 1 < values.size()
                           ? *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(lo) + 1, values.end())
                           : below;
  return below + (pos - static_cast<double>(lo)) * (above - below);
}

// The interquartile range of `values`; reorders them. Selecting the upper quartile's order
// statistic leaves every value below it before it, and from 3 values on the lower quartile's two
// order statistics are among those and it: the second selection searches that part alone (the
// same values, with a quarter of them left out of the search).
double InterquartileRange(std::vector<double>& values) {
  const double last = static_cast<double>(values.size() - 1);
  const double upper = ValueAtSortedPosition(values, 0.75 * last);
  const size_t searched = values.size() >= 3 ? static_cast<size_t>(std::floor(0.75 * last)) + 1 : values.size();
  return upper - ValueAtSortedPosition({values.data(), searched}, 0.25 * last);
}

// K_R's samples: the centres (u_x, u_y) divided by the per-axis bandwidths, so that the product
// Gaussian is exp(-d² / 2) in the scaled plane.
class ScaledCentres {
 public:
  ScaledCentres(const std::vector<Eigen::Vector2d>& centres, double hx, double hy) : xy_(centres.size(), 2) {
    for (size_t k = 0; k < centres.size(); ++k) xy_.row(k) << centres[k].x() / hx, centres[k].y() / hy;
  }
  size_t size() const { return static_cast<size_t>(xy_.rows()); }
  ScaledCentres Subset(const std::vector<size_t>& indices) const { return ScaledCentres(RowsOf(xy_, indices)); }
  void RowSquaredDistances(size_t k, const ScaledCentres& o, float* d2) const {
    const auto row = static_cast<Eigen::Index>(k);
    PlaneSquaredDistances(o.xy_.col(0).data(), o.xy_.col(1).data(), xy_(row, 0), xy_(row, 1), o.size(), d2);
  }

 private:
  explicit ScaledCentres(Eigen::ArrayX2d xy) : xy_(std::move(xy)) {}
  Eigen::ArrayX2d xy_;
};

// K_T's samples: the doubled angles 2 psi of the directions of translation, so that both ways
// along an axis are one direction.
class DoubledAngles {
 public:
  explicit DoubledAngles(const std::vector<double>& angles)
      : a_(Eigen::Map<const Eigen::ArrayXd>(angles.data(), static_cast<Eigen::Index>(angles.size()))) {}
  size_t size() const { return static_cast<size_t>(a_.size()); }
  DoubledAngles Subset(const std::vector<size_t>& indices) const { return DoubledAngles(RowsOf(a_, indices)); }
  void RowSquaredDistances(size_t k, const DoubledAngles& o, float* d2) const {
    WrappedAngleSquared(o.a_.data(), a_(static_cast<Eigen::Index>(k)), o.size(), d2);
  }

 private:
  explicit DoubledAngles(Eigen::ArrayXd angles) : a_(std::move(angles)) {}
  Eigen::ArrayXd a_;
};

KernelSumOptions SumOptions(const EntropyOptions& options) {
  return {options.method, options.sampled, options.leave_one_out};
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
  return SumLogDensity(ScaledCentres(centres, hx, hy), -std::log(2.0 * std::numbers::pi * hx * hy), -0.5F, n,
                       SumOptions(options));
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
  return SumLogDensity(DoubledAngles(axis_angles), -std::log(std::sqrt(2.0 * std::numbers::pi) * h),
                       static_cast<float>(-0.5 / (h * h)), n, SumOptions(options));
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
  const double iqr = InterquartileRange(copy);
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
  const double nd = static_cast<double>(n), atom = static_cast<double>(identities);
  const double identity_density =
      options.leave_one_out ? std::max((atom - 1.0) / (nd - 1.0), 1.0 / nd) : atom / nd;
  const double log_density_sum = (identities > 0 ? atom * std::log(identity_density) : 0.0) +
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
