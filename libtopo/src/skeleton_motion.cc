#include "libtopo/skeleton_motion.h"

#include <Eigen/Dense>

namespace topo {
namespace {

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The rotation nearest (Frobenius) to the sum of rotations: their chordal mean.
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& sum) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace

void FitSkeletonMotion(RecoveredSkeleton& skeleton, const std::vector<RigidTrack>& tracks,
                       const std::vector<SegmentPoints3d>& markers, const SkeletonMotionOptions& options) {
  const size_t n = skeleton.names.size();
  if (n == 0) return;
  const size_t frames = skeleton.poses[0].size();
  // Each segment's ancestors, itself included, root first: the rotations that move its markers.
  std::vector<std::vector<size_t>> chain(n);
  for (size_t i = 0; i < n; ++i) {
    for (int a = static_cast<int>(i); a >= 0; a = skeleton.parent[a]) chain[i].insert(chain[i].begin(), a);
  }
  const int unknowns = static_cast<int>(3 + 3 * n);
  const auto locked = [&](size_t i) { return i < options.locked.size() && options.locked[i] && skeleton.parent[i] >= 0; };
  std::vector<Eigen::Matrix3d> held(n, Eigen::Matrix3d::Identity());  // a locked segment's rotation in its parent's
  for (size_t i = 0; i < n; ++i) {
    if (!locked(i)) continue;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (size_t t = 0; t < frames; ++t) {
      sum += skeleton.poses[skeleton.parent[i]][t].linear().transpose() * skeleton.poses[i][t].linear();
    }
    held[i] = NearestRotation(sum);
  }
#pragma omp parallel for schedule(static)
  for (size_t t = 0; t < frames; ++t) {
    std::vector<Eigen::Matrix3d> rotation(n);
    for (size_t i = 0; i < n; ++i) {
      rotation[i] = locked(i) ? Eigen::Matrix3d(rotation[skeleton.parent[i]] * held[i]) : Eigen::Matrix3d(skeleton.poses[i][t].linear());
    }
    Eigen::Vector3d root = skeleton.poses[0][t] * skeleton.origin[0];
    std::vector<Eigen::Vector3d> joint(n);
    const auto place_joints = [&] {
      for (size_t i = 0; i < n; ++i) {
        const int p = skeleton.parent[i];
        joint[i] = p < 0 ? root : joint[p] + rotation[p] * skeleton.offset[i];
      }
    };
    for (int iteration = 0; iteration < options.iterations; ++iteration) {
      place_joints();
      Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
      std::vector<Eigen::Matrix3d> blocks;
      std::vector<int> columns;
      bool any = false;
      for (size_t i = 0; i < n; ++i) {
        const RigidTrack& track = tracks[skeleton.track[i]];
        const auto& seen = markers[skeleton.track[i]].frames[t];
        for (size_t k = 0; k < seen.size() && k < track.model_points.size(); ++k) {
          if (!seen[k]) continue;
          const Eigen::Vector3d x = joint[i] + rotation[i] * (track.model_points[k] - skeleton.origin[i]);
          const Eigen::Vector3d r = x - *seen[k];
          const double distance = r.norm();
          const double w = distance <= options.huber ? 1.0 : options.huber / distance;  // Huber
          // The marker's Jacobian has a 3x3 block for the root position and one for each
          // rotation above it: accumulate JᵀJ block by block.
          blocks.clear();
          columns.clear();
          blocks.push_back(Eigen::Matrix3d::Identity());
          columns.push_back(0);
          for (const size_t a : chain[i]) {
            if (locked(a)) continue;  // no rotation of its own: its parent's turns it
            blocks.push_back(-Cross(x - joint[a]));
            columns.push_back(3 + 3 * static_cast<int>(a));
          }
          for (size_t u = 0; u < blocks.size(); ++u) {
            rhs.segment<3>(columns[u]) -= w * blocks[u].transpose() * r;
            for (size_t v = 0; v < blocks.size(); ++v) {
              normal.block<3, 3>(columns[u], columns[v]) += w * blocks[u].transpose() * blocks[v];
            }
          }
          any = true;
        }
      }
      if (!any) break;
      // A little damping: rotations no marker depends on stay where they are.
      for (int u = 0; u < unknowns; ++u) normal(u, u) += std::max(1e-6 * normal(u, u), 1e-3);
      const Eigen::VectorXd step = normal.ldlt().solve(rhs);
      root += step.head<3>();
      // The Jacobian turns each joint's whole subtree about it, so the step does too: a segment
      // turns by its own step after its parent's (parents come before children).
      std::vector<Eigen::Matrix3d> turn(n);
      for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d w = step.segment<3>(3 + 3 * static_cast<int>(i));
        const Eigen::Matrix3d own =
            w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
        turn[i] = skeleton.parent[i] < 0 ? own : own * turn[skeleton.parent[i]];
        rotation[i] = turn[i] * rotation[i];
      }
    }
    place_joints();
    for (size_t i = 0; i < n; ++i) {
      skeleton.poses[i][t].linear() = rotation[i];
      skeleton.poses[i][t].translation() = joint[i] - rotation[i] * skeleton.origin[i];
    }
  }
}

}  // namespace topo
