#include "libtopo/skeleton_motion.h"

#include <limits>

#include <Eigen/Dense>

#include "libtopo/nearest_rotation.h"
#include "libtopo/tree_normal_equations.h"

namespace topo {
namespace {

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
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
  // Each segment's markers enter the normal equations through five sums (below), so a frame's
  // work is its markers plus a 3x3 block for each pair of rotations above a segment, rather than
  // that block for every marker: FitSkeletonMotion was a sixth of skeleton's time (issue #14).
#pragma omp parallel
  {
    Eigen::MatrixXd normal(unknowns, unknowns);
    Eigen::VectorXd rhs(unknowns), step(unknowns);
    std::vector<Eigen::Matrix3d> rotation(n), turn(n), best_rotation(n);
    Eigen::Vector3d best_root = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> joint(n);
    std::vector<size_t> moved;  // the rotations a segment's markers depend on: unlocked ancestors
    TreeNormalEquations solver(skeleton.parent);
#pragma omp for schedule(static)
    for (size_t t = 0; t < frames; ++t) {
      for (size_t i = 0; i < n; ++i) {
        rotation[i] = locked(i) ? Eigen::Matrix3d(rotation[skeleton.parent[i]] * held[i])
                                : Eigen::Matrix3d(skeleton.poses[i][t].linear());
      }
      Eigen::Vector3d root = skeleton.poses[0][t] * skeleton.origin[0];
      const auto place_joints = [&] {
        for (size_t i = 0; i < n; ++i) {
          const int p = skeleton.parent[i];
          joint[i] = p < 0 ? root : joint[p] + rotation[p] * skeleton.offset[i];
        }
      };
      // A root not posed this frame holds its pose from another frame, which can be far from
      // where the subject has walked to since; from there the steps need not reach the markers
      // (PlugInC3D.c3d: a thigh's markers 1.7 m off in the frames before its pelvis is seen).
      // The posed segment nearest below it puts its own joint where its pose says, and the root
      // follows.
      const auto posed = [&](size_t i) { return tracks[skeleton.track[i]].poses[t].has_value(); };
      if (!posed(0)) {
        size_t nearest = 0;  // none
        for (size_t i = 1; i < n; ++i) {
          if (posed(i) && (nearest == 0 || chain[i].size() < chain[nearest].size())) nearest = i;
        }
        if (nearest > 0) {
          place_joints();
          root += skeleton.poses[nearest][t] * skeleton.origin[nearest] - joint[nearest];
        }
      }
      // Likewise a segment not posed holds an old rotation: it is turned (the least turn) so that
      // its bone to a posed child ends at that child's joint.
      for (size_t i = 0; i < n; ++i) {
        if (posed(i) || locked(i)) continue;
        for (size_t c = i + 1; c < n; ++c) {
          if (skeleton.parent[c] != static_cast<int>(i) || !posed(c)) continue;
          place_joints();
          const Eigen::Vector3d bone = rotation[i] * skeleton.offset[c];
          const Eigen::Vector3d aim = skeleton.poses[c][t] * skeleton.origin[c] - joint[i];
          if (bone.norm() > 0.0 && aim.norm() > 0.0) {
            rotation[i] = Eigen::Quaterniond::FromTwoVectors(bone, aim).toRotationMatrix() * rotation[i];
          }
          break;
        }
      }
      for (size_t i = 0; i < n; ++i) {
        if (locked(i)) rotation[i] = rotation[skeleton.parent[i]] * held[i];  // turned with its parent
      }
      // A whole Gauss-Newton step can raise the cost where many markers lie in Huber's linear
      // part (on 01_01.c3d, in a third of the frames), or run astray from a start far off (a
      // segment's pose pulled 40-60 mm by a glitch once carried the upper body a metre away).
      // Each state's cost is summed as its step is built, and one more pass sums the last's; a
      // state that costs more than the best (by more than a part in a million, so that
      // converged steps stand) is given up, and half the step is taken from the best instead.
      double best_cost = std::numeric_limits<double>::infinity(), scale = 1.0;
      // The state `scale` times `step` from the best. The Jacobian turns each joint's whole
      // subtree about it, so the step does too: a segment turns by its own step after its
      // parent's (parents come before children).
      const auto take_step = [&] {
        root = best_root + scale * step.head<3>();
        for (size_t i = 0; i < n; ++i) {
          const Eigen::Vector3d w = scale * step.segment<3>(3 + 3 * static_cast<int>(i));
          const Eigen::Matrix3d own =
              w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
          turn[i] = skeleton.parent[i] < 0 ? own : own * turn[skeleton.parent[i]];
          rotation[i] = turn[i] * best_rotation[i];
        }
      };
      for (int iteration = 0; iteration <= options.iterations; ++iteration) {
        const bool evaluate_only = iteration == options.iterations;
        place_joints();
        normal.setZero();
        rhs.setZero();
        bool any = false;
        double cost = 0.0;
        for (size_t i = 0; i < n; ++i) {
          const RigidTrack& track = tracks[skeleton.track[i]];
          const auto seen = markers[skeleton.track[i]].Frame(t);
          // Over the segment's markers, with d = x - j_i (x the marker carried by the skeleton,
          // j_i its joint) and r = x - y: W = sum w, D = sum w d, DD = sum w d dᵀ, Rs = sum w r,
          // DxR = sum w d x r.
          double total = 0.0;
          Eigen::Vector3d sum_d = Eigen::Vector3d::Zero(), sum_r = Eigen::Vector3d::Zero(),
                          sum_d_cross_r = Eigen::Vector3d::Zero();
          Eigen::Matrix3d sum_dd = Eigen::Matrix3d::Zero();
          for (size_t k = 0; k < seen.size() && k < track.model_points.size(); ++k) {
            if (!seen[k] || track.LeftOut(t, k)) continue;
            const Eigen::Vector3d d = rotation[i] * (track.model_points[k] - skeleton.origin[i]);
            const Eigen::Vector3d r = joint[i] + d - *seen[k];
            const double distance = r.norm();
            const double w = distance <= options.huber ? 1.0 : options.huber / distance;  // Huber
            cost += distance <= options.huber ? 0.5 * distance * distance
                                               : options.huber * (distance - 0.5 * options.huber);
            total += w;
            sum_d += w * d;
            sum_dd += w * d * d.transpose();
            sum_r += w * r;
            sum_d_cross_r += w * d.cross(r);
          }
          if (total == 0.0) continue;
          any = true;
          if (evaluate_only) continue;
          // A marker's Jacobian is I for the root position and B_a = [p_a]x for the rotation
          // about each joint a above it, p_a = j_a - x = e_a - d with e_a = j_a - j_i. Summed
          // over the markers: sum w B_a = [W e_a - D]x, sum w B_aᵀ B_b = (sum w p_a.p_b) I -
          // sum w p_b p_aᵀ, and sum w B_aᵀ r = -(e_a x Rs - DxR).
          moved.clear();
          for (const size_t a : chain[i]) {
            if (!locked(a)) moved.push_back(a);  // no rotation of its own: its parent's turns it
          }
          normal.block<3, 3>(0, 0) += total * Eigen::Matrix3d::Identity();
          rhs.head<3>() -= sum_r;
          // TreeNormalEquations reads only the blocks of an ancestor's (or the root
          // position's) row and a descendant's column, so only they are summed (moved is root
          // first).
          for (size_t ia = 0; ia < moved.size(); ++ia) {
            const size_t a = moved[ia];
            const Eigen::Vector3d ea = joint[a] - joint[i];
            const int ca = 3 + 3 * static_cast<int>(a);
            normal.block<3, 3>(0, ca) += Cross(total * ea - sum_d);
            rhs.segment<3>(ca) += ea.cross(sum_r) - sum_d_cross_r;
            for (size_t ib = ia; ib < moved.size(); ++ib) {
              const size_t b = moved[ib];
              const Eigen::Vector3d eb = joint[b] - joint[i];
              const double dot = total * ea.dot(eb) - ea.dot(sum_d) - eb.dot(sum_d) + sum_dd.trace();
              const Eigen::Matrix3d outer =
                  total * eb * ea.transpose() - eb * sum_d.transpose() - sum_d * ea.transpose() + sum_dd;
              normal.block<3, 3>(ca, 3 + 3 * static_cast<int>(b)) += dot * Eigen::Matrix3d::Identity() - outer;
            }
          }
        }
        if (!any) break;
        if (cost > best_cost * (1.0 + 1e-6)) {
          scale *= 0.5;
          take_step();
          continue;
        }
        best_cost = std::min(best_cost, cost);
        best_root = root;
        best_rotation = rotation;
        if (evaluate_only) break;
        // A little damping: rotations no marker depends on stay where they are.
        for (int u = 0; u < unknowns; ++u) normal(u, u) += std::max(1e-6 * normal(u, u), 1e-3);
        step = rhs;
        solver.Solve(normal, step);
        scale = 1.0;
        take_step();
      }
      // The frame keeps the best state evaluated: a half step taken after the last pass never was.
      if (best_cost < std::numeric_limits<double>::infinity()) {
        root = best_root;
        rotation = best_rotation;
      }
      place_joints();
      for (size_t i = 0; i < n; ++i) {
        skeleton.poses[i][t].linear() = rotation[i];
        skeleton.poses[i][t].translation() = joint[i] - rotation[i] * skeleton.origin[i];
      }
    }
  }
}

}  // namespace topo
