#include "libtopo/rigid_mutual_information.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "pairwise.h"

namespace topo {
namespace {

// Up to max_frames of `frames`, evenly spread, first and last kept.
std::vector<size_t> Spread(const std::vector<size_t>& frames, size_t max_frames) {
  if (frames.size() <= max_frames || max_frames < 2) return frames;
  std::vector<size_t> picked;
  for (size_t k = 0; k < max_frames; ++k) picked.push_back(frames[k * (frames.size() - 1) / (max_frames - 1)]);
  return picked;
}

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// Leave-one-out log densities of one kind's samples from their pairwise squared distances, each
// counted against all n samples (Eq. 13 with alpha = 1 / (n - 1)); a sample alone in its
// neighbourhood is bounded by its own weight K(0) / n, as in the 2-D estimator.
double SumLogDensity(const Eigen::MatrixXd& d2, double h, int dims, size_t n) {
  const auto m = static_cast<size_t>(d2.rows());
  const double log_self = -0.5 * dims * std::log(2.0 * std::numbers::pi * h * h);
  const double nd = static_cast<double>(n);
  double sum = 0.0;
  for (size_t t = 0; t < m; ++t) {
    double acc = 0.0;
    for (size_t s = 0; s < m; ++s) {
      if (s != t) acc += std::exp(-d2(t, s) / (2.0 * h * h));
    }
    sum += log_self + std::log(std::max(acc / (nd - 1.0), 1.0 / nd));
  }
  return sum;
}

// Silverman's rule in `dims` dimensions from pairwise squared distances: for a Gaussian of
// per-axis sigma, the distance between two samples has median sigma * sqrt(2 * median chi²_dims).
double Bandwidth(const Eigen::MatrixXd& d2, int dims, double floor) {
  const auto m = static_cast<size_t>(d2.rows());
  if (m < 2) return floor;
  std::vector<double> upper;
  for (size_t t = 0; t < m; ++t) {
    for (size_t s = t + 1; s < m; ++s) upper.push_back(d2(t, s));
  }
  const double chi2_median = dims == 3 ? 2.366 : 0.455;
  const double sigma = std::sqrt(Median(upper) / (2.0 * chi2_median));
  return std::max(floor, sigma * std::pow(4.0 / (static_cast<double>(m) * (dims + 2.0)), 1.0 / (dims + 4.0)));
}

}  // namespace

PoseNoise RigidPoseNoise(const RigidTrack& track) {
  const auto n = static_cast<double>(track.model_points.size());
  if (n < 2) return {};
  const double sigma2 = MarkerNoiseVariance(track.rms, track.model_points.size(), track.model);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const auto& m : track.model_points) inertia += m.squaredNorm() * Eigen::Matrix3d::Identity() - m * m.transpose();
  // Rotation covariance sigma² J^-1; an axis model has no spin, whose zero inertia is left out.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  double trace_inverse = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (eig.eigenvalues()[k] > 1e-9 * eig.eigenvalues().maxCoeff()) trace_inverse += 1.0 / eig.eigenvalues()[k];
  }
  return {std::sqrt(sigma2 * trace_inverse), std::sqrt(3.0 * sigma2 / n)};
}

double SharedCentreDistanceSq(const Eigen::Isometry3d& g1, const Eigen::Isometry3d& g2) {
  // Least squares in x of [(R1 - I) / s1; (R2 - I) / s2] x = -[t1 / s1; t2 / s2].
  const double s1 = 2.0 * std::sin(0.5 * Eigen::AngleAxisd(g1.linear()).angle());
  const double s2 = 2.0 * std::sin(0.5 * Eigen::AngleAxisd(g2.linear()).angle());
  const Eigen::Matrix3d a1 = (g1.linear() - Eigen::Matrix3d::Identity()) / s1;
  const Eigen::Matrix3d a2 = (g2.linear() - Eigen::Matrix3d::Identity()) / s2;
  const Eigen::Vector3d b1 = -g1.translation() / s1, b2 = -g2.translation() / s2;
  Eigen::Matrix3d normal = a1.transpose() * a1 + a2.transpose() * a2;
  // Parallel axes leave x free along a line: a tiny ridge picks one point of it.
  normal += 1e-12 * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d x = normal.ldlt().solve(a1.transpose() * b1 + a2.transpose() * b2);
  return (a1 * x - b1).squaredNorm() + (a2 * x - b2).squaredNorm();
}

