#include "libtopo/rigid_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace topo {
namespace {

struct MarkerResidual {
  MarkerResidual(Eigen::Vector3d model, Eigen::Vector3d observed)
      : model_(std::move(model)), observed_(std::move(observed)) {}
  template <typename T>
  bool operator()(const T* const angle_axis, const T* const translation, T* residual) const {
    const T m[3] = {T(model_.x()), T(model_.y()), T(model_.z())};
    T moved[3];
    ceres::AngleAxisRotatePoint(angle_axis, m, moved);
    for (int i = 0; i < 3; ++i) residual[i] = moved[i] + translation[i] - T(observed_[i]);
    return true;
  }
  Eigen::Vector3d model_, observed_;
};

// Least-squares rotation and translation taking `model` onto `observed` (Kabsch / Umeyama
// without scale).
std::optional<Eigen::Isometry3d> Kabsch(const std::vector<Eigen::Vector3d>& model,
                                        const std::vector<Eigen::Vector3d>& observed) {
  const auto n = static_cast<double>(model.size());
  Eigen::Vector3d mc = Eigen::Vector3d::Zero(), oc = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < model.size(); ++k) {
    mc += model[k] / n;
    oc += observed[k] / n;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < model.size(); ++k) cov += (observed[k] - oc) * (model[k] - mc).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Three markers on one line leave a rotation about it free.
  if (svd.singularValues()[1] < 1e-9 * std::max(1.0, svd.singularValues()[0])) return std::nullopt;
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  pose.translation() = oc - pose.linear() * mc;
  return pose;
}

}  // namespace

const char* ToString(RigidModel model) { return model == RigidModel::kRigid ? "rigid" : "axis"; }

double MarkerNoiseVariance(double rms, size_t markers, RigidModel model) {
  const auto n = static_cast<double>(markers);
  const double dof = std::max(1.0, 3.0 * n - (model == RigidModel::kRigid ? 6.0 : 5.0));
  return rms * rms * n / dof;
}

std::optional<Eigen::Isometry3d> FitRigidPose(const std::vector<Eigen::Vector3d>& model,
                                              const std::vector<std::optional<Eigen::Vector3d>>& observed,
                                              const RigidFitOptions& options) {
  std::vector<Eigen::Vector3d> m, o;
  for (size_t k = 0; k < model.size(); ++k) {
    if (observed[k]) {
      m.push_back(model[k]);
      o.push_back(*observed[k]);
    }
  }
  if (m.size() < 3) return std::nullopt;
  const std::optional<Eigen::Isometry3d> guess = Kabsch(m, o);
  if (!guess || m.size() == 3) return guess;  // three markers: the fit is exact, no outlier to find
  const Eigen::AngleAxisd start(guess->linear());
  const Eigen::Vector3d aa0 = start.angle() * start.axis();
  double angle_axis[3] = {aa0.x(), aa0.y(), aa0.z()};
  double translation[3] = {guess->translation().x(), guess->translation().y(), guess->translation().z()};
  ceres::Problem problem;
  for (size_t k = 0; k < m.size(); ++k) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MarkerResidual, 3, 3, 3>(new MarkerResidual(m[k], o[k])),
                             new ceres::CauchyLoss(options.loss_scale), angle_axis, translation);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 20;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d aa = Eigen::Map<Eigen::Vector3d>(angle_axis);
  pose.linear() = aa.norm() > 0 ? Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix()
                                : Eigen::Matrix3d::Identity();
  pose.translation() = Eigen::Map<Eigen::Vector3d>(translation);
  return pose;
}

namespace {

// One frame's pose from the markers present: the model's rigid pose, or with 2 markers the swing
// that turns the model axis onto the observed one, about their midpoint (the spin about the axis
// is not observable and is left at zero).
std::optional<Eigen::Isometry3d> FitFramePose(const RigidTrack& track,
                                              const std::vector<std::optional<Eigen::Vector3d>>& observed,
                                              const RigidFitOptions& options) {
  if (track.model == RigidModel::kRigid) return FitRigidPose(track.model_points, observed, options);
  size_t a = 0, b = 0, found = 0;
  for (size_t k = 0; k < observed.size(); ++k) {
    if (observed[k]) (found++ == 0 ? a : b) = k;
  }
  if (found != 2) return std::nullopt;
  const Eigen::Vector3d model_axis = track.model_points[b] - track.model_points[a];
  const Eigen::Vector3d seen_axis = *observed[b] - *observed[a];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(model_axis, seen_axis).toRotationMatrix();
  pose.translation() = 0.5 * (*observed[a] + *observed[b]) -
                       pose.linear() * (0.5 * (track.model_points[a] + track.model_points[b]));
  return pose;
}

// The markers seen in frame t that belong to the model.
std::vector<std::optional<Eigen::Vector3d>> ModelMarkers(const SegmentPoints3d& segment, size_t t,
                                                         const std::vector<bool>& in_model) {
  std::vector<std::optional<Eigen::Vector3d>> observed(in_model.size());
  for (size_t k = 0; k < in_model.size() && k < segment.frames[t].size(); ++k) {
    if (in_model[k]) observed[k] = segment.frames[t][k];
  }
  return observed;
}

}  // namespace

