#include "pipeline/skeleton_solve.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "libtopo/mutual_information.h"
#include "libtopo/order_statistics.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/skeleton_motion.h"
#include "libtopo/spanning_tree.h"
#include "libtopo/spm_fit.h"
#include "pipeline/rigid_bodies.h"

namespace pipeline {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Degrees(double radians) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", radians * 180.0 / M_PI);
  return text;
}

// The session's markers of one segment: one slot per map label that some used trial has, the
// used trials' frames one after another.
struct SessionSegment {
  std::string name;
  std::vector<std::string> labels;
  topo::SegmentPoints3d points;
};

// For each used trial and segment slot, the trial's point index (or none).
using SlotPoints = std::vector<std::vector<std::vector<std::optional<size_t>>>>;  // [trial][segment][slot]

// The frames of [begin, end) of a track, as a track of their own.
topo::RigidTrack SliceTrack(const topo::RigidTrack& track, size_t begin, size_t end) {
  // Field by field: copying the whole track first would copy every frame's pose to keep a few.
  topo::RigidTrack slice;
  slice.name = track.name;
  slice.model = track.model;
  slice.model_points = track.model_points;
  slice.rms = track.rms;
  // The outlying counts are the whole track's; its left-out samples, those in the slice.
  // (Sorted by frame: the slice's are one run of them.)
  for (auto it = std::lower_bound(track.left_out.begin(), track.left_out.end(), std::pair<size_t, size_t>{begin, 0});
       it != track.left_out.end() && it->first < end; ++it) {
    slice.left_out.emplace_back(it->first - begin, it->second);
  }
  slice.poses.assign(track.poses.begin() + begin, track.poses.begin() + end);
  if (!track.pose_covariance.empty()) {
    slice.pose_covariance.assign(track.pose_covariance.begin() + begin, track.pose_covariance.begin() + end);
  }
  return slice;
}

// The most frames any two tracks are posed together in.
size_t MostCommonFrames(const std::vector<topo::RigidTrack>& tracks) {
  size_t most = 0;
  for (size_t a = 0; a < tracks.size(); ++a) {
    for (size_t b = a + 1; b < tracks.size(); ++b) {
      size_t common = 0;
      for (size_t t = 0; t < tracks[a].poses.size(); ++t) common += tracks[a].poses[t] && tracks[b].poses[t];
      most = std::max(most, common);
    }
  }
  return most;
}

// The two coordinate axes along which the markers spread most, or those `view` names.
std::pair<int, int> ViewAxes(const std::vector<SessionSegment>& segments, View view) {
  if (view == View::kXy) return {0, 1};
  if (view == View::kXz) return {0, 2};
  if (view == View::kYz) return {1, 2};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& s : segments) {
    for (size_t t = 0; t < s.points.NumFrames(); ++t) {
      for (const auto& p : s.points.Frame(t)) {
        if (!p) continue;
        lo = lo.cwiseMin(*p);
        hi = hi.cwiseMax(*p);
      }
    }
  }
  Eigen::Index smallest = 0;
  (hi - lo).minCoeff(&smallest);
  return smallest == 0 ? std::pair{1, 2} : smallest == 1 ? std::pair{0, 2} : std::pair{0, 1};
}

// Rigid fits of every segment's session markers, in parallel.
std::vector<topo::RigidTrack> FitTracks(const std::vector<SessionSegment>& segments) {
  std::vector<topo::RigidTrack> tracks(segments.size());
#pragma omp parallel for schedule(dynamic)
  for (size_t s = 0; s < segments.size(); ++s) tracks[s] = topo::FitRigidTrack(segments[s].points);
  return tracks;
}

