#include "virtual_markers.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include "libtopo/joint_centre.h"
#include "libtopo/known_motion.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_groups.h"
#include "pipeline/rigid_bodies.h"

namespace app {

VirtualMarkerSet MakeVirtualMarkers(const mocap::Skeleton& clip, const VirtualMarkerOptions& options,
                                    std::uint64_t seed) {
  const topo::PreparedBodies bodies = topo::PrepareKnownMotion(pipeline::KnownBodies(clip));
  VirtualMarkerSet set;
  // Units: as given, or from the hips' height above the lowest joint in the first frame.
  double lowest = INFINITY, hips = 0.0;
  for (const auto& t : bodies.tracks) lowest = std::min(lowest, t.poses[0]->translation().y());
  for (size_t s = 0; s < bodies.tracks.size(); ++s) {
    if (bodies.file_parent[s] < 0) hips = bodies.tracks[s].poses[0]->translation().y();
  }
  set.mm_per_unit = options.mm_per_unit > 0 ? options.mm_per_unit
                    : hips > lowest          ? options.hip_height_mm / (hips - lowest)
                                             : 1.0;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<std::vector<Eigen::Vector3d>> local(bodies.tracks.size());  // markers, in mm
  for (size_t s = 0; s < bodies.tracks.size(); ++s) {
    const auto& track = bodies.tracks[s];
    // The bone: from the joint to its farthest point.
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
    for (const auto& p : track.model_points) {
      if (p.norm() > tip.norm()) tip = p;
    }
    tip *= set.mm_per_unit;
    mocap::SegmentMap::Segment segment{track.name, {}};
    for (int k = 0; k < options.markers_per_segment; ++k) {
      Eigen::Vector3d side(gauss(rng), gauss(rng), gauss(rng));
      if (tip.norm() > 1e-9) side -= side.dot(tip.normalized()) * tip.normalized();
      const double offset = options.min_offset_mm + unit(rng) * (options.max_offset_mm - options.min_offset_mm);
      local[s].push_back((0.15 + 0.7 * unit(rng)) * tip + offset * side.normalized());
      segment.labels.push_back(track.name + "_M" + std::to_string(k + 1));
      set.recording.labels.push_back(segment.labels.back());
    }
    set.map.segments.push_back(std::move(segment));
    if (bodies.file_parent[s] >= 0) {
      set.truth.insert({bodies.tracks[bodies.file_parent[s]].name, track.name});
      // A body's frame has its origin at its joint with its parent.
      auto& joint = set.true_joints[track.name];
      joint.parent = bodies.tracks[bodies.file_parent[s]].name;
      for (const auto& pose : track.poses) joint.place.push_back(pose->translation() * set.mm_per_unit);
    }
  }
  set.recording.dims = 3;
  set.recording.rate = clip.frame_time > 0 ? 1.0 / clip.frame_time : 0.0;
  set.recording.ResizeMissing(clip.num_frames);
  for (size_t t = 0; t < clip.num_frames; ++t) {
    size_t column = 0;
    for (size_t s = 0; s < bodies.tracks.size(); ++s) {
      Eigen::Isometry3d pose = *bodies.tracks[s].poses[t];
      pose.translation() *= set.mm_per_unit;
      for (const Eigen::Vector3d& m : local[s]) {
        const Eigen::Vector3d p = pose * m;
        const bool drop = unit(rng) < options.missing;
        for (int axis = 0; axis < 3; ++axis) {
          const double noisy = p[axis] + options.noise_mm * gauss(rng);
          if (!drop) set.recording.Set(t, column, axis, noisy);
        }
        ++column;
      }
    }
  }
  return set;
}

namespace {

// The edges of `truth` whose two joints never move against each other in the clip, with the
// tolerances topo::PrepareKnownMotion merges a locked joint by (its defaults), and how far each
// turns: topo::MeasureStillness's turning of their noise-free motion.
void TrueMotion(const mocap::Skeleton& clip, VirtualMarkerSet& set) {
  const std::vector<topo::KnownBody> bodies = pipeline::KnownBodies(clip);
  std::map<std::string, const topo::KnownBody*> by_name;
  for (const auto& b : bodies) by_name[b.name] = &b;
  for (const auto& edge : set.truth) {
    const auto a = by_name.find(*edge.begin()), b = by_name.find(*edge.rbegin());
    if (a == by_name.end() || b == by_name.end() || a->second->poses.empty()) continue;
    const auto [angle_range, shift_range] = topo::RelativeMotionRange(*a->second, *b->second);
    if (angle_range <= 1e-4 && shift_range <= 1e-3) set.locked.insert(edge);
    std::vector<topo::RigidTrack> pair(2);
    for (const Eigen::Isometry3d& pose : a->second->poses) pair[0].poses.emplace_back(pose);
    for (const Eigen::Isometry3d& pose : b->second->poses) pair[1].poses.emplace_back(pose);
    set.true_turning[edge] = topo::MeasureStillness(pair, 1).turning(0, 1);
  }
}

}  // namespace

std::vector<VirtualMarkerSet> MakeVirtualSession(const std::vector<mocap::Skeleton>& clips,
                                                 const VirtualMarkerOptions& options, std::uint64_t seed) {
  if (clips.empty()) return {};
  mocap::Skeleton whole = clips.front();
  for (size_t c = 1; c < clips.size(); ++c) {
    const mocap::Skeleton& clip = clips[c];
    bool same = clip.joints.size() == whole.joints.size() && clip.NumChannels() == whole.NumChannels();
    for (size_t j = 0; same && j < clip.joints.size(); ++j) {
      same = clip.joints[j].name == whole.joints[j].name && clip.joints[j].parent == whole.joints[j].parent;
    }
    if (!same) throw std::invalid_argument("a session's clips must share one hierarchy");
    whole.motion.insert(whole.motion.end(), clip.motion.begin(), clip.motion.end());
    whole.num_frames += clip.num_frames;
  }
  const VirtualMarkerSet all = MakeVirtualMarkers(whole, options, seed);
  std::vector<VirtualMarkerSet> trials;
  size_t begin = 0;
  for (const mocap::Skeleton& clip : clips) {
    VirtualMarkerSet trial;
    trial.map = all.map;
    trial.truth = all.truth;
    TrueMotion(clip, trial);
    trial.mm_per_unit = all.mm_per_unit;
    trial.recording = all.recording;
    trial.recording.rate = clip.frame_time > 0 ? 1.0 / clip.frame_time : 0.0;
    trial.recording.KeepFrames(begin, clip.num_frames);
    for (const auto& [child, joint] : all.true_joints) {
      trial.true_joints[child] = {joint.parent, std::vector<Eigen::Vector3d>(joint.place.begin() + begin,
                                                                             joint.place.begin() + begin + clip.num_frames)};
    }
    begin += clip.num_frames;
    trials.push_back(std::move(trial));
  }
  return trials;
}

mocap::Skeleton HoldJoints(const mocap::Skeleton& clip, const std::vector<std::string>& joints) {
  mocap::Skeleton held = clip;
  size_t column = 0;
  std::vector<size_t> columns;
  for (const auto& joint : clip.joints) {
    const bool hold = std::find(joints.begin(), joints.end(), joint.name) != joints.end();
    for (size_t c = 0; c < joint.channels.size(); ++c, ++column) {
      if (hold) columns.push_back(column);
    }
  }
  const size_t width = clip.NumChannels();
  for (size_t t = 1; t < clip.num_frames; ++t) {
    for (const size_t c : columns) held.motion[t * width + c] = clip.motion[c];
  }
  return held;
}

std::map<std::string, double> JointCentreErrors(const VirtualMarkerSet& set,
                                                const std::vector<topo::RigidTrack>& tracks) {
  std::map<std::string, int> index_of;
  for (size_t i = 0; i < tracks.size(); ++i) index_of[tracks[i].name] = static_cast<int>(i);
  // The true tree's joints, placed as topo::BuildSkeleton places a tree's.
  std::vector<topo::DirectedEdge> edges;
  std::vector<std::string> children;
  for (const auto& [child, joint] : set.true_joints) {
    if (!index_of.count(child) || !index_of.count(joint.parent)) continue;
    edges.push_back({index_of[joint.parent], index_of[child]});
    children.push_back(child);
  }
  const std::vector<std::optional<topo::JointCentre>> centres = topo::LocateJoints(tracks, edges);
  std::map<std::string, double> errors;
  for (size_t e = 0; e < edges.size(); ++e) {
    const std::optional<topo::JointCentre>& centre = centres[e];
    if (!centre) continue;
    const topo::RigidTrack& a = tracks[edges[e].parent];
    const topo::RigidTrack& b = tracks[edges[e].child];
    const VirtualMarkerSet::Joint& joint = set.true_joints.at(children[e]);
    const std::vector<Eigen::Vector3d>& truth = joint.place;
    double sum_sq = 0.0;
    size_t frames = 0;
    for (size_t t = 0; t < truth.size() && t < a.poses.size() && t < b.poses.size(); ++t) {
      if (!a.poses[t] || !b.poses[t]) continue;
      const Eigen::Vector3d fitted = 0.5 * (*a.poses[t] * centre->in_a + *b.poses[t] * centre->in_b);
      sum_sq += (fitted - truth[t]).squaredNorm();
      ++frames;
    }
    if (frames > 0) errors[children[e]] = std::sqrt(sum_sq / static_cast<double>(frames));
  }
  return errors;
}

}  // namespace app
