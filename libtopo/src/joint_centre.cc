#include "libtopo/joint_centre.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <ceres/ceres.h>

#include "pairwise.h"

namespace topo {
namespace {

std::vector<size_t> CommonFrames(const RigidTrack& a, const RigidTrack& b) {
  std::vector<size_t> frames;
  for (size_t t = 0; t < std::min(a.poses.size(), b.poses.size()); ++t) {
    if (a.poses[t] && b.poses[t]) frames.push_back(t);
  }
  return frames;
}

// The frames' relative rotations Q = R_a^T R_b and the joint equations in a's frame. Each
// frame's R_a c_a + t_a = R_b c_b + t_b is, rotated by R_a^T (which keeps lengths),
// c_a - Q c_b = u with u = R_a^T (t_b - t_a): least squares then needs per frame only Q, u and
// Q^T u, since R_a^T R_a = R_b^T R_b = I.
struct JointEquations {
  std::vector<Eigen::Matrix3d> q;
  std::vector<Eigen::Vector3d> u, qt_u;
};

JointEquations EquationsOf(const RigidTrack& a, const RigidTrack& b, const std::vector<size_t>& frames) {
  JointEquations e;
  e.q.reserve(frames.size());
  e.u.reserve(frames.size());
  e.qt_u.reserve(frames.size());
  for (const size_t t : frames) {
    const Eigen::Isometry3d& pa = *a.poses[t];
    const Eigen::Isometry3d& pb = *b.poses[t];
    e.q.push_back(pa.linear().transpose() * pb.linear());
    e.u.push_back(pa.linear().transpose() * (pb.translation() - pa.translation()));
    e.qt_u.push_back(e.q.back().transpose() * e.u.back());
  }
  return e;
}

// The rms angle of b's rotation against a's away from the first frame.
double RotationRms(const std::vector<Eigen::Matrix3d>& q) {
  const Eigen::Matrix3d first_inverse = q[0].transpose();
  double angle_sq = 0.0;
  for (const Eigen::Matrix3d& qt : q) {
    const double angle = Eigen::AngleAxisd(first_inverse * qt).angle();
    angle_sq += angle * angle;
  }
  return std::sqrt(angle_sq / static_cast<double>(q.size()));
}

}  // namespace

std::optional<JointCentre> FitJointCentre(const RigidTrack& a, const RigidTrack& b,
                                          const JointFitOptions& options) {
  const std::vector<size_t> frames = CommonFrames(a, b);
  if (frames.size() < options.min_frames) return std::nullopt;
  const JointEquations eq = EquationsOf(a, b, frames);
  // Each frame: [I  -Q] (c_a; c_b) = u, so the normal equations are [[W I, -S], [-S^T, W I]]
  // (c_a; c_b) = (sum w u; -sum w Q^T u) with W = sum w and S = sum w Q.
  std::vector<double> weights(frames.size(), 1.0);
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  std::vector<double> residuals(frames.size()), sorted(frames.size());
  for (int round = 0; round <= options.robust_iterations; ++round) {
    double total = 0.0;
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs_a = Eigen::Vector3d::Zero(), rhs_b = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < frames.size(); ++k) {
      total += weights[k];
      s += weights[k] * eq.q[k];
      rhs_a += weights[k] * eq.u[k];
      rhs_b -= weights[k] * eq.qt_u[k];
    }
    Eigen::Matrix<double, 6, 6> normal;
    normal << total * Eigen::Matrix3d::Identity(), -s, -s.transpose(), total * Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << rhs_a, rhs_b;
    // Segments that never move against each other leave the centre free along their common
    // motion: a little ridge picks the solution nearest their origins.
    normal += 1e-9 * std::max(1.0, normal.trace()) * Eigen::Matrix<double, 6, 6>::Identity();
    x = normal.ldlt().solve(rhs);
    const Eigen::Vector3d ca = x.head<3>(), cb = x.tail<3>();
    for (size_t k = 0; k < frames.size(); ++k) residuals[k] = (ca - eq.q[k] * cb - eq.u[k]).norm();
    sorted = residuals;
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
  joint.rotation_rms = RotationRms(eq.q);
  return joint;
}

namespace {

// One frame's joint residual whitened by its predicted covariance: L⁻¹ r with L Lᵀ = C_t(c).
class WhitenedJointResidual {
 public:
  WhitenedJointResidual(const Eigen::Isometry3d& pose_a, const PoseCovariance& noise_a,
                        const Eigen::Isometry3d& pose_b, const PoseCovariance& noise_b)
      : pose_a_(pose_a), pose_b_(pose_b), noise_a_(noise_a), noise_b_(noise_b) {}