// A used trial whose figures are this many times the session's best trial's, and past the
// floor, is said not to belong. On the shared samples, trials of other subjects filed in one
// folder came to 7.5-10 times the best trial's median segment fit (PiG/; others/: Gait.c3d beside
// two trials of another subject, whose skeleton then carries its markers 180 times farther).
// The virtual-marker sessions (scripts/session-eval.sh, seeds 101-110, 1 and 3 mm, one
// placement each) had none flagged; with their segments found from the motion (a wrong map, at
// 3 mm) one trial's marker figure came to 5.8 times the best's, hence the larger ratio there.
// Held out (seeds 201-220, 1 and 3 mm, found segments): none of the 390 trials flagged. Both
// figures are medians over the trial's segments: one sample a kilometre off carried a trial's
// markers 10 m rms from the skeleton, and called it another subject's.
constexpr double kMisfitFitRatio = 4.0, kMisfitFitFloorMm = 5.0;
constexpr double kMisfitMarkerRatio = 10.0, kMisfitMarkerFloorMm = 20.0;

// Sets each used trial's misfit, in a session of two used trials or more.
void FlagMisfitTrials(SkeletonSolution& solution) {
  const TrialResult* best_fit = nullptr;
  const TrialResult* best_marker = nullptr;
  for (const TrialResult& t : solution.trials) {
    if (!t.rejected.empty()) continue;
    const double fit = t.MedianFitRmsMm(), marker = t.MedianMarkerRmsMm();
    if (std::isfinite(fit) && (!best_fit || fit < best_fit->MedianFitRmsMm())) best_fit = &t;
    if (std::isfinite(marker) && (!best_marker || marker < best_marker->MedianMarkerRmsMm())) best_marker = &t;
  }
  if (solution.UsedTrials() < 2 || !best_fit || !best_marker) return;
  const auto mm = [](double v) { return std::to_string(static_cast<long>(std::lround(v))) + " mm"; };
  for (TrialResult& t : solution.trials) {
    if (!t.rejected.empty()) continue;
    const double fit = t.MedianFitRmsMm(), marker = t.MedianMarkerRmsMm();
    if (fit > kMisfitFitFloorMm && fit > kMisfitFitRatio * best_fit->MedianFitRmsMm()) {
      t.misfit = "its markers do not sit on its segments as in the session's other trials (the session's marker "
                 "models fit them " + mm(fit) + " rms, median over its segments, against " +
                 mm(best_fit->MedianFitRmsMm()) + " in " + best_fit->name +
                 "): is it the same subject, with the same marker placement?";
    } else if (marker > kMisfitMarkerFloorMm && marker > kMisfitMarkerRatio * best_marker->MedianMarkerRmsMm()) {
      t.misfit = "the session's skeleton carries its markers " + mm(marker) + " rms from where they were seen "
                 "(median over its segments), against " + mm(best_marker->MedianMarkerRmsMm()) + " in " +
                 best_marker->name + ": is it the same subject, with the same marker placement?";
    }
  }
}

// Each segment's rigid-fit residual, and its markers' distance from where the skeleton puts
// them, over frames [begin, end), of the samples its fit kept: one spike a kilometre off would
// make a trial's figures its own and call the trial another subject's.
void MeasureTrial(const SkeletonSolution& solution, const std::vector<SessionSegment>& segments,
                  TrialResult& trial) {
  const size_t n = solution.tracks.size();
  const size_t begin = trial.begin, end = trial.begin + trial.frames;
  std::vector<double> fit_sq(n, 0.0), skeleton_sq(n, 0.0), skeleton_max(n, 0.0);
  std::vector<size_t> count(n, 0);
  const topo::RecoveredSkeleton& skeleton = solution.skeleton;
  std::vector<Eigen::Vector3d> chain;
  for (size_t t = begin; t < end; ++t) {
    topo::JointPositions(skeleton, t, chain);
    for (size_t i = 0; i < skeleton.names.size(); ++i) {
      const size_t s = static_cast<size_t>(skeleton.track[i]);
      const topo::RigidTrack& track = solution.tracks[s];
      if (!track.poses[t]) continue;
      // The skeleton's frame of the segment: its rotation, its joint where the chain puts it.
      Eigen::Isometry3d placed = skeleton.poses[i][t];
      placed.translation() = chain[i] - placed.linear() * skeleton.origin[i];
      const auto seen = segments[s].points.Frame(t);
      for (size_t k = 0; k < seen.size() && k < track.model_points.size(); ++k) {
        if (!seen[k] || track.LeftOut(t, k)) continue;
        const double fit = (*track.poses[t] * track.model_points[k] - *seen[k]).norm();
        fit_sq[s] += fit * fit;
        const double d = (placed * track.model_points[k] - *seen[k]).norm();
        skeleton_sq[s] += d * d;
        skeleton_max[s] = std::max(skeleton_max[s], d);
        ++count[s];
      }
    }
  }
  trial.fit_rms_mm.assign(n, kNaN);
  trial.marker_rms_mm.assign(n, kNaN);
  trial.marker_max_mm.assign(n, kNaN);
  for (size_t s = 0; s < n; ++s) {
    if (count[s] == 0) continue;
    trial.fit_rms_mm[s] = std::sqrt(fit_sq[s] / static_cast<double>(count[s]));
    trial.marker_rms_mm[s] = std::sqrt(skeleton_sq[s] / static_cast<double>(count[s]));
    trial.marker_max_mm[s] = skeleton_max[s];
  }
}

