#include "pipeline/rigid_bodies.h"

#include <algorithm>
#include <cmath>

namespace pipeline {

std::vector<topo::KnownBody> KnownBodies(const mocap::Skeleton& skeleton) {
  std::vector<topo::KnownBody> bodies(skeleton.joints.size());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    bodies[j].name = skeleton.joints[j].name;
    bodies[j].parent = skeleton.joints[j].parent;
    bodies[j].points.push_back(Eigen::Vector3d::Zero());
    if (skeleton.joints[j].end_site) bodies[j].points.push_back(*skeleton.joints[j].end_site);
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) bodies[parent].points.push_back(skeleton.joints[j].offset);
  }
  for (size_t t = 0; t < skeleton.num_frames; ++t) {
    const std::vector<Eigen::Isometry3d> global = mocap::GlobalPoses(skeleton, t);
    for (size_t j = 0; j < global.size(); ++j) bodies[j].poses.push_back(global[j]);
  }
  return bodies;
}

namespace {

// Z, Y, X angles in degrees with R = Rz Ry Rx, as BVH's "Zrotation Yrotation Xrotation".
Eigen::Vector3d ZyxDegrees(const Eigen::Matrix3d& r) {
  return r.eulerAngles(2, 1, 0) * (180.0 / M_PI);
}

}  // namespace

mocap::Skeleton ToBvhSkeleton(const topo::RecoveredSkeleton& s, double frame_time, size_t begin, size_t end) {
  using mocap::Channel;
  mocap::Skeleton out;
  out.frame_time = frame_time;
  const size_t n = s.names.size();
  std::vector<bool> has_child(n, false);
  for (size_t j = 0; j < n; ++j) {
    if (s.parent[j] >= 0) has_child[s.parent[j]] = true;
  }
  for (size_t j = 0; j < n; ++j) {
    mocap::SkeletonJoint joint;
    joint.name = s.names[j];
    joint.parent = s.parent[j];
    joint.offset = s.parent[j] < 0 ? Eigen::Vector3d::Zero() : s.offset[j];
    if (s.parent[j] < 0) {
      joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    }
    joint.channels.insert(joint.channels.end(), {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation});
    // The segment's markers centre on its frame's origin: the tip a viewer draws to.
    if (!has_child[j]) joint.end_site = -s.origin[j];
    out.joints.push_back(std::move(joint));
  }
  end = std::min(end, s.poses.empty() ? 0 : s.poses[0].size());
  out.num_frames = end > begin ? end - begin : 0;
  out.motion.reserve(out.num_frames * out.NumChannels());
  for (size_t t = begin; t < end; ++t) {
    for (size_t j = 0; j < n; ++j) {
      const Eigen::Matrix3d& r = s.poses[j][t].linear();
      if (s.parent[j] < 0) {
        const Eigen::Vector3d p = s.poses[j][t] * s.origin[j];
        out.motion.insert(out.motion.end(), {p.x(), p.y(), p.z()});
        const Eigen::Vector3d a = ZyxDegrees(r);
        out.motion.insert(out.motion.end(), {a[0], a[1], a[2]});
      } else {
        const Eigen::Vector3d a = ZyxDegrees(s.poses[s.parent[j]][t].linear().transpose() * r);
        out.motion.insert(out.motion.end(), {a[0], a[1], a[2]});
      }
    }
  }
  return out;
}

}  // namespace pipeline
