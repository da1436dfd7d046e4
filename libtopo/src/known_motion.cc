#include "libtopo/known_motion.h"

#include <algorithm>
#include <cmath>

#include "libtopo/joint_centre.h"
#include "pairwise.h"

namespace topo {

std::pair<double, double> RelativeMotionRange(const KnownBody& a, const KnownBody& b) {
  const Eigen::Isometry3d first = a.poses[0].inverse() * b.poses[0];
  double angle = 0.0, shift = 0.0;
  for (size_t t = 1; t < a.poses.size(); ++t) {
    const Eigen::Isometry3d rel = a.poses[t].inverse() * b.poses[t];
    angle = std::max(angle, Eigen::AngleAxisd(first.linear().transpose() * rel.linear()).angle());
    shift = std::max(shift, (rel.translation() - first.translation()).norm());
  }
  return {angle, shift};
}

PreparedBodies PrepareKnownMotion(const std::vector<KnownBody>& bodies, double angle_tolerance,
                                  double length_tolerance) {
  const size_t n = bodies.size();
  PreparedBodies prepared;
  std::vector<bool> dropped(n, false);
  std::vector<std::vector<int>> children(n);
  for (size_t j = 0; j < n; ++j) {
    if (bodies[j].parent >= 0) children[bodies[j].parent].push_back(static_cast<int>(j));
  }
  // Ground roots.
  std::vector<int> parent(n);
  for (size_t j = 0; j < n; ++j) parent[j] = bodies[j].parent;
  for (size_t r = 0; r < n; ++r) {
    if (bodies[r].parent >= 0 || children[r].size() != 1 || bodies[r].poses.empty()) continue;
    const int child = children[r][0];
    const double shift = RelativeMotionRange(bodies[r], bodies[child]).second;
    if (shift > length_tolerance) {
      dropped[r] = true;
      parent[child] = -1;
      prepared.notes.push_back("left out " + bodies[r].name + ": a ground projection, its one child " +
                               bodies[child].name + " translates against it by up to " +
                               std::to_string(shift));
    }
  }
  // Locked joints join their parent's group (parents come first, so a group's top is known).
  std::vector<int> group_of(n, -1);
  std::vector<int> group_top;
  for (size_t j = 0; j < n; ++j) {
    if (dropped[j]) continue;
    const int p = parent[j];
    if (p >= 0 && !bodies[j].poses.empty()) {
      const auto [angle, shift] = RelativeMotionRange(bodies[p], bodies[j]);
      if (angle <= angle_tolerance && shift <= length_tolerance) {
        group_of[j] = group_of[p];
        prepared.notes.push_back("merged " + bodies[j].name + " into " + bodies[group_top[group_of[p]]].name +
                                 ": it never moves against its parent " + bodies[p].name);
        continue;
      }
    }
    group_of[j] = static_cast<int>(group_top.size());
    group_top.push_back(static_cast<int>(j));
  }
  // One track a group: the top body's poses, every member's points in its frame.
  for (size_t g = 0; g < group_top.size(); ++g) {
    const KnownBody& top = bodies[group_top[g]];
    RigidTrack track;
    track.name = top.name;
    for (const Eigen::Isometry3d& pose : top.poses) track.poses.emplace_back(pose);
    for (size_t j = 0; j < n; ++j) {
      if (group_of[j] != static_cast<int>(g)) continue;
      const Eigen::Isometry3d into_top = top.poses[0].inverse() * bodies[j].poses[0];
      for (const auto& p : bodies[j].points) track.model_points.push_back(into_top * p);
    }
    prepared.tracks.push_back(std::move(track));
    const int p = parent[group_top[g]];
    prepared.file_parent.push_back(p >= 0 ? group_of[p] : -1);
  }
  return prepared;
}

Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> ExactJoints(const std::vector<RigidTrack>& tracks,
                                                                double angle_tolerance, double length_tolerance) {
  const auto n = static_cast<int>(tracks.size());
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> exact = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(n, n, false);
  ForEachPairInParallel(n, [&](int i, int j) {
    const std::optional<JointCentre> joint = FitJointCentre(tracks[i], tracks[j]);
    exact(i, j) = exact(j, i) = joint && joint->rotation_rms > angle_tolerance && joint->rms <= length_tolerance;
  });
  return exact;
}

}  // namespace topo