std::string RejectionReasons(const SkeletonSolution& solution) {
  std::string reasons;
  for (const auto& t : solution.trials) reasons += "; " + t.name + ": " + t.rejected;
  return reasons;
}

}  // namespace

const char* ToString(PoseModel model) {
  switch (model) {
    case PoseModel::kAuto: return "auto";
    case PoseModel::kRigid: return "rigid";
    case PoseModel::kSpm: return "spm";
  }
  return "?";
}

const char* ToString(EdgeWeights weights) {
  switch (weights) {
    case EdgeWeights::kDefault: return "default";
    case EdgeWeights::kJoint: return "joint";
    case EdgeWeights::kMi: return "mi";
  }
  return "?";
}

std::string SkeletonSolveOptions::Validate() const {
  if (model == PoseModel::kSpm && weights == EdgeWeights::kJoint) {
    return "the joint weight needs 3-D poses: use the rigid or auto model, or mi weights";
  }
  if (!(min_rotation >= 0.0)) return "min_rotation must be 0 or more";
  if (joint_fit.min_frames < 2) return "joint_fit.min_frames must be 2 or more";
  if (threads < 0) return "threads must be 0 or more";
  if (!(alternative_share > 0.0 && alternative_share <= 1.0)) return "alternative_share must be in (0, 1]";
  if (!(undetermined_sigmas >= 0.0)) return "undetermined_sigmas must be 0 or more";
  if (!(still_neighbour_gap >= 0.0)) return "still_neighbour_gap must be 0 or more";
  if (bootstrap.replicas < 0 || bootstrap.block < 1) return "bootstrap needs replicas >= 0 and blocks of a frame or more";
  return {};
}

double TrialResult::MarkerRmsMm() const {
  double sum_sq = 0.0;
  size_t counted = 0;
  for (const double rms : marker_rms_mm) {
    if (!std::isfinite(rms)) continue;
    sum_sq += rms * rms;
    ++counted;
  }
  return counted ? std::sqrt(sum_sq / static_cast<double>(counted)) : kNaN;
}

namespace {

double MedianOfFinite(const std::vector<double>& values) {
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  return topo::SelectUpperMedian(finite);
}

}  // namespace

double TrialResult::MedianFitRmsMm() const { return MedianOfFinite(fit_rms_mm); }
double TrialResult::MedianMarkerRmsMm() const { return MedianOfFinite(marker_rms_mm); }

size_t SkeletonSolution::UsedTrials() const {
  return static_cast<size_t>(std::count_if(trials.begin(), trials.end(), [](const auto& t) { return t.rejected.empty(); }));
}

mocap::Skeleton SkeletonSolution::TrialBvh(size_t trial) const {
  const TrialResult& t = trials.at(trial);
  const double frame_time = t.rate > 0 ? 1.0 / t.rate : 1.0 / 30.0;
  return ToBvhSkeleton(skeleton, frame_time, t.begin, t.begin + t.frames);
}