  template <typename T>
  bool operator()(const T* const centre_a, const T* const centre_b, T* residual) const {
    using Vector = Eigen::Matrix<T, 3, 1>;
    using Matrix = Eigen::Matrix<T, 3, 3>;
    const Vector ca = Eigen::Map<const Vector>(centre_a), cb = Eigen::Map<const Vector>(centre_b);
    const Matrix ra = pose_a_.linear().cast<T>(), rb = pose_b_.linear().cast<T>();
    const Vector r = ra * ca + pose_a_.translation().cast<T>() - rb * cb - pose_b_.translation().cast<T>();
    const Matrix c = ra * noise_a_.AtPoint(ca) * ra.transpose() + rb * noise_b_.AtPoint(cb) * rb.transpose();
    // Cholesky of the 3x3 covariance, then forward substitution.
    using std::sqrt;
    Matrix l = Matrix::Zero();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j <= i; ++j) {
        T sum = c(i, j);
        for (int k = 0; k < j; ++k) sum -= l(i, k) * l(j, k);
        if (i == j) {
          if (!(sum > T(0))) return false;
          l(i, i) = sqrt(sum);
        } else {
          l(i, j) = sum / l(j, j);
        }
      }
    }
    for (int i = 0; i < 3; ++i) {
      T sum = r(i);
      for (int k = 0; k < i; ++k) sum -= l(i, k) * residual[k];
      residual[i] = sum / l(i, i);
    }
    return true;
  }

 private:
  Eigen::Isometry3d pose_a_, pose_b_;
  PoseCovariance noise_a_, noise_b_;
};

// The tie to the least-squares centre: (c - c0) / tie.
struct CentreTie {
  template <typename T>
  bool operator()(const T* const centre_a, const T* const centre_b, T* residual) const {
    for (int i = 0; i < 3; ++i) {
      residual[i] = (centre_a[i] - T(start.head<3>()[i])) / T(tie);
      residual[3 + i] = (centre_b[i] - T(start.tail<3>()[i])) / T(tie);
    }
    return true;
  }
  Eigen::Matrix<double, 6, 1> start;
  double tie;
};

}  // namespace

JointCentre RefineJointCentre(const RigidTrack& a, const RigidTrack& b, const JointCentre& initial,
                              const JointRefineOptions& options) {
  if (a.pose_covariance.empty() || b.pose_covariance.empty() || options.tie <= 0) return initial;
  std::vector<size_t> frames = CommonFrames(a, b);
  std::erase_if(frames, [&](size_t t) { return !a.pose_covariance[t] || !b.pose_covariance[t]; });
  // Noiseless poses: least squares is already exact, and there is nothing to whiten by.
  const double noise = a.rms + b.rms;
  if (frames.empty() || !(noise > 1e-9)) return initial;
  double centre_a[3] = {initial.in_a.x(), initial.in_a.y(), initial.in_a.z()};
  double centre_b[3] = {initial.in_b.x(), initial.in_b.y(), initial.in_b.z()};
  ceres::Problem problem;
  for (const size_t t : frames) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<WhitenedJointResidual, 3, 3, 3>(
                                 new WhitenedJointResidual(*a.poses[t], *a.pose_covariance[t], *b.poses[t],
                                                           *b.pose_covariance[t])),
                             new ceres::HuberLoss(options.huber), centre_a, centre_b);
  }
  Eigen::Matrix<double, 6, 1> start;
  start << initial.in_a, initial.in_b;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CentreTie, 6, 3, 3>(new CentreTie{start, options.tie}),
                           nullptr, centre_a, centre_b);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) return initial;
  JointCentre refined = initial;
  refined.in_a = Eigen::Map<const Eigen::Vector3d>(centre_a);
  refined.in_b = Eigen::Map<const Eigen::Vector3d>(centre_b);
  double sum_sq = 0.0;
  for (const size_t t : frames) {
    sum_sq += (*a.poses[t] * refined.in_a - *b.poses[t] * refined.in_b).squaredNorm();
  }
  refined.rms = std::sqrt(sum_sq / static_cast<double>(frames.size()));
  return refined;
}

std::optional<JointCentre> LocateJoint(const RigidTrack& a, const RigidTrack& b, const JointFitOptions& fit,
                                       const JointRefineOptions& refine) {
  const std::optional<JointCentre> joint = FitJointCentre(a, b, fit);
  if (!joint) return joint;
  return RefineJointCentre(a, b, *joint, refine);
}

Eigen::MatrixXd RelativeRotationRms(const std::vector<RigidTrack>& tracks, size_t min_frames) {
  const auto n = static_cast<int>(tracks.size());
  Eigen::MatrixXd rotation = Eigen::MatrixXd::Zero(n, n);
  ForEachPairInParallel(n, [&](int i, int j) {
    const std::vector<size_t> frames = CommonFrames(tracks[i], tracks[j]);
    if (frames.size() >= std::max<size_t>(min_frames, 1)) {
      rotation(i, j) = rotation(j, i) = RotationRms(EquationsOf(tracks[i], tracks[j], frames).q);
    }
  });
  return rotation;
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
