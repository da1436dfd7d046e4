#include "libtopo/recovered_skeleton.h"

#include <cmath>
#include <optional>
#include <vector>

namespace topo {
namespace {

// Poses for every frame: gaps take the nearest fitted pose before them in their trial, a trial's
// leading ones its first (a trial with none at all keeps what came before). `starts`: the frames
// where a trial begins, ascending; nothing is carried from one trial into the next.
std::vector<Eigen::Isometry3d> FilledPoses(const RigidTrack& track, const std::vector<size_t>& starts,
                                           size_t& filled) {
  std::vector<Eigen::Isometry3d> poses(track.poses.size(), Eigen::Isometry3d::Identity());
  std::optional<Eigen::Isometry3d> last;
  filled = 0;
  size_t next_start = 0;  // index into starts
  for (size_t t = 0; t < track.poses.size(); ++t) {
    if (t == 0 || (next_start < starts.size() && starts[next_start] == t)) {
      while (next_start < starts.size() && starts[next_start] <= t) ++next_start;
      const size_t end = next_start < starts.size() ? starts[next_start] : track.poses.size();
      for (size_t u = t; u < end; ++u) {
        if (track.poses[u]) {
          last = track.poses[u];
          break;
        }
      }
    }
    if (track.poses[t]) {
      last = track.poses[t];
    } else {
      ++filled;
    }
    if (last) poses[t] = *last;
  }
  return poses;
}

}  // namespace

std::vector<std::optional<JointCentre>> LocateJoints(const std::vector<RigidTrack>& tracks,
                                                     const std::vector<DirectedEdge>& edges,
                                                     const JointFitOptions& options) {
  // Each on its own first, in parallel; then the hinges whose axis the motion leaves free, level
  // with their neighbours as the first pass placed them. A neighbour that is itself such a hinge
  // was placed along its own axis by the noise, and two hinges on parallel axes (a shoulder
  // swinging one way in a short walk, and its elbow) would each take the other's error: each
  // hinge is placed again from the other joints alone.
  std::vector<std::optional<JointCentre>> alone(edges.size());
#pragma omp parallel for schedule(dynamic)
  for (size_t i = 0; i < edges.size(); ++i) {
    alone[i] = LocateJoint(tracks[edges[i].parent], tracks[edges[i].child], options);
  }
  // Those of `tried` with the neighbours not `excluded`.
  const auto place_hinges = [&](const std::vector<bool>& tried, const std::vector<bool>& excluded) {
    std::vector<std::optional<JointCentre>> hinges(edges.size());
#pragma omp parallel for schedule(dynamic)
    for (size_t i = 0; i < edges.size(); ++i) {
      if (!alone[i] || !tried[i]) continue;
      NeighbourJoints neighbours;
      for (size_t j = 0; j < edges.size(); ++j) {
        if (!alone[j] || excluded[j]) continue;
        if (edges[j].child == edges[i].parent) neighbours.in_a.push_back(alone[j]->in_b);
        if (edges[j].parent == edges[i].child) neighbours.in_b.push_back(alone[j]->in_a);
      }
      hinges[i] = LocateHingeJoint(tracks[edges[i].parent], tracks[edges[i].child], neighbours, options);
    }
    return hinges;
  };
  std::vector<bool> free_hinge(edges.size(), false);
  const std::vector<std::optional<JointCentre>> first = place_hinges(std::vector<bool>(edges.size(), true), free_hinge);
  for (size_t i = 0; i < edges.size(); ++i) free_hinge[i] = first[i].has_value();
  const std::vector<std::optional<JointCentre>> hinges = place_hinges(free_hinge, free_hinge);
  std::vector<std::optional<JointCentre>> joints(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) joints[i] = free_hinge[i] && hinges[i] ? hinges[i] : alone[i];
  return joints;
}

RecoveredSkeleton BuildSkeleton(const std::vector<RigidTrack>& tracks,
                                const std::vector<DirectedEdge>& edges, int root,
                                const JointFitOptions& options, const std::vector<size_t>& trial_starts) {
  RecoveredSkeleton s;
  std::vector<int> index_of(tracks.size(), -1);
  const auto add = [&](int track, int parent) {
    index_of[track] = static_cast<int>(s.names.size());
    s.names.push_back(tracks[track].name);
    s.parent.push_back(parent);
    s.track.push_back(track);
    s.origin.push_back(Eigen::Vector3d::Zero());
    s.offset.push_back(Eigen::Vector3d::Zero());
    s.joint.emplace_back();
    size_t filled = 0;
    s.poses.push_back(FilledPoses(tracks[track], trial_starts, filled));
    s.filled_frames.push_back(filled);
  };
  const std::vector<std::optional<JointCentre>> joints = LocateJoints(tracks, edges, options);
  add(root, -1);
  for (size_t i = 0; i < edges.size(); ++i) {  // breadth first: the parent is already in
    const DirectedEdge& e = edges[i];
    const int parent = index_of[e.parent];
    add(e.child, parent);
    const size_t c = s.names.size() - 1;
    if (const auto& joint = joints[i]) {
      s.joint[c] = *joint;
      s.origin[c] = joint->in_b;
      s.offset[c] = joint->in_a - s.origin[parent];
    } else {
      // No common frames to fit: the child's own origin, where the parent last saw it.
      s.offset[c] = (s.poses[parent][0].inverse() * s.poses[c][0]).translation() - s.origin[parent];
    }
  }
  return s;
}

void JointPositions(const RecoveredSkeleton& skeleton, size_t t, std::vector<Eigen::Vector3d>& positions) {
  positions.resize(skeleton.names.size());
  for (size_t s = 0; s < skeleton.names.size(); ++s) {
    const int parent = skeleton.parent[s];
    positions[s] = parent < 0 ? skeleton.poses[s][t] * skeleton.origin[s]
                              : positions[parent] + skeleton.poses[parent][t].linear() * skeleton.offset[s];
  }
}

std::vector<Eigen::Vector3d> JointPositions(const RecoveredSkeleton& skeleton, size_t t) {
  std::vector<Eigen::Vector3d> positions;
  JointPositions(skeleton, t, positions);
  return positions;
}

JointChainSummary SummariseJointChain(const RecoveredSkeleton& skeleton, const std::vector<RigidTrack>& tracks) {
  const size_t n = skeleton.names.size();
  const size_t frames = n > 0 ? skeleton.poses[0].size() : 0;
  JointChainSummary summary{std::vector<Eigen::Vector3d>(n, Eigen::Vector3d::Zero()), std::vector<double>(n, 0.0)};
  std::vector<size_t> counted(n, 0);
  std::vector<Eigen::Vector3d> chain;
  for (size_t t = 0; t < frames; ++t) {
    JointPositions(skeleton, t, chain);
    for (size_t s = 0; s < n; ++s) {
      summary.mean_position[s] += chain[s];
      // Where the parent's own fit (the root's, for the root) puts the joint this frame.
      const int parent = skeleton.parent[s];
      const auto& pose = tracks[skeleton.track[parent < 0 ? s : static_cast<size_t>(parent)]].poses[t];
      if (!pose) continue;
      const Eigen::Vector3d carried =
          parent < 0 ? *pose * skeleton.origin[s] : *pose * (skeleton.origin[parent] + skeleton.offset[s]);
      summary.deviation_rms[s] += (chain[s] - carried).squaredNorm();
      ++counted[s];
    }
  }
  for (size_t s = 0; s < n; ++s) {
    if (frames > 0) summary.mean_position[s] /= static_cast<double>(frames);
    summary.deviation_rms[s] = counted[s] ? std::sqrt(summary.deviation_rms[s] / static_cast<double>(counted[s])) : 0.0;
  }
  return summary;
}

}  // namespace topo
