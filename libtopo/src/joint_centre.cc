#include "libtopo/joint_centre.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "pairwise.h"

namespace topo {
std::optional<JointCentre> FitJointCentre(const RigidTrack& a, const RigidTrack& b,
                                          const JointFitOptions& options) {
  std::vector<size_t> frames;
  for (size_t t = 0; t < std::min(a.poses.size(), b.poses.size()); ++t) {
    if (a.poses[t] && b.poses[t]) frames.push_back(t);
  }
  if (frames.size() < options.min_frames) return std::nullopt;
  // Each frame: [R_a  -R_b] (c_a; c_b) = t_b - t_a.
  std::vector<double> weights(frames.size(), 1.0);
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  std::vector<double> residuals(frames.size());
  for (int round = 0; round <= options.robust_iterations; ++round) {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t k = 0; k < frames.size(); ++k) {
      const Eigen::Isometry3d& pa = *a.poses[frames[k]];
      const Eigen::Isometry3d& pb = *b.poses[frames[k]];
      Eigen::Matrix<double, 3, 6> j;
      j << pa.linear(), -pb.linear();
      normal += weights[k] * j.transpose() * j;
      rhs += weights[k] * j.transpose() * (pb.translation() - pa.translation());
    }
    // Segments that never move against each other leave the centre free along their common
    // motion: a little ridge picks the solution nearest their origins.
    normal += 1e-9 * std::max(1.0, normal.trace()) * Eigen::Matrix<double, 6, 6>::Identity();
    x = normal.ldlt().solve(rhs);
    for (size_t k = 0; k < frames.size(); ++k) {
      residuals[k] = ((*a.poses[frames[k]]) * Eigen::Vector3d(x.head<3>()) -
                      (*b.poses[frames[k]]) * Eigen::Vector3d(x.tail<3>())).norm();
    }
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double scale = std::max(options.huber_scale * sorted[sorted.size() / 2], 1e-9);
    for (size_t k = 0; k < frames.size(); ++k) {
      weights[k] = residuals[k] <= scale ? 1.0 : scale / residuals[k];  // Huber
    }
  }
  JointCentre joint;
  joint.in_a = x.head<3>();
  joint.in_b = x.tail<3>();
  joint.frames = frames.size();
  // The rms under the loss's weights: frames the loss discounts (a segment fitted from fewer
  // markers that frame, a swapped marker) count as little in the weight as in the fit.
  double sum_sq = 0.0, sum_weights = 0.0;
  for (size_t k = 0; k < frames.size(); ++k) {
    sum_sq += weights[k] * residuals[k] * residuals[k];
    sum_weights += weights[k];
  }
  joint.rms = std::sqrt(sum_sq / sum_weights);
  const Eigen::Matrix3d first = a.poses[frames[0]]->linear().transpose() * b.poses[frames[0]]->linear();
  double angle_sq = 0.0;
  for (const size_t t : frames) {
    const Eigen::Matrix3d q = a.poses[t]->linear().transpose() * b.poses[t]->linear();
    const double angle = Eigen::AngleAxisd(first.transpose() * q).angle();
    angle_sq += angle * angle;
  }
  joint.rotation_rms = std::sqrt(angle_sq / static_cast<double>(frames.size()));
  return joint;
}

PairwiseJoints JointWeights(const std::vector<RigidTrack>& tracks, const JointFitOptions& options) {
  const auto n = static_cast<int>(tracks.size());
  PairwiseJoints result;
  Eigen::MatrixXd& w = result.weight;
  w = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  w.diagonal().setZero();
  result.rotation_rms = Eigen::MatrixXd::Zero(n, n);
  ForEachPairInParallel(n, [&](int i, int j) {
    const auto joint = FitJointCentre(tracks[i], tracks[j], options);
    if (!joint) return;
    // Both terms floored alike, so that exact (noiseless) motion stays finite.
    const double floor = 1e-9;
    const double displacement = std::min(joint->rotation_rms, options.rotation_cap) * options.lever;
    w(i, j) = w(j, i) = std::log((displacement + floor) / (joint->rms + floor));
    result.rotation_rms(i, j) = result.rotation_rms(j, i) = joint->rotation_rms;
  });
  RankUnweighedPairsLowest(w);
  return result;
}

}  // namespace topo
