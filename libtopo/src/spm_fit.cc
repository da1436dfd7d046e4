#include "libtopo/spm_fit.h"

#include <algorithm>
#include <cmath>
#include <complex>

namespace topo {
namespace {

using Complex = std::complex<double>;

Complex AsComplex(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

// The similarity z m + t (z = a + ib, t = e + if: Eq. 1's M) that minimises
// sum_k w_k |z m_k + t - o_k|² over the observed points, w_k = weight(k) >= 0 (called twice a
// point, alike): a complex linear regression, z from the points centred on their weighted means.
template <typename Weight>
std::optional<Spm> WeightedSimilarity(const std::vector<Eigen::Vector2d>& model,
                                      const std::vector<std::optional<Eigen::Vector2d>>& observed, Weight weight) {
  Complex model_mean = 0.0, observed_mean = 0.0;
  double total = 0.0;
  int n = 0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (!observed[k]) continue;
    const double w = weight(k);
    model_mean += w * AsComplex(model[k]);
    observed_mean += w * AsComplex(*observed[k]);
    total += w;
    ++n;
  }
  if (n < 2 || total <= 0.0) return std::nullopt;
  model_mean /= total;
  observed_mean /= total;
  Complex cross = 0.0;
  double spread = 0.0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (!observed[k]) continue;
    const double w = weight(k);
    const Complex m = AsComplex(model[k]) - model_mean;
    cross += w * std::conj(m) * (AsComplex(*observed[k]) - observed_mean);
    spread += w * std::norm(m);
  }
  if (spread <= 0.0) return std::nullopt;
  const Complex z = cross / spread;
  const Complex t = observed_mean - z * model_mean;
  return Spm(z.real(), z.imag(), t.real(), t.imag());
}

}  // namespace

std::optional<Spm> FitSimilarityClosedForm(const std::vector<Eigen::Vector2d>& model,
                                           const std::vector<std::optional<Eigen::Vector2d>>& observed) {
  return WeightedSimilarity(model, observed, [](size_t) { return 1.0; });
}

std::optional<SpmFitResult> FitSpm(const std::vector<Eigen::Vector2d>& model,
                                   const std::vector<std::optional<Eigen::Vector2d>>& observed,
                                   const SpmFitOptions& options) {
  std::optional<Spm> pose = FitSimilarityClosedForm(model, observed);
  if (!pose) return std::nullopt;
  // The residuals are linear in M's parameters, so iteratively reweighted least squares takes
  // each step in closed form: the weighted similarity with Cauchy weights w_k = rho'(s_k) =
  // 1 / (1 + s_k / c²) at the last pose (s_k = |r_k|², rho(s) = c² log(1 + s / c²)). rho is
  // concave in s, so each step's weighted squares lie above the loss and the step never raises
  // it, and where the steps stop, sum_k w_k A_kᵀ r_k = 0 is the loss's own stationary point.
  // Ceres's trust-region solve of the same loss set up a problem a frame: about 200 heap
  // allocations a segment and frame, where issue #14 asks the pose fits to allocate none.
  const double c2 = options.loss_scale * options.loss_scale;
  double reach = 0.0;  // the model's largest distance from its origin
  for (size_t k = 0; k < model.size(); ++k) {
    if (observed[k]) reach = std::max(reach, model[k].norm());
  }
  for (int step = 0; step < options.max_iterations; ++step) {
    const Spm last = *pose;
    const std::optional<Spm> next = WeightedSimilarity(model, observed, [&](size_t k) {
      return 1.0 / (1.0 + (last * model[k] - *observed[k]).squaredNorm() / c2);
    });
    if (!next) break;
    pose = next;
    // Converged where no model point moves by a billionth of the loss scale (a fraction of the
    // point noise): each point moves by at most |dz| reach + |dt|.
    const double moved = std::hypot(next->a() - last.a(), next->b() - last.b()) * reach +
                         std::hypot(next->e() - last.e(), next->f() - last.f());
    if (moved <= 1e-9 * options.loss_scale) break;
  }
  SpmFitResult result{*pose, 0.0, 0};
  double sum_sq = 0.0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (!observed[k]) continue;
    sum_sq += (result.pose * model[k] - *observed[k]).squaredNorm();
    ++result.num_points;
  }
  result.rms = std::sqrt(sum_sq / result.num_points);
  return result;
}

PoseTrack FitPoseTrack(const SegmentPoints2d& segment, const SpmFitOptions& options) {
  PoseTrack track;
  track.name = segment.name;
  track.poses.resize(segment.frames.size());
  if (segment.frames.empty()) return track;

  // The model: the fullest frame, centred on its centroid, so that the pose's origin is there.
  size_t reference = 0, most = 0;
  for (size_t t = 0; t < segment.frames.size(); ++t) {
    size_t present = 0;
    for (const auto& p : segment.frames[t]) present += p.has_value();
    if (present > most) {
      most = present;
      reference = t;
    }
  }
  const auto& reference_points = segment.frames[reference];
  const size_t num_points = reference_points.size();
  std::vector<Eigen::Vector2d> model(num_points, Eigen::Vector2d::Zero());
  std::vector<bool> in_model(num_points, false);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < num_points; ++k) {
    if (reference_points[k]) {
      centroid += *reference_points[k];
      in_model[k] = true;
    }
  }
  if (most == 0) return track;
  centroid /= static_cast<double>(most);
  double spread = 0.0;
  for (size_t k = 0; k < num_points; ++k) {
    if (in_model[k]) {
      model[k] = *reference_points[k] - centroid;
      spread += model[k].squaredNorm();
    }
  }

  // Residuals beyond this are outliers the loss set aside: they would inflate the noise figure.
  const double inlier_bound = 5.0 * options.loss_scale;
  double sum_sq = 0.0, dof = 0.0, all_sq = 0.0;
  size_t all_points = 0;
  std::vector<std::optional<Eigen::Vector2d>> observed;  // reused from frame to frame
  for (size_t t = 0; t < segment.frames.size(); ++t) {
    observed.assign(num_points, std::nullopt);
    for (size_t k = 0; k < num_points && k < segment.frames[t].size(); ++k) {
      if (in_model[k]) observed[k] = segment.frames[t][k];
    }
    const std::optional<SpmFitResult> fit = FitSpm(model, observed, options);
    if (!fit) continue;
    track.poses[t] = fit->pose;
    int inliers = 0;
    for (size_t k = 0; k < num_points; ++k) {
      if (!observed[k]) continue;
      const double r2 = (fit->pose * model[k] - *observed[k]).squaredNorm();
      all_sq += r2;
      ++all_points;
      if (r2 < inlier_bound * inlier_bound) {
        sum_sq += r2;
        ++inliers;
      }
    }
    // 2 coordinates a point, 4 pose parameters a frame.
    if (inliers > 2) dof += 2.0 * inliers - 4.0;
  }
  // With 2 points the fit is exact and says nothing of the noise: take none rather than guess.
  const double point_sigma = dof > 0.0 ? std::sqrt(sum_sq / dof) : 0.0;
  // A least-squares similarity from n points of isotropic noise sigma has angle variance
  // sigma^2 / sum |m_k|^2 and centroid variance sigma^2 / n.
  track.angle_sigma = spread > 0.0 ? point_sigma / std::sqrt(spread) : 0.0;
  track.shift_sigma = point_sigma / std::sqrt(static_cast<double>(most));
  track.rms = all_points > 0 ? std::sqrt(all_sq / static_cast<double>(all_points)) : 0.0;
  return track;
}

}  // namespace topo
