#include "libtopo/spm_fit.h"

#include <cmath>
#include <complex>

#include <ceres/ceres.h>

namespace topo {
namespace {

// Residual of one point: M model - observed, with M's parameters (a, b, e, f) of Eq. 1.
struct PointResidual {
  PointResidual(Eigen::Vector2d model, Eigen::Vector2d observed)
      : model_(std::move(model)), observed_(std::move(observed)) {}

  template <typename T>
  bool operator()(const T* const m, T* residual) const {
    residual[0] = m[0] * model_.x() - m[1] * model_.y() + m[2] - observed_.x();
    residual[1] = m[1] * model_.x() + m[0] * model_.y() + m[3] - observed_.y();
    return true;
  }

  Eigen::Vector2d model_, observed_;
};

}  // namespace

std::optional<Spm> FitSimilarityClosedForm(
    const std::vector<Eigen::Vector2d>& model,
    const std::vector<std::optional<Eigen::Vector2d>>& observed) {
  using Complex = std::complex<double>;
  Complex model_mean = 0.0, observed_mean = 0.0;
  int n = 0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (!observed[k]) continue;
    model_mean += Complex(model[k].x(), model[k].y());
    observed_mean += Complex(observed[k]->x(), observed[k]->y());
    ++n;
  }
  if (n < 2) return std::nullopt;
  model_mean /= static_cast<double>(n);
  observed_mean /= static_cast<double>(n);
  // observed = z model + t; z = sum conj(m) o / sum |m|^2 over the centred points.
  Complex cross = 0.0;
  double spread = 0.0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (!observed[k]) continue;
    const Complex m = Complex(model[k].x(), model[k].y()) - model_mean;
    const Complex o = Complex(observed[k]->x(), observed[k]->y()) - observed_mean;
    cross += std::conj(m) * o;
    spread += std::norm(m);
  }
  if (spread <= 0.0) return std::nullopt;
  const Complex z = cross / spread;
  const Complex t = observed_mean - z * model_mean;
  return Spm(z.real(), z.imag(), t.real(), t.imag());
}

std::optional<SpmFitResult> FitSpm(const std::vector<Eigen::Vector2d>& model,
                                   const std::vector<std::optional<Eigen::Vector2d>>& observed,
                                   const SpmFitOptions& options) {
  const std::optional<Spm> guess = FitSimilarityClosedForm(model, observed);
  if (!guess) return std::nullopt;
  double m[4] = {guess->a(), guess->b(), guess->e(), guess->f()};

  ceres::Problem problem;
  int num_points = 0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (!observed[k]) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointResidual, 2, 4>(
                                 new PointResidual(model[k], *observed[k])),
                             new ceres::CauchyLoss(options.loss_scale), m);
    ++num_points;
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  SpmFitResult result{Spm(m[0], m[1], m[2], m[3]), 0.0, num_points};
  double sum_sq = 0.0;
  for (size_t k = 0; k < model.size(); ++k) {
    if (observed[k]) sum_sq += (result.pose * model[k] - *observed[k]).squaredNorm();
  }
  result.rms = std::sqrt(sum_sq / num_points);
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
  for (size_t t = 0; t < segment.frames.size(); ++t) {
    std::vector<std::optional<Eigen::Vector2d>> observed(num_points);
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