double RigidMotionEntropy(const std::vector<Eigen::Isometry3d>& motions, const PoseNoise& noise,
                          const RigidMutualInformationOptions& options) {
  const size_t n = motions.size();
  std::vector<Eigen::Isometry3d> rotations;
  std::vector<Eigen::Vector3d> shifts;
  size_t identities = 0;
  double log_theta_sum = 0.0;
  for (const auto& g : motions) {
    const double theta = Eigen::AngleAxisd(g.linear()).angle();
    if (theta > options.rotation_sigmas * noise.angle && theta > 0.0) {
      rotations.push_back(g);
      log_theta_sum += std::log(theta);
    } else if (g.translation().norm() > options.shift_sigmas * noise.shift && g.translation().norm() > 0.0) {
      shifts.push_back(g.translation().normalized());
    } else {
      ++identities;
    }
  }
  Eigen::MatrixXd centre_d2(rotations.size(), rotations.size());
  for (size_t t = 0; t < rotations.size(); ++t) {
    centre_d2(t, t) = 0.0;
    for (size_t s = t + 1; s < rotations.size(); ++s) {
      centre_d2(t, s) = centre_d2(s, t) = SharedCentreDistanceSq(rotations[t], rotations[s]);
    }
  }
  // K_T compares axes of translation: the angle between them, both ways one axis.
  Eigen::MatrixXd axis_d2(shifts.size(), shifts.size());
  for (size_t t = 0; t < shifts.size(); ++t) {
    for (size_t s = 0; s < shifts.size(); ++s) {
      const double angle = std::acos(std::clamp(std::abs(shifts[t].dot(shifts[s])), 0.0, 1.0));
      axis_d2(t, s) = angle * angle;
    }
  }
  // Condition 4: the identities are one atom of unit weight, leave-one-out (n_I - 1) / (n - 1).
  const double nd = static_cast<double>(n);
  double log_density_sum = 0.0;
  for (size_t k = 0; k < identities; ++k) {
    log_density_sum += std::log(std::max((static_cast<double>(identities) - 1.0) / (nd - 1.0), 1.0 / nd));
  }
  log_density_sum += SumLogDensity(centre_d2, Bandwidth(centre_d2, 3, options.min_centre_bandwidth), 3, n);
  log_density_sum += SumLogDensity(axis_d2, Bandwidth(axis_d2, 1, options.min_direction_bandwidth), 1, n);
  const double jacobian = options.jacobian ? 5.0 * log_theta_sum / nd : 0.0;
  return -log_density_sum / nd + jacobian;
}

Eigen::MatrixXd RigidMutualInformationMatrix(const std::vector<RigidTrack>& tracks,
                                             const RigidMutualInformationOptions& options) {
  const auto n = static_cast<int>(tracks.size());
  std::vector<PoseNoise> noise(n);
  for (int s = 0; s < n; ++s) noise[s] = RigidPoseNoise(tracks[s]);
  // H(xi_j): each segment's own motion since its first posed frame, in the world (Eq. 15).
  std::vector<double> marginal(n, 0.0);
#pragma omp parallel for schedule(dynamic)
  for (int s = 0; s < n; ++s) {
    std::vector<size_t> posed;
    for (size_t t = 0; t < tracks[s].poses.size(); ++t) {
      if (tracks[s].poses[t]) posed.push_back(t);
    }
    if (posed.size() < 2) continue;
    const Eigen::Isometry3d first_inverse = tracks[s].poses[posed[0]]->inverse();
    std::vector<Eigen::Isometry3d> motions;
    for (const size_t t : Spread(posed, options.max_frames)) motions.push_back(*tracks[s].poses[t] * first_inverse);
    // A motion against the first frame carries the noise of two poses.
    marginal[s] = RigidMotionEntropy(motions, {std::sqrt(2.0) * noise[s].angle, std::sqrt(2.0) * noise[s].shift}, options);
  }
  Eigen::MatrixXd mi = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  mi.diagonal().setZero();
  ForEachPairInParallel(n, [&](int i, int j) {
    std::vector<size_t> common;
    for (size_t t = 0; t < std::min(tracks[i].poses.size(), tracks[j].poses.size()); ++t) {
      if (tracks[i].poses[t] && tracks[j].poses[t]) common.push_back(t);
    }
    if (common.size() < options.min_common_frames) return;
    // H(xi_j|i) = H(xi_{j|i}) (Eq. 11): j's pose in i's frame, as a motion since the first common
    // frame (Eq. 16). It serves i given j too: that motion is this one inverted and conjugated by
    // a fixed transform, which leaves angles and every d unchanged.
    auto relative = [&](size_t t) { return tracks[i].poses[t]->inverse() * *tracks[j].poses[t]; };
    const Eigen::Isometry3d first_inverse = relative(common[0]).inverse();
    std::vector<Eigen::Isometry3d> motions;
    for (const size_t t : Spread(common, options.max_frames)) motions.push_back(relative(t) * first_inverse);
    // A relative motion since the first frame carries the noise of four poses: two segments in
    // two frames, so its standard deviation is sqrt(2) hypot(sigma_i, sigma_j).
    const PoseNoise pair{2.0 * std::hypot(noise[i].angle, noise[j].angle) / std::sqrt(2.0),
                         2.0 * std::hypot(noise[i].shift, noise[j].shift) / std::sqrt(2.0)};
    mi(i, j) = mi(j, i) = 0.5 * (marginal[i] + marginal[j]) - RigidMotionEntropy(motions, pair, options);
  });
  RankUnweighedPairsLowest(mi);
  return mi;
}

}  // namespace topo