namespace {

using Kind = SolveError::Kind;

// Each trial's markers matched to the map by label (a TrialResult each, with what leaves a trial
// out before any fit: no label of the map, too few frames).
std::vector<mocap::ResolvedSegments> MatchTrials(const std::vector<Trial>& trials, const mocap::SegmentMap& map,
                                                 size_t min_frames, SkeletonSolution& solution) {
  std::vector<mocap::ResolvedSegments> resolved;
  std::set<std::string> unknown_seen;
  for (const Trial& trial : trials) {
    if (trial.recording.dims != 3) {
      throw SolveError(Kind::kBadInput, trial.name + ": a skeleton needs 3-D labelled markers (C3D or TRC)");
    }
    TrialResult result;
    result.name = trial.name;
    result.source = trial.source;
    result.frames = trial.recording.NumFrames();
    result.rate = trial.recording.rate;
    resolved.push_back(mocap::ResolveSegments(map, trial.recording, 1));
    result.unknown_labels = resolved.back().unknown;
    for (const std::string& label : resolved.back().unknown) {
      if (unknown_seen.insert(label).second) solution.unknown_labels.push_back(label);
    }
    if (resolved.back().segments.empty()) {
      result.rejected = "none of its labels is in the segment map";
    } else if (result.frames < min_frames) {
      result.rejected = std::to_string(result.frames) + " frames is too little motion to tell the topology";
    }
    solution.trials.push_back(std::move(result));
  }
  return resolved;
}

// The session's segments: a slot for each map label that some trial has, so that one marker is
// one slot in every trial whatever the files' column order; segments of fewer than min_markers
// slots are dropped. Throws when fewer than 2 are left.
std::vector<SessionSegment> SessionSegments(const std::vector<Trial>& trials, const mocap::SegmentMap& map,
                                            const std::vector<mocap::ResolvedSegments>& resolved, size_t min_markers,
                                            SkeletonSolution& solution) {
  std::vector<SessionSegment> segments;
  for (const auto& entry : map.segments) {
    SessionSegment segment{entry.name, {}, {}};
    for (const std::string& label : entry.labels) {
      const bool some_trial_has = std::any_of(resolved.begin(), resolved.end(), [&](const auto& r) {
        return std::any_of(r.segments.begin(), r.segments.end(), [&](const auto& s) {
          return s.name == entry.name && std::find(s.labels.begin(), s.labels.end(), label) != s.labels.end();
        });
      });
      if (some_trial_has) segment.labels.push_back(label);
    }
    if (segment.labels.size() >= min_markers) {
      segments.push_back(std::move(segment));
    } else {
      solution.dropped_segments.push_back(
          {entry.name, "fewer than " + std::to_string(min_markers) + " of its markers (the trials have " +
                           std::to_string(segment.labels.size()) + ")"});
    }
  }
  if (segments.size() >= 2) return segments;
  std::string sample;
  for (size_t i = 0; i < solution.unknown_labels.size() && i < 8; ++i) sample += (i ? ", " : "") + solution.unknown_labels[i];
  if (solution.unknown_labels.size() > 8) sample += ", ...";
  const std::string what = trials.size() == 1 ? trials[0].name : "the session's trials";
  throw SolveError(Kind::kMapDoesNotFit, what + ": a skeleton needs at least 2 segments with " +
                                             std::to_string(min_markers) + " of their markers, found " +
                                             std::to_string(segments.size()) +
                                             "; the segment map names markers the file does not have" +
                                             (sample.empty() ? "" : " (its labels: " + sample + ")"));
}

// Segments posed in fewer than min_frames of the used trials' frames left out, since no joint of
// theirs can be fitted (a segment whose markers are never seen would otherwise join the tree on
// no evidence): from `segments`, the solution's tracks and `names`. Throws when fewer than 2 are
// left.
void DropUnposedSegments(size_t min_frames, std::vector<SessionSegment>& segments, std::vector<std::string>& names,
                         SkeletonSolution& solution) {
  size_t kept = 0;
  for (size_t s = 0; s < segments.size(); ++s) {
    const auto& poses = solution.tracks[s].poses;
    const auto posed = static_cast<size_t>(std::count_if(poses.begin(), poses.end(), [](const auto& p) { return p.has_value(); }));
    if (posed < min_frames) {
      const size_t outlying = solution.tracks[s].outlying_frames;
      solution.dropped_segments.push_back(
          {names[s], "posed in " + std::to_string(posed) + " of the " + std::to_string(poses.size()) +
                         " frames (where 3 of its markers are seen together, not all on one line, or 2 for its "
                         "axis alone" +
                         (outlying > 0 ? "; in " + std::to_string(outlying) + " more its markers fit no one pose"
                                       : "") +
                         "), fewer than the " + std::to_string(min_frames) + " a joint needs"});
      continue;
    }
    if (kept != s) {
      segments[kept] = std::move(segments[s]);
      solution.tracks[kept] = std::move(solution.tracks[s]);
      names[kept] = std::move(names[s]);
    }
    ++kept;
  }
  segments.resize(kept), solution.tracks.resize(kept), names.resize(kept);
  if (segments.size() < 2) {
    throw SolveError(Kind::kTooLittleMotion, "too little motion to tell the topology: " +
                                                 std::to_string(segments.size()) + " segment" +
                                                 (segments.size() == 1 ? " is" : "s are") + " posed in " +
                                                 std::to_string(min_frames) + " frames or more, and 2 are needed");
  }
}

// The used trials' frames one after another into the segments' slots; sets each used trial's begin.
void GatherFrames(const std::vector<Trial>& trials, const std::vector<mocap::ResolvedSegments>& resolved,
                  std::vector<SessionSegment>& segments, SkeletonSolution& solution) {
  size_t total = 0;
  for (const TrialResult& result : solution.trials) {
    if (result.rejected.empty()) total += result.frames;
  }
  for (auto& s : segments) {
    s.points = topo::SegmentPoints3d(s.name, s.labels.size());
    s.points.Reserve(total);
  }
  total = 0;
  for (size_t i = 0; i < trials.size(); ++i) {
    TrialResult& result = solution.trials[i];
    if (!result.rejected.empty()) continue;
    result.begin = total;
    total += result.frames;
    const mocap::MarkerRecording& rec = trials[i].recording;
    for (auto& segment : segments) {
      std::vector<std::optional<size_t>> slot_point(segment.labels.size());
      for (const auto& found : resolved[i].segments) {
        if (found.name != segment.name) continue;
        for (size_t k = 0; k < found.labels.size(); ++k) {
          const auto slot = std::find(segment.labels.begin(), segment.labels.end(), found.labels[k]);
          if (slot != segment.labels.end()) slot_point[slot - segment.labels.begin()] = found.points[k];
        }
      }
      for (size_t t = 0; t < rec.NumFrames(); ++t) {
        const auto frame = segment.points.AddFrame();
        for (size_t k = 0; k < slot_point.size(); ++k) {
          if (slot_point[k] && rec.Present(t, *slot_point[k])) {
            const size_t p = *slot_point[k];
            frame[k] = Eigen::Vector3d(rec.At(t, p, 0), rec.At(t, p, 1), rec.At(t, p, 2));
          }
        }
      }
    }
  }
}

// Each trial on its own: one whose gaps leave no pair posed together, or in which nothing turns,
// shows no joint and is left out. Whether any was.
bool RejectTrialsWithoutMotion(SkeletonSolution& solution, size_t min_frames, double min_rotation) {
  bool left_out = false;
  for (TrialResult& result : solution.trials) {
    if (!result.rejected.empty()) continue;
    // A trial that is the whole recording needs no copy of it.
    const bool whole = result.begin == 0 && result.frames == solution.tracks.front().poses.size();
    std::vector<topo::RigidTrack> slice;
    for (size_t s = 0; s < solution.tracks.size() && !whole; ++s) {
      slice.push_back(SliceTrack(solution.tracks[s], result.begin, result.begin + result.frames));
    }
    const std::vector<topo::RigidTrack>& trial = whole ? solution.tracks : slice;
    const size_t common = MostCommonFrames(trial);
    if (common < min_frames) {
      result.rejected = "too little motion to tell the topology: no two segments are posed together in more than " +
                        std::to_string(common) + " of its " + std::to_string(result.frames) + " frames, and " +
                        std::to_string(min_frames) +
                        " are needed (a segment is posed in a frame where 3 of its markers are present, or 2 for "
                        "its axis alone)";
    } else if (const double turning = topo::RelativeRotationRms(trial, min_frames).maxCoeff(); turning < min_rotation) {
      result.rejected = "too little motion to tell the topology: no two segments turn against each other by more "
                        "than " + Degrees(turning) + " degrees rms (a static or too short recording; at least " +
                        Degrees(min_rotation) + " is needed)";
    }
    left_out |= !result.rejected.empty();
  }
  return left_out;
}

// Still in a session is still in each of its trials, and over all of them from one first frame:
// one trial that moves a pair shows it is not one body, however many others hold it still (their
// frames would dilute the pooled figure), and so do trials that each hold it still in another pose.
std::vector<std::vector<int>> RigidGroupsOfTrials(const SkeletonSolution& solution, const topo::RelativeStillness& pooled,
                                                  size_t min_frames, double sigmas) {
  std::vector<topo::RelativeStillness> recordings = {pooled};
  if (solution.UsedTrials() == 1) return topo::RigidGroups(recordings, sigmas);
  for (const TrialResult& result : solution.trials) {
    if (!result.rejected.empty()) continue;
    std::vector<topo::RigidTrack> slice;
    for (const auto& track : solution.tracks) slice.push_back(SliceTrack(track, result.begin, result.begin + result.frames));
    recordings.push_back(topo::MeasureStillness(slice, min_frames));
  }
  return topo::RigidGroups(recordings, sigmas);
}

void ThrowUnlessSomeTrialIsUsed(const std::vector<Trial>& trials, const SkeletonSolution& solution) {
  if (solution.UsedTrials() > 0) return;
  if (trials.size() == 1) throw SolveError(Kind::kTooLittleMotion, trials[0].name + ": " + solution.trials[0].rejected);
  throw SolveError(Kind::kTooLittleMotion, "no trial of the session can be used" + RejectionReasons(solution));
}

// Whether each edge's alternatives come from the joint weights' block bootstrap.
bool BootstrapsJointWeights(const SkeletonSolveOptions& options, const SkeletonSolution& solution) {
  return solution.weights == EdgeWeights::kJoint && options.model != PoseModel::kSpm && options.bootstrap.replicas > 0;
}

// The weights the tree is taken from: the joint weights, or the MI of 3-D or of SPM poses. With
// the joint weights' bootstrap, its replicas too, from the same robust fit of each pair (most of
// the time of either).
Eigen::MatrixXd EdgeWeightMatrix(const std::vector<SessionSegment>& segments, const std::vector<size_t>& starts,
                                 const SkeletonSolveOptions& options, SkeletonSolution& solution,
                                 std::vector<Eigen::MatrixXd>& replicas) {
  if (options.model != PoseModel::kSpm) {
    if (BootstrapsJointWeights(options, solution)) {
      topo::PairwiseJoints whole;
      replicas = topo::BootstrapJointWeights(solution.tracks, options.joint_fit, starts, options.bootstrap, &whole);
      return whole.weight;
    }
    if (solution.weights != EdgeWeights::kMi) return topo::JointWeights(solution.tracks, options.joint_fit).weight;
    solution.rigid_mi = options.rigid_mi;
    return topo::RigidMutualInformationMatrix(solution.tracks, options.rigid_mi);
  }
  const auto [u, v] = solution.view_axes;
  solution.spm_tracks.resize(segments.size());
#pragma omp parallel for schedule(dynamic)
  for (size_t s = 0; s < segments.size(); ++s) {
    topo::SegmentPoints2d plane{segments[s].name, {}};
    for (size_t t = 0; t < segments[s].points.NumFrames(); ++t) {
      const auto frame = segments[s].points.Frame(t);
      auto& projected = plane.frames.emplace_back();
      for (const auto& p : frame) {
        projected.push_back(p ? std::optional<Eigen::Vector2d>(Eigen::Vector2d((*p)[u], (*p)[v])) : std::nullopt);
      }
    }
    solution.spm_tracks[s] = topo::FitPoseTrack(plane, {.loss_scale = 2.0 * 5.0});
  }
  solution.rigid_mi = options.rigid_mi;
  topo::MutualInformationOptions mi;
  mi.entropy.method = options.rigid_mi.method;
  mi.entropy.sampled = options.rigid_mi.sampled;
  return topo::MutualInformationMatrix(solution.spm_tracks, mi);
}

// What the data cannot decide about each tree edge: how far its pair turns against how far noise
// alone would turn it, whether it joins one rigid group, and with the joint weights, its
// alternatives by the bootstrap `replicas` (EdgeWeightMatrix's) and through a still neighbour.
void FlagEdges(const std::vector<topo::UndirectedEdge>& tree, const std::vector<Eigen::MatrixXd>& replicas,
               const topo::RelativeStillness& stillness, const SkeletonSolveOptions& options,
               SkeletonSolution& solution) {
  std::vector<int> group_of(solution.tracks.size(), -1);
  for (size_t g = 0; g < solution.rigid_groups.size(); ++g) {
    for (const int s : solution.rigid_groups[g]) group_of[s] = static_cast<int>(g);
  }
  for (const auto& [i, j] : tree) {
    solution.turning.push_back(stillness.turning(i, j));
    solution.noise_turning.push_back(stillness.noise_turning(i, j));
    solution.undetermined.push_back(solution.turning.back() < options.undetermined_sigmas * solution.noise_turning.back());
    solution.rigid.push_back(group_of[i] >= 0 && group_of[i] == group_of[j]);
  }
  solution.alternatives.assign(tree.size(), {});
  if (BootstrapsJointWeights(options, solution)) {
    solution.alternatives = topo::EdgeAlternatives(solution.topology.mi, tree, replicas, options.alternative_share);
  }
  if (solution.weights == EdgeWeights::kJoint && options.model != PoseModel::kSpm && options.still_neighbour_gap > 0.0) {
    std::vector<bool> still(tree.size());
    for (size_t e = 0; e < tree.size(); ++e) still[e] = solution.undetermined[e] || solution.rigid[e];
    topo::AddStillNeighbourAlternatives(solution.topology.mi, tree, still, options.still_neighbour_gap,
                                        solution.alternatives);
  }
}

}  // namespace

