#include "mocap_io/skeleton.h"

#include <cmath>
#include <numbers>

namespace mocap {

const char* ToString(Channel channel) {
  switch (channel) {
    case Channel::kXposition:
      return "Xposition";
    case Channel::kYposition:
      return "Yposition";
    case Channel::kZposition:
      return "Zposition";
    case Channel::kXrotation:
      return "Xrotation";
    case Channel::kYrotation:
      return "Yrotation";
    case Channel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

size_t Skeleton::NumChannels() const {
  size_t n = 0;
  for (const SkeletonJoint& j : joints) n += j.channels.size();
  return n;
}

std::vector<size_t> Skeleton::ChannelStarts() const {
  std::vector<size_t> starts;
  size_t n = 0;
  for (const SkeletonJoint& j : joints) {
    starts.push_back(n);
    n += j.channels.size();
  }
  return starts;
}

int Skeleton::Find(const std::string& name) const {
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

Eigen::Isometry3d LocalPose(const Skeleton& skeleton, size_t joint, size_t frame,
                            const std::vector<size_t>& channel_starts) {
  const SkeletonJoint& j = skeleton.joints[joint];
  const size_t stride = channel_starts.back() + skeleton.joints.back().channels.size();
  const double* values = skeleton.motion.data() + frame * stride + channel_starts[joint];
  Eigen::Vector3d translation = j.offset;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  constexpr double kRadians = std::numbers::pi / 180.0;
  for (size_t c = 0; c < j.channels.size(); ++c) {
    const double v = values[c];
    switch (j.channels[c]) {
      case Channel::kXposition:
        translation.x() = v;
        break;
      case Channel::kYposition:
        translation.y() = v;
        break;
      case Channel::kZposition:
        translation.z() = v;
        break;
      case Channel::kXrotation:
        rotation *= Eigen::AngleAxisd(v * kRadians, Eigen::Vector3d::UnitX()).toRotationMatrix();
        break;
      case Channel::kYrotation:
        rotation *= Eigen::AngleAxisd(v * kRadians, Eigen::Vector3d::UnitY()).toRotationMatrix();
        break;
      case Channel::kZrotation:
        rotation *= Eigen::AngleAxisd(v * kRadians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        break;
    }
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

std::vector<Eigen::Isometry3d> GlobalPoses(const Skeleton& skeleton, size_t frame) {
  const std::vector<size_t> starts = skeleton.ChannelStarts();
  std::vector<Eigen::Isometry3d> global(skeleton.joints.size());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Eigen::Isometry3d local = LocalPose(skeleton, j, frame, starts);
    const int parent = skeleton.joints[j].parent;
    global[j] = parent < 0 ? local : global[parent] * local;
  }
  return global;
}

MarkerRecording JointPositions(const Skeleton& skeleton) {
  MarkerRecording rec;
  for (const SkeletonJoint& j : skeleton.joints) rec.labels.push_back(j.name);
  rec.dims = 3;
  rec.rate = skeleton.frame_time > 0 ? 1.0 / skeleton.frame_time : 0.0;
  rec.units = rec.file_units = "";  // BVH states no units
  rec.ResizeMissing(skeleton.num_frames);
  for (size_t t = 0; t < skeleton.num_frames; ++t) {
    const std::vector<Eigen::Isometry3d> global = GlobalPoses(skeleton, t);
    for (size_t j = 0; j < global.size(); ++j) {
      for (int axis = 0; axis < 3; ++axis) rec.Set(t, j, axis, global[j].translation()[axis]);
    }
  }
  return rec;
}

}  // namespace mocap
