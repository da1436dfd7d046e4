// Measuring the session solve on virtual markers: a session of clips of one subject, markers put
// on them once (MakeVirtualSession), solved as a session and trial by trial, scored against the
// clips' own trees and joints. What `virtual-markers` runs with several clips.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mocap_io/skeleton.h"
#include "pipeline/segments_from_motion.h"
#include "pipeline/skeleton_solve.h"
#include "virtual_markers.h"

namespace app {

// The joints of a clip that stand still in a standing trial (its roots, hips or pelvis, legs and
// feet), and those of its arms, found by their names (Bandai, CMU and the humanoid's).
std::vector<std::string> LegJoints(const mocap::Skeleton& clip);
std::vector<std::string> ArmJoints(const mocap::Skeleton& clip);
// Knees and elbows: the joints whose error along the hinge axis is reported apart.
bool IsHinge(const std::string& joint);

using NamedEdgeSet = std::set<std::set<std::string>>;

struct TreeScore {
  size_t right = 0, total = 0;
  std::vector<std::string> missed, took;  // "a-b"
  // Of the tree's edges: wrong ones with no alternatives, neither undetermined nor rigid (silent
  // errors), and right ones that carry any of these (flagged).
  size_t silent = 0, flagged_right = 0;
  // Each tree edge's evidence: right or wrong, its turning over the noise's, its likeliest
  // alternative's bootstrap share (0: none): what the flags' thresholds are chosen from.
  struct Evidence {
    bool right;
    double turning_over_noise, best_share;
    bool undetermined, rigid;
    bool inside = false;  // inside a body of locked joints: neither right nor wrong, not counted
    double true_turning_over_noise = NAN;  // a right edge's own turning in the clip, over the noise's
    std::string edge;  // parent-child
    size_t alternatives = 0;  // listed, the bootstrap's and those through a still neighbour
  };
  std::vector<Evidence> evidence;
  bool Exact() const { return right == total && took.empty(); }
};
TreeScore ScoreTree(const topo::Topology& topology, const NamedEdgeSet& truth);
// The same, and how the solution's flags (alternatives, undetermined) fall on right and wrong edges.
// With `locked` (edges of `truth` the recording holds still), the truth as issue #12 counts it:
// each locked joint's segments folded into one body. A tree edge inside a body is then neither
// right nor wrong (no motion can say which of its members joins which), and one between two
// bodies is right where the folded truth joins them (once: a second edge between the same two
// bodies is wrong).
TreeScore ScoreSolution(const pipeline::SkeletonSolution& solution, const NamedEdgeSet& truth,
                        const NamedEdgeSet& locked = {},
                        const std::map<std::set<std::string>, double>& true_turning = {});

// The adjusted Rand index (Hubert & Arabie 1985) of two labellings of the same items: 1 when they
// group alike, about 0 for chance.
double AdjustedRandIndex(const std::vector<std::string>& a, const std::vector<std::string>& b);

// How the segments found from the motion compare with the true ones.
struct FoundSegmentsScore {
  double ari = 0.0;  // over every marker; one left out counts as a group of its own
  size_t found = 0, truth = 0, eigengap = 0, left_out = 0;
  // The true segments no found segment is named after (merged into a neighbour, or split), and
  // the oracle beside each: how far its joint turns over what noise alone turns it, in the
  // session solved with the true map (NaN where that tree lacks the joint).
  std::vector<std::pair<std::string, double>> unfound;
  // The found segments' weakest parting (pipeline::FoundSegments::weakest_parting), its z.
  double weakest_parting_z = std::numeric_limits<double>::quiet_NaN();
  // The oracle for what the markers can show at all: the true joint whose two segments' markers
  // the two-body test (pipeline::TestTwoBodies, the true map's groups) parts least clearly, and
  // its z. Below about 3, one rigid body's noise alone gives as much in one test of a few hundred.
  std::string weakest_joint;
  double weakest_joint_z = std::numeric_limits<double>::quiet_NaN();
};

struct SessionScore {
  std::optional<FoundSegmentsScore> segments;  // with the segments found from the motion
  TreeScore session;              // the session's tree
  std::vector<TreeScore> alone;   // each trial solved alone (empty unless asked)
  std::vector<TreeScore> alone_folded;  // the same against the truth with its locked joints folded
  // Per true joint (by child segment), one entry a used trial: the rms over the trial's frames of
  // the distance between the joint of its BVH (the session skeleton's forward kinematics) and the
  // clip's own joint, mm; and for hinges, the rms of that error's part along the hinge axis.
  std::map<std::string, std::vector<double>> joint_error_mm, hinge_axial_mm;
};

// Solves the trials (one set each, the names given) as a session and, when `alone`, each alone.
// With `find_segments`, the labels are first replaced by names shuffled with `shuffle_seed` (one
// shuffle for the session) and the segments found from the motion (pipeline::FindSegments); each
// found segment is named after the true segment most of its markers lie on, so that the tree and
// the joints are scored as with the true map (a segment found twice counts as wrong).
SessionScore ScoreSession(const std::vector<VirtualMarkerSet>& trials, const std::vector<std::string>& names,
                          const pipeline::SkeletonSolveOptions& options, bool alone,
                          const pipeline::SegmentFindingOptions* find_segments = nullptr,
                          std::uint64_t shuffle_seed = 0);

}  // namespace app
