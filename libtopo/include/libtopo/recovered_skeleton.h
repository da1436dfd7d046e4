// A skeleton from recovered topology and joint centres: bone offsets that are constant by
// construction, and per-segment orientations over the recording.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "libtopo/joint_centre.h"
#include "libtopo/rigid_fit.h"
#include "libtopo/spanning_tree.h"

namespace topo {

struct RecoveredSkeleton {
  // Per segment, parents before children.
  std::vector<std::string> names;
  std::vector<int> parent;                  // -1 for the root
  std::vector<int> track;                   // index into the tracks given
  std::vector<Eigen::Vector3d> origin;      // the joint with its parent, in its own frame
  std::vector<Eigen::Vector3d> offset;      // that joint in the parent's frame, from its origin
  std::vector<JointCentre> joint;           // the fit behind it (unset for the root)
  // poses[s][t]: the segment's frame in the world; frames where it had none hold the nearest
  // fitted one before them in their trial.
  std::vector<std::vector<Eigen::Isometry3d>> poses;
  std::vector<size_t> filled_frames;        // per segment, how many were held
};

// Each edge's joint (nullopt where it cannot be fitted): LocateJoint (least squares, then refined
// by the pose noise where the tracks carry it), and a hinge whose axis the motion leaves free by
// LocateHingeJoint, level with its neighbouring joints in the tree as LocateJoint placed them
// (those that are not such hinges themselves).
std::vector<std::optional<JointCentre>> LocateJoints(const std::vector<RigidTrack>& tracks,
                                                     const std::vector<DirectedEdge>& edges,
                                                     const JointFitOptions& options = {});

// Requires edges that form a tree over the tracks, directed from `root`. Each joint is placed by
// LocateJoints; where it cannot be fitted, the child's origin is the joint. The tracks may hold several trials one
// after another (`trial_starts`: the frames where each after the first begins): each joint is
// fitted over all of them, and a gap is filled from its own trial only.
RecoveredSkeleton BuildSkeleton(const std::vector<RigidTrack>& tracks,
                                const std::vector<DirectedEdge>& edges, int root,
                                const JointFitOptions& options = {},
                                const std::vector<size_t>& trial_starts = {});

// Where every segment's joint is in the world in frame t, down the chain from the root: the
// root's at its pose's origin, each other one its parent's plus the parent's rotation of the
// constant offset. Rigid bones cannot follow noisy centres exactly; SummariseJointChain says how far
// this chain sits from the centre each segment's own markers put it at.
std::vector<Eigen::Vector3d> JointPositions(const RecoveredSkeleton& skeleton, size_t t);
// The same into `positions` (resized to the segments), for a loop over frames that reuses it.
void JointPositions(const RecoveredSkeleton& skeleton, size_t t, std::vector<Eigen::Vector3d>& positions);

// Per segment, over all frames (the chain computed once a frame): the mean chained joint
// position, and the rms distance between it and the centre as the parent's own rigid fit (the
// root's, for the root) carries it, over the frames that fit has: how far the skeleton's motion
// is from what the segments' markers alone say. `tracks`: those the skeleton was built from.
struct JointChainSummary {
  std::vector<Eigen::Vector3d> mean_position;
  std::vector<double> deviation_rms;
};
JointChainSummary SummariseJointChain(const RecoveredSkeleton& skeleton, const std::vector<RigidTrack>& tracks);

}  // namespace topo
