// The main job as one library call: a subject's labelled marker recordings (one trial, or the
// trials of a session: one marker placement, several recordings) and a segment map in; the
// skeleton, the evidence behind it and each trial's motion on it out. No files, no command line:
// `skeleton`, `batch`, `virtual-markers` and the tests all call this.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "libtopo/edge_alternatives.h"
#include "libtopo/joint_centre.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/pose_track.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_fit.h"
#include "libtopo/rigid_groups.h"
#include "libtopo/topology.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"
#include "mocap_io/skeleton.h"

namespace pipeline {

// The poses the tree is found from. The joints and the motion always come from 3-D rigid fits.
enum class PoseModel {
  kAuto,   // 3-D rigid for segments of 3 or more markers, an axis without spin for those of 2
  kRigid,  // 3-D rigid only: segments of fewer than 3 markers are left out
  kSpm,    // the paper's 2-D scaled prismatic model of the markers projected on `view`
};
enum class EdgeWeights {
  kDefault,  // joint, or mi with PoseModel::kSpm
  kJoint,    // the joint-centre residual (topo::JointWeights)
  kMi,       // the paper's mutual information: of 3-D relative motion, or of SPM poses
};
// The projection plane of the SPM and of the figures: the plane of two coordinate axes, or
// (kAuto) of the two along which the markers spread most.
enum class View { kAuto, kXy, kXz, kYz };

const char* ToString(PoseModel model);    // "auto", "rigid", "spm"
const char* ToString(EdgeWeights weights);  // "default", "joint", "mi"

struct SkeletonSolveOptions {
  PoseModel model = PoseModel::kAuto;
  EdgeWeights weights = EdgeWeights::kDefault;
  // The root segment; empty: Pelvis where there is one, else the tree's centre.
  std::string root;
  View view = View::kAuto;
  // A trial in which no pair of segments turns more than this against each other (rms, radians)
  // is static: it shows no joint. T.trc, a held T-pose, turns at most 4.4 degrees; every shared
  // motion recording turns some pair far more.
  double min_rotation = 0.1;
  topo::JointFitOptions joint_fit;
  // With EdgeWeights::kMi: how the kernel sums run over the frames. Its method and sampled
  // references serve the SPM poses' 2-D MI as well.
  topo::RigidMutualInformationOptions rigid_mi;
  // What the data cannot decide, with the joint weights: each tree edge's alternatives are the
  // replacements that outweigh it in at least `alternative_share` of the bootstrap replicas of
  // the weights (replicas 0: none are looked for).
  topo::BootstrapOptions bootstrap;
  double alternative_share = 0.1;
  // A tree edge whose pair turns (rms, about its mean relative rotation) less than this many
  // times the turning the poses' predicted noise alone gives is undetermined: the data do not
  // show a joint there at all. Chosen on the virtual-marker sessions' trials alone (seeds 1-10, 4
  // markers, each trial's locked joints folded as issue #12 counts): the least value that keeps
  // the wrong edges left unflagged within 1 % of the edges at 1 mm and 2 % at 3 mm. 1.3 leaves
  // 1.1 % at 1 mm; 1.4 leaves 0.9 % and 1.7 %, and flags 11 % and 33 % of the right edges; 2
  // flags 21 % and 47 %. The locked joints' own pairs turn 0.92-1.17 times their noise (10th to
  // 95th percentile at 1 mm, 1.27 at the 95th at 3 mm): about 1 % of them exceed 1.4.
  double undetermined_sigmas = 1.4;
  // With the joint weights, each tree edge also lists the replacements through a still
  // neighbour (topo::AddStillNeighbourAlternatives: a tree edge beside it undetermined or rigid)
  // that weigh within this much of it. The block bootstrap cannot see these: where the chest and
  // a shoulder move as one within the noise, whether the neck joins one or the other is a
  // comparison of their noise floors at the neck, the same in every resampling. Chosen on the
  // virtual-marker sessions (seeds 1-10, 4 markers, trials alone as issue #12 counts them): 0.2
  // leaves 0.50 % of the edges wrong and unflagged at 1 mm, against 0.92 % without it, and flags
  // 12.4 % of the right edges, against 10.9 %; 0.3 flags 13.6 %, 0.5 16.6 % (the bar is
  // 15 %), any gap 22.4 %. 0 lists none.
  double still_neighbour_gap = 0.2;
  // Segments no pair of which moves against each other beyond the same multiple of the noise
  // (turning and shift, in every trial and over all of them: topo::RigidGroups) are one rigid body
  // in these trials: reported, the tree edges between them marked `rigid`, and (with fit_motion)
  // their joints held at one rotation each in the BVH.
  bool rigid_groups = true;
  // Whether the tree joins each rigid group within itself first, so that its members do not
  // compete for the edges between bodies. Off: measured on the held-out virtual-marker sessions
  // (scripts/session-eval.sh, seeds 101-110, 1 mm) it made 33 of 40 session trees exact against
  // 35 without, and 72 of 190 trials alone against 78 (their unflagged wrong edges 27 of 3560
  // against 33): a group's members are still within the noise, yet the weights (their levers,
  // their noise) tell the true edges among them more often than not.
  bool join_rigid_groups = false;
  // Each frame's motion fitted to all the markers at once (topo::FitSkeletonMotion), rather than
  // each segment turned by its own fit and placed by the chain of joints above it.
  bool fit_motion = true;
  // OpenMP threads for this solve, set for the calling thread (0: leave OpenMP's setting).
  int threads = 0;
  // Called on the calling thread as each step of the solve begins, with what it does (the pose
  // fits, the pairs' weights, the joints, the motion): over 100 000 frames each takes seconds.
  std::function<void(const std::string& step)> progress;
  // Empty when the options can be used, else what is wrong with them.
  std::string Validate() const;
};

// One trial: a name for its outputs, its markers (millimetres, 3-D), and where they were read
// from (a file's path, for the report: two files of one stem get names made unique; may be empty).
struct Trial {
  std::string name;
  mocap::MarkerRecording recording;
  std::string source;
};

// What became of one trial given to SolveSkeleton.
struct TrialResult {
  std::string name;
  std::string source;  // the Trial's
  size_t frames = 0;   // the trial's own
  double rate = 0.0;   // frames a second, as the recording states (0: unstated)
  // Empty when the trial was used; else why it was left out (too short, static, no markers of
  // the map), and the session is solved from the others.
  std::string rejected;
  std::vector<std::string> unknown_labels;  // its labels in no segment of the map
  size_t begin = 0;    // where its frames start in the solution's tracks (used trials only)
  // Per segment, in the solution's track order: the rms marker residual of the segment's rigid
  // fit over this trial's frames, and the rms and largest distance between the segment's
  // markers and where the session's skeleton (shared bones, this trial's motion) puts them. NaN
  // where the segment has no marker in this trial.
  std::vector<double> fit_rms_mm, marker_rms_mm, marker_max_mm;
  // The whole trial's figures: the segments' marker_rms_mm combined (rms), and the median of
  // their fit_rms_mm; NaN with no segment measured.
  double MarkerRmsMm() const;
  double MedianFitRmsMm() const;
  double MedianMarkerRmsMm() const;  // the median of marker_rms_mm
  // Empty, or why this trial seems not to belong with the session's others: its markers sit on
  // its segments, or the session's skeleton carries them, far worse than in the session's best
  // trial (another subject, or another marker placement, in the session's folder).
  std::string misfit;
};

// The solve's outcome. Tracks and the skeleton hold the used trials' frames one after another.
struct SkeletonSolution {
  std::vector<topo::RigidTrack> tracks;     // one per segment, 3-D rigid (or axis) fits
  std::vector<topo::PoseTrack> spm_tracks;  // with PoseModel::kSpm: the poses the tree came from
  PoseModel model = PoseModel::kAuto;
  EdgeWeights weights = EdgeWeights::kJoint;  // as used (never kDefault)
  // With kMi: how its kernel sums ran (SkeletonSolveOptions::rigid_mi).
  std::optional<topo::RigidMutualInformationOptions> rigid_mi;
  topo::Topology topology;                  // the tree; `topology.mi` holds the weight matrix
  std::vector<double> margins;              // per tree edge: its weight's margin over the best replacement
  // Per tree edge (in topology.edges' order): the replacements the data cannot tell from it; how
  // far the pair turns against each other (rms, radians) and how far noise alone would turn it;
  // whether that leaves the edge undetermined.
  std::vector<std::vector<topo::EdgeAlternative>> alternatives;
  std::vector<double> turning, noise_turning;
  std::vector<bool> undetermined;
  // The segments (indices into tracks) that do not move against each other beyond the noise in
  // the used trials, and per tree edge whether it joins two of one such group: a joint the data
  // do not show, whose place and motion are the fit's guess.
  std::vector<std::vector<int>> rigid_groups;
  std::vector<bool> rigid;
  topo::RecoveredSkeleton skeleton;         // joints fitted over every used trial
  std::vector<TrialResult> trials;          // every trial given, in order
  // Segments of the map left out of the skeleton, and why: too few of their markers in every
  // trial, or posed (3 markers seen together) in too few frames for a joint to be fitted.
  struct DroppedSegment {
    std::string name, reason;
  };
  std::vector<DroppedSegment> dropped_segments;
  std::vector<std::string> unknown_labels;    // labels of the trials that no segment names
  std::pair<int, int> view_axes{0, 1};        // the projection plane's coordinate axes

  // The session's skeleton with trial `trial`'s motion (a used trial).
  mocap::Skeleton TrialBvh(size_t trial) const;
  size_t UsedTrials() const;
};

// Why a solve could not be done: the input cannot be used as given (kBadInput: options, a root
// that names no segment, 2-D points), the map fits too few of the trials' markers (kMapDoesNotFit:
// the message lists the labels they have), or no trial has the motion to tell a topology
// (kTooLittleMotion: too short, static, gaps). The message says which and why.
class SolveError : public std::runtime_error {
 public:
  enum class Kind { kBadInput, kMapDoesNotFit, kTooLittleMotion };
  SolveError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// Fits each segment's poses in every trial (one marker model a segment for the whole session:
// the markers stay put), pools each pair's evidence over every frame in which both are posed
// (nothing is differenced across the boundary of two trials), takes the tree from the pooled
// weights, fits each joint over all trials and puts every trial's motion on that one skeleton.
// A trial that is too short or static is left out (TrialResult::rejected); throws SolveError
// when none is left, or the options, map or root cannot be used.
SkeletonSolution SolveSkeleton(const std::vector<Trial>& trials, const mocap::SegmentMap& map,
                               const SkeletonSolveOptions& options = {});

}  // namespace pipeline