RigidTrack FitRigidTrack(const SegmentPoints3d& segment, const RigidFitOptions& options) {
  RigidTrack track;
  track.name = segment.name;
  track.poses.resize(segment.frames.size());
  size_t reference = 0, most = 0;
  for (size_t t = 0; t < segment.frames.size(); ++t) {
    size_t present = 0;
    for (const auto& p : segment.frames[t]) present += p.has_value();
    if (present > most) {
      most = present;
      reference = t;
    }
  }
  if (most < 2) return track;
  const auto& ref = segment.frames[reference];
  std::vector<bool> in_model(ref.size());
  track.model_points.assign(ref.size(), Eigen::Vector3d::Zero());
  for (size_t k = 0; k < ref.size(); ++k) {
    in_model[k] = ref[k].has_value();
    if (ref[k]) track.model_points[k] = *ref[k];
  }
  track.model = most >= 3 ? RigidModel::kRigid : RigidModel::kAxis;
  // The first model is one frame's markers, noise and all; every pose fitted to it inherits that
  // frame's noise as a fixed error. Each round re-estimates the model as the markers' mean place
  // in the segment's frame over all posed frames (generalised Procrustes), which averages it out.
  for (int round = 0; round <= options.model_rounds; ++round) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    size_t in = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
      if (in_model[k]) {
        centroid += track.model_points[k];
        ++in;
      }
    }
    centroid /= static_cast<double>(in);
    for (size_t k = 0; k < ref.size(); ++k) {
      if (in_model[k]) track.model_points[k] -= centroid;
    }
    for (size_t t = 0; t < segment.frames.size(); ++t) {
      track.poses[t] = FitFramePose(track, ModelMarkers(segment, t, in_model), options);
    }
    if (round == options.model_rounds) break;
    std::vector<Eigen::Vector3d> sum(ref.size(), Eigen::Vector3d::Zero());
    std::vector<size_t> count(ref.size(), 0);
    for (size_t t = 0; t < segment.frames.size(); ++t) {
      if (!track.poses[t]) continue;
      const Eigen::Isometry3d to_segment = track.poses[t]->inverse();
      for (size_t k = 0; k < ref.size(); ++k) {
        const auto& seen = in_model[k] && k < segment.frames[t].size() ? segment.frames[t][k] : std::nullopt;
        if (!seen) continue;
        const Eigen::Vector3d local = to_segment * *seen;
        // A marker far from its model place (swapped, or a ghost) is left out of the mean.
        if ((local - track.model_points[k]).norm() > options.loss_scale) continue;
        sum[k] += local;
        ++count[k];
      }
    }
    for (size_t k = 0; k < ref.size(); ++k) {
      if (count[k] > 0) track.model_points[k] = sum[k] / static_cast<double>(count[k]);
    }
  }
  double sum_sq = 0.0;
  size_t count = 0;
  for (size_t t = 0; t < segment.frames.size(); ++t) {
    if (!track.poses[t]) continue;
    for (size_t k = 0; k < ref.size(); ++k) {
      const auto& seen = in_model[k] && k < segment.frames[t].size() ? segment.frames[t][k] : std::nullopt;
      if (!seen) continue;
      sum_sq += (*track.poses[t] * track.model_points[k] - *seen).squaredNorm();
      ++count;
    }
  }
  track.rms = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0;
  if (track.model == RigidModel::kRigid) {
    const double sigma_sq = MarkerNoiseVariance(
        track.rms, static_cast<size_t>(std::count(in_model.begin(), in_model.end(), true)), track.model);
    track.pose_covariance.resize(segment.frames.size());
    for (size_t t = 0; t < segment.frames.size(); ++t) {
      if (!track.poses[t]) continue;
      // The model points of the markers this frame's pose was fitted to.
      const auto observed = ModelMarkers(segment, t, in_model);
      std::vector<Eigen::Vector3d> fitted;
      for (size_t k = 0; k < observed.size(); ++k) {
        if (observed[k]) fitted.push_back(track.model_points[k]);
      }
      PoseCovariance c;
      for (const Eigen::Vector3d& m : fitted) c.centroid += m;
      c.centroid /= static_cast<double>(fitted.size());
      Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
      for (const Eigen::Vector3d& m : fitted) {
        const Eigen::Vector3d d = m - c.centroid;
        inertia += d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
      }
      c.centroid_variance = sigma_sq / static_cast<double>(fitted.size());
      c.rotation = sigma_sq * inertia.inverse();
      track.pose_covariance[t] = c;
    }
  }
  return track;
}

}  // namespace topo