SkeletonSolution SolveSkeleton(const std::vector<Trial>& trials, const mocap::SegmentMap& map,
                               const SkeletonSolveOptions& options) {
  if (const std::string fault = options.Validate(); !fault.empty()) throw SolveError(Kind::kBadInput, fault);
  if (trials.empty()) throw SolveError(Kind::kBadInput, "no trial to solve");
  if (options.threads > 0) omp_set_num_threads(options.threads);
  SkeletonSolution solution;
  solution.model = options.model;
  solution.weights = options.weights != EdgeWeights::kDefault ? options.weights
                     : options.model == PoseModel::kSpm      ? EdgeWeights::kMi
                                                             : EdgeWeights::kJoint;
  const size_t min_frames = options.joint_fit.min_frames;
  // A rigid 3-D pose needs 3 markers; the axis model (auto) and the SPM get by with 2.
  const size_t min_markers = options.model == PoseModel::kRigid ? 3 : 2;
  const std::vector<mocap::ResolvedSegments> resolved = MatchTrials(trials, map, min_frames, solution);
  std::vector<SessionSegment> segments = SessionSegments(trials, map, resolved, min_markers, solution);
  std::vector<std::string> names;
  for (const auto& s : segments) names.push_back(s.name);
  if (!options.root.empty() && std::find(names.begin(), names.end(), options.root) == names.end()) {
    throw SolveError(Kind::kBadInput, "root " + options.root + ": no such segment");
  }
  ThrowUnlessSomeTrialIsUsed(trials, solution);

  const auto step = [&](const std::string& what) {
    if (options.progress) options.progress(what);
  };
  GatherFrames(trials, resolved, segments, solution);
  step("fitting " + std::to_string(segments.size()) + " segments' rigid poses over " +
       std::to_string(segments.front().points.NumFrames()) + " frames");
  solution.tracks = FitTracks(segments);
  if (RejectTrialsWithoutMotion(solution, min_frames, options.min_rotation)) {
    ThrowUnlessSomeTrialIsUsed(trials, solution);
    // A trial left out takes no part in the marker models either.
    GatherFrames(trials, resolved, segments, solution);
    step("fitting the rigid poses again without the trials left out");
    solution.tracks = FitTracks(segments);
  }
  DropUnposedSegments(min_frames, segments, names, solution);
  std::optional<int> root;
  const std::string root_name = options.root.empty() ? "Pelvis" : options.root;
  if (const auto at = std::find(names.begin(), names.end(), root_name); at != names.end()) {
    root = static_cast<int>(at - names.begin());
  } else if (!options.root.empty()) {
    const auto dropped = std::find_if(solution.dropped_segments.begin(), solution.dropped_segments.end(),
                                      [&](const auto& d) { return d.name == options.root; });
    throw SolveError(Kind::kBadInput, "root " + options.root + " is left out: " + dropped->reason);
  }
  std::vector<size_t> starts;
  for (const auto& t : solution.trials) {
    if (t.rejected.empty()) starts.push_back(t.begin);
  }

  solution.view_axes = ViewAxes(segments, options.view);
  const size_t pairs = segments.size() * (segments.size() - 1) / 2;
  step("weighing " + std::to_string(pairs) + " pairs of segments (" + ToString(solution.weights) + " weights)");
  const topo::RelativeStillness stillness = topo::MeasureStillness(solution.tracks, min_frames);
  if (options.rigid_groups) solution.rigid_groups = RigidGroupsOfTrials(solution, stillness, min_frames, options.undetermined_sigmas);
  std::vector<Eigen::MatrixXd> replicas;
  solution.topology =
      topo::TreeFromWeights(names, EdgeWeightMatrix(segments, starts, options, solution, replicas), root,
                            options.join_rigid_groups ? solution.rigid_groups : std::vector<std::vector<int>>{});
  std::vector<topo::UndirectedEdge> tree;
  std::vector<topo::DirectedEdge> directed;
  for (const auto& e : solution.topology.edges) {
    tree.emplace_back(std::min(e.parent, e.child), std::max(e.parent, e.child));
    directed.push_back({e.parent, e.child});
  }
  solution.margins = topo::EdgeMargins(solution.topology.mi, tree);
  FlagEdges(tree, replicas, stillness, options, solution);
  step("locating the tree's " + std::to_string(tree.size()) + " joints");
  solution.skeleton =
      topo::BuildSkeleton(solution.tracks, directed, solution.topology.root, options.joint_fit, starts);
  if (options.fit_motion) {
    step("fitting the skeleton's motion to the markers, " + std::to_string(solution.skeleton.poses.front().size()) +
         " frames");
    std::vector<topo::SegmentPoints3d> markers;
    // Lent to the motion fit and taken back: a copy of every marker would be a fifth of the
    // solve's peak memory over 100 000 frames.
    for (auto& s : segments) markers.push_back(std::move(s.points));
    // A rigid group's joints show no motion: they hold one rotation rather than follow the noise.
    topo::SkeletonMotionOptions motion;
    std::vector<bool> rigid_child(solution.tracks.size(), false);  // by track: its edge to its parent is rigid
    for (size_t e = 0; e < solution.topology.edges.size(); ++e) rigid_child[solution.topology.edges[e].child] = solution.rigid[e];
    for (const int track : solution.skeleton.track) motion.locked.push_back(rigid_child[track]);
    topo::FitSkeletonMotion(solution.skeleton, solution.tracks, markers, motion);
    for (size_t s = 0; s < segments.size(); ++s) segments[s].points = std::move(markers[s]);
  }
  for (TrialResult& t : solution.trials) {
    if (t.rejected.empty()) MeasureTrial(solution, segments, t);
  }
  FlagMisfitTrials(solution);
  return solution;
}

}  // namespace pipeline
