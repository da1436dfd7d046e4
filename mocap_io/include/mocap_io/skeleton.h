// An animated joint hierarchy: what BVH files hold, what assimp imports and exports, and what
// mocaptopo writes for a recovered topology.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mocap_io/marker_recording.h"

namespace mocap {

enum class Channel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };
const char* ToString(Channel channel);  // "Xposition" ...

struct SkeletonJoint {
  std::string name;
  int parent = -1;  // -1 for a root; a skeleton may have several
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // from the parent's origin, in its frame
  // Animated channels, in the order their values appear and their rotations compose: the
  // rotation is R(first) R(second) R(third), in degrees. A position channel replaces that
  // coordinate of the offset.
  std::vector<Channel> channels;
  std::optional<Eigen::Vector3d> end_site;  // a leaf's tip, in its frame
};

struct Skeleton {
  std::vector<SkeletonJoint> joints;  // every parent before its children
  double frame_time = 0.0;            // seconds
  size_t num_frames = 0;
  std::vector<double> motion;  // num_frames x NumChannels(), joints' channels in joint order

  size_t NumChannels() const;
  // Index of joint j's first channel within a frame's values.
  std::vector<size_t> ChannelStarts() const;
  int Find(const std::string& name) const;  // -1 when absent
};

// The transform from joint j's frame to its parent's in `frame` (to the world's for a root).
Eigen::Isometry3d LocalPose(const Skeleton& skeleton, size_t joint, size_t frame,
                            const std::vector<size_t>& channel_starts);

// Forward kinematics: every joint's global pose in `frame`.
std::vector<Eigen::Isometry3d> GlobalPoses(const Skeleton& skeleton, size_t frame);

// The joints' global positions over all frames as a 3-D recording (labels = joint names).
MarkerRecording JointPositions(const Skeleton& skeleton);

}  // namespace mocap
