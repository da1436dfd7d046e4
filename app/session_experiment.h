// Measuring the session solve on virtual markers: a session of clips of one subject, markers put
// on them once (MakeVirtualSession), solved as a session and trial by trial, scored against the
// clips' own trees and joints. What `virtual-markers` runs with several clips.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "mocap_io/skeleton.h"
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
  // Of the tree's edges: wrong ones with neither alternatives nor the undetermined flag (silent
  // errors), and right ones that carry either (flagged).
  size_t silent = 0, flagged_right = 0;
  // Each tree edge's evidence: right or wrong, its turning over the noise's, its likeliest
  // alternative's bootstrap share (0: none): what the flags' thresholds are chosen from.
  struct Evidence {
    bool right;
    double turning_over_noise, best_share;
  };
  std::vector<Evidence> evidence;
  bool Exact() const { return right == total && took.empty(); }
};
TreeScore ScoreTree(const topo::Topology& topology, const NamedEdgeSet& truth);
// The same, and how the solution's flags (alternatives, undetermined) fall on right and wrong edges.
TreeScore ScoreSolution(const pipeline::SkeletonSolution& solution, const NamedEdgeSet& truth);

struct SessionScore {
  TreeScore session;              // the session's tree
  std::vector<TreeScore> alone;   // each trial solved alone (empty unless asked)
  // Per true joint (by child segment), one entry a used trial: the rms over the trial's frames of
  // the distance between the joint of its BVH (the session skeleton's forward kinematics) and the
  // clip's own joint, mm; and for hinges, the rms of that error's part along the hinge axis.
  std::map<std::string, std::vector<double>> joint_error_mm, hinge_axial_mm;
};

// Solves the trials (one set each, the names given) as a session and, when `alone`, each alone.
SessionScore ScoreSession(const std::vector<VirtualMarkerSet>& trials, const std::vector<std::string>& names,
                          const pipeline::SkeletonSolveOptions& options, bool alone);

}  // namespace app
