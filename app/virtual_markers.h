// Virtual markers on a BVH clip's bones: recordings whose true tree is known, for measuring the
// main job on real motion.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "libtopo/rigid_fit.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"
#include "mocap_io/skeleton.h"

namespace app {

struct VirtualMarkerOptions {
  int markers_per_segment = 4;
  double noise_mm = 1.0;          // Gaussian, each coordinate
  double missing = 0.03;          // fraction of samples dropped at random
  double min_offset_mm = 30.0;    // how far from the bone a marker sits
  double max_offset_mm = 60.0;
  // The clip's hips stand this high above its lowest joint in the first frame: what sets the
  // clip's unknown units in millimetres.
  double hip_height_mm = 900.0;
  double mm_per_unit = 0.0;  // > 0: the clip's scale as given, instead of from the hips' height
};

struct VirtualMarkerSet {
  mocap::MarkerRecording recording;  // millimetres
  mocap::SegmentMap map;             // segment -> its markers
  std::set<std::set<std::string>> truth;  // the clip's own tree, as undirected edges
  // Of `truth`, the joints this recording holds still (a session trial's standing legs): its two
  // segments are one rigid body there, which no motion can part (issue #12 counts them so).
  std::set<std::set<std::string>> locked;
  // Of `truth`, how far each joint turns in this recording's own motion: the rms angle of its
  // relative rotation about their mean (rad), the oracle for what noisy markers can show of it.
  std::map<std::set<std::string>, double> true_turning;
  // Each segment but the root, by name: its parent and where their joint is in each frame, mm.
  struct Joint {
    std::string parent;
    std::vector<Eigen::Vector3d> place;
  };
  std::map<std::string, Joint> true_joints;
  double mm_per_unit = 1.0;
};

// One segment per rigid body of the clip (ground root left out, locked joints merged), with
// markers at random places along and beside its bone. Deterministic for a seed.
VirtualMarkerSet MakeVirtualMarkers(const mocap::Skeleton& clip, const VirtualMarkerOptions& options,
                                    std::uint64_t seed);

// A session of trials on one body: the clips (one subject, the same hierarchy and offsets) are
// taken as one recording for the segments (a joint is merged only where it is locked in every
// clip) and the marker placement, then split again: one set a clip, the same markers on each,
// the noise of each drawn apart; each set has its clip's own locked joints and true turning.
// Throws std::invalid_argument for clips of different hierarchies.
std::vector<VirtualMarkerSet> MakeVirtualSession(const std::vector<mocap::Skeleton>& clips,
                                                 const VirtualMarkerOptions& options, std::uint64_t seed);

// The clip with the named joints held at their first frame's channels (a root's position too):
// a standing variant of a clip holds the hips and legs, an arms-hanging one the arms.
mocap::Skeleton HoldJoints(const mocap::Skeleton& clip, const std::vector<std::string>& joints);

// How far the joint centres fitted from the markers (topo::LocateJoints over the true tree, as
// skeleton places a tree's) are from the true joints: for each true edge, by its child segment's
// name, the rms over the frames both segments were posed of the distance between the fitted
// centre (the mean of its places in the two segments) and the true joint, mm.
std::map<std::string, double> JointCentreErrors(const VirtualMarkerSet& set,
                                                const std::vector<topo::RigidTrack>& tracks);

}  // namespace app
