// Segments whose rigid motion is known (a BVH's joints): the paper's own setting. Before their
// hierarchy is recovered, two kinds of joint that are no articulation are set aside (method
// notes, 3): a root that is the hips' projection onto the floor, and joints that never move
// against their parent.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "libtopo/rigid_fit.h"

namespace topo {

struct KnownBody {
  std::string name;
  int parent = -1;                        // as the file says; not used to recover the topology
  std::vector<Eigen::Isometry3d> poses;   // global, one a frame
  std::vector<Eigen::Vector3d> points;    // points on the body in its frame (bone ends)
};

struct PreparedBodies {
  std::vector<RigidTrack> tracks;         // one per rigid segment
  std::vector<int> file_parent;           // the file's hierarchy over `tracks` (-1: root)
  std::vector<std::string> notes;         // what was set aside or merged, and why
};

// How far b moves against a over the recording: the largest rotation (rad) and origin shift of
// b's pose in a's frame away from the first frame's.
std::pair<double, double> RelativeMotionRange(const KnownBody& a, const KnownBody& b);

// A root whose only child's origin moves in the root's frame is a ground projection: left out,
// its child becomes a root. A body that never moves against its parent (rotation within
// `angle_tolerance` rad, origin within `length_tolerance` of the first frame's) joins the
// parent's segment, which keeps the top-most name.
PreparedBodies PrepareKnownMotion(const std::vector<KnownBody>& bodies, double angle_tolerance = 1e-4,
                                  double length_tolerance = 1e-3);

// Which pairs of known motion are exact joints: they turn against each other (rms beyond
// `angle_tolerance` rad) about a point fixed in both (FitJointCentre's rms within
// `length_tolerance`). Noise-free motion can hold such a joint between segments that are not
// jointed: CMU 01_01's thumb turns against its finger base about the point it turns about
// against the hand. No weight can tell those pairs from the true joint, so each is an
// alternative of the other (ExactJointAlternatives). Symmetric, false on the diagonal.
Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> ExactJoints(const std::vector<RigidTrack>& tracks,
                                                                double angle_tolerance = 1e-4,
                                                                double length_tolerance = 1e-3);

}  // namespace topo
