#include "session_experiment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <Eigen/Eigenvalues>

#include "pipeline/two_body_test.h"

namespace app {
namespace {

bool NameHas(const std::string& name, std::initializer_list<const char*> parts) {
  return std::any_of(parts.begin(), parts.end(), [&](const char* p) { return name.find(p) != std::string::npos; });
}

// The hinge's axis in the child's frame: the dominant axis of the child's rotation against the
// parent away from the first frame (for a pure hinge, the same axis in every frame).
Eigen::Vector3d HingeAxis(const topo::RecoveredSkeleton& s, size_t child, size_t begin, size_t end) {
  const int parent = s.parent[child];
  const Eigen::Matrix3d first = s.poses[parent][begin].linear().transpose() * s.poses[child][begin].linear();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (size_t t = begin; t < end; ++t) {
    const Eigen::Matrix3d relative = s.poses[parent][t].linear().transpose() * s.poses[child][t].linear();
    const Eigen::AngleAxisd turn(first.transpose() * relative);
    scatter += turn.angle() * turn.angle() * turn.axis() * turn.axis().transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  return eigen.eigenvectors().col(2);
}

}  // namespace

std::vector<std::string> LegJoints(const mocap::Skeleton& clip) {
  std::vector<std::string> joints;
  for (const auto& j : clip.joints) {
    if (j.parent < 0 || NameHas(j.name, {"Hips", "Pelvis", "Leg", "Thigh", "Shank", "Foot", "Toe"})) joints.push_back(j.name);
  }
  return joints;
}

std::vector<std::string> ArmJoints(const mocap::Skeleton& clip) {
  std::vector<std::string> joints;
  for (const auto& j : clip.joints) {
    if (NameHas(j.name, {"Shoulder", "Arm", "Hand", "Finger", "Thumb"})) joints.push_back(j.name);
  }
  return joints;
}

bool IsHinge(const std::string& joint) {
  return NameHas(joint, {"LowerLeg", "LowerArm", "Shank", "Forearm", "ForeArm"}) || joint == "LeftLeg" ||
         joint == "RightLeg";
}

TreeScore ScoreTree(const topo::Topology& topology, const NamedEdgeSet& truth) {
  NamedEdgeSet found;
  for (const auto& e : topology.edges) found.insert({topology.segments[e.parent], topology.segments[e.child]});
  const auto name = [](const std::set<std::string>& edge) { return *edge.begin() + "-" + *edge.rbegin(); };
  TreeScore score;
  score.total = truth.size();
  for (const auto& e : truth) {
    if (found.count(e)) {
      ++score.right;
    } else {
      score.missed.push_back(name(e));
    }
  }
  for (const auto& e : found) {
    if (!truth.count(e)) score.took.push_back(name(e));
  }
  return score;
}

TreeScore ScoreSolution(const pipeline::SkeletonSolution& solution, const NamedEdgeSet& truth,
                        const NamedEdgeSet& locked, const std::map<std::set<std::string>, double>& true_turning) {
  const topo::Topology& topology = solution.topology;
  // Each segment's body: the smallest name among those the locked joints tie it to.
  std::map<std::string, std::string> body;
  for (const std::string& s : topology.segments) body[s] = s;
  for (const auto& e : truth) {
    for (const std::string& s : e) body.emplace(s, s);
  }
  const auto body_of = [&](std::string s) {
    while (body.at(s) != s) s = body.at(s);
    return s;
  };
  for (const auto& e : locked) {
    const std::string a = body_of(*e.begin()), b = body_of(*e.rbegin());
    if (a != b) body[std::max(a, b)] = std::min(a, b);
  }
  NamedEdgeSet folded;
  std::map<std::set<std::string>, std::string> folded_name;  // body pair -> the true edge it stands for
  const auto name = [](const std::set<std::string>& edge) { return *edge.begin() + "-" + *edge.rbegin(); };
  for (const auto& e : truth) {
    const std::set<std::string> pair{body_of(*e.begin()), body_of(*e.rbegin())};
    if (pair.size() == 2 && folded.insert(pair).second) folded_name[pair] = name(e);
  }
  TreeScore score;
  score.total = folded.size();
  NamedEdgeSet found;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const std::string& a = topology.segments[topology.edges[e].parent];
    const std::string& b = topology.segments[topology.edges[e].child];
    const std::set<std::string> pair{body_of(a), body_of(b)};
    if (pair.size() < 2) {
      score.evidence.push_back({false, solution.turning[e] / solution.noise_turning[e], 0.0, solution.undetermined[e],
                                solution.rigid[e], true, NAN, a + "-" + b});
      continue;
    }
    const bool right = folded.count(pair) && found.insert(pair).second;
    if (!right) score.took.push_back(name({a, b}));
    const bool flagged = !solution.alternatives[e].empty() || solution.undetermined[e] || solution.rigid[e];
    score.silent += !right && !flagged;
    score.flagged_right += right && flagged;
    const double share = solution.alternatives[e].empty() ? 0.0 : solution.alternatives[e].front().share;
    const auto own = true_turning.find({a, b});
    score.evidence.push_back({right, solution.turning[e] / solution.noise_turning[e], share, solution.undetermined[e],
                              solution.rigid[e], false,
                              right && own != true_turning.end() ? own->second / solution.noise_turning[e] : NAN,
                              a + "-" + b, solution.alternatives[e].size()});
  }
  score.right = found.size();
  for (const auto& pair : folded) {
    if (!found.count(pair)) score.missed.push_back(folded_name[pair]);
  }
  return score;
}

double AdjustedRandIndex(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::map<std::string, double> rows, columns;
  std::map<std::pair<std::string, std::string>, double> cells;
  for (size_t i = 0; i < a.size(); ++i) {
    ++rows[a[i]];
    ++columns[b[i]];
    ++cells[{a[i], b[i]}];
  }
  const auto pairs = [](double n) { return n * (n - 1.0) / 2.0; };
  double index = 0.0, row_sum = 0.0, column_sum = 0.0;
  for (const auto& [key, n] : cells) index += pairs(n);
  for (const auto& [key, n] : rows) row_sum += pairs(n);
  for (const auto& [key, n] : columns) column_sum += pairs(n);
  const double expected = row_sum * column_sum / pairs(static_cast<double>(a.size()));
  const double most = 0.5 * (row_sum + column_sum);
  return most == expected ? 1.0 : (index - expected) / (most - expected);
}

namespace {

// The segments found from the trials' motion under shuffled labels, named after the true segments
// they mostly hold; the trials come back relabelled.
mocap::SegmentMap FoundMap(std::vector<pipeline::Trial>& trials, const mocap::SegmentMap& truth,
                           const pipeline::SegmentFindingOptions& finding, std::uint64_t seed,
                           FoundSegmentsScore& score) {
  std::map<std::string, std::string> true_segment;  // original label -> its segment
  for (const auto& s : truth.segments) {
    for (const auto& label : s.labels) true_segment[label] = s.name;
  }
  const std::vector<std::string> original = trials.front().recording.labels;
  std::vector<size_t> order(original.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 random(seed);
  std::shuffle(order.begin(), order.end(), random);
  std::map<std::string, std::string> renamed, original_of;
  for (size_t i = 0; i < original.size(); ++i) {
    renamed[original[i]] = "M" + std::to_string(order[i] + 1);
    original_of[renamed[original[i]]] = original[i];
  }
  std::vector<const mocap::MarkerRecording*> recordings;
  for (pipeline::Trial& trial : trials) {
    for (std::string& label : trial.recording.labels) label = renamed.at(label);
    recordings.push_back(&trial.recording);
  }
  const pipeline::FoundSegments found = pipeline::FindSegments(recordings, finding);
  mocap::SegmentMap map;
  std::map<std::string, std::string> found_segment;  // shuffled label -> found segment's name
  for (const auto& s : found.map.segments) {
    std::map<std::string, size_t> votes;
    for (const auto& label : s.labels) ++votes[true_segment[original_of[label]]];
    std::string name = std::max_element(votes.begin(), votes.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
    while (std::any_of(map.segments.begin(), map.segments.end(), [&](const auto& m) { return m.name == name; })) name += "#2";
    for (const auto& label : s.labels) found_segment[label] = name;
    map.segments.push_back({name, s.labels});
  }
  std::vector<std::string> true_labels, found_labels;
  for (const auto& [label, was] : original_of) {
    true_labels.push_back(true_segment[was]);
    found_labels.push_back(found_segment.count(label) ? found_segment[label] : "left out " + label);
  }
  score.ari = AdjustedRandIndex(true_labels, found_labels);
  score.found = found.map.segments.size();
  score.truth = truth.segments.size();
  score.eigengap = found.eigengap_segments;
  score.left_out = found.left_out.size();
  score.weakest_parting_z = found.weakest_parting.z;
  return map;
}

// The true joint that the two-body test parts least clearly, over all the sets' frames, with the
// true labels.
std::pair<std::string, double> WeakestJointByFits(const std::vector<VirtualMarkerSet>& sets) {
  const std::vector<std::string>& labels = sets.front().recording.labels;
  std::vector<const mocap::MarkerRecording*> recordings;
  for (const VirtualMarkerSet& set : sets) recordings.push_back(&set.recording);
  const std::vector<std::vector<size_t>> point_of = pipeline::PointsOfMarkers(recordings, labels);
  std::map<std::string, std::vector<size_t>> markers_of;
  for (const auto& segment : sets.front().map.segments) {
    for (const auto& label : segment.labels) {
      const auto at = std::find(labels.begin(), labels.end(), label);
      if (at != labels.end()) markers_of[segment.name].push_back(static_cast<size_t>(at - labels.begin()));
    }
  }
  std::pair<std::string, double> weakest{"", std::numeric_limits<double>::quiet_NaN()};
  for (const auto& joint : sets.front().truth) {
    const std::string& a = *joint.begin();
    const std::string& b = *joint.rbegin();
    if (!markers_of.count(a) || !markers_of.count(b)) continue;
    const auto test = pipeline::TestTwoBodies(recordings, point_of, markers_of[a], markers_of[b]);
    if (test && !(test->z >= weakest.second)) weakest = {a + "-" + b, test->z};
  }
  return weakest;
}

}  // namespace

SessionScore ScoreSession(const std::vector<VirtualMarkerSet>& sets, const std::vector<std::string>& names,
                          const pipeline::SkeletonSolveOptions& options, bool alone,
                          const pipeline::SegmentFindingOptions* find_segments, std::uint64_t shuffle_seed) {
  std::vector<pipeline::Trial> trials;
  for (size_t k = 0; k < sets.size(); ++k) trials.push_back({names[k], sets[k].recording, {}});
  SessionScore score;
  mocap::SegmentMap map = sets.front().map;
  if (find_segments) {
    score.segments.emplace();
    map = FoundMap(trials, map, *find_segments, shuffle_seed, *score.segments);
    std::tie(score.segments->weakest_joint, score.segments->weakest_joint_z) = WeakestJointByFits(sets);
    // The oracle for what was not found: its joint's turning in the session with the true map.
    std::set<std::string> named;
    for (const auto& s : map.segments) named.insert(s.name);
    std::optional<pipeline::SkeletonSolution> truth;
    for (const auto& s : sets.front().map.segments) {
      if (named.count(s.name)) continue;
      if (!truth) {
        std::vector<pipeline::Trial> labelled;  // the sets still hold the true labels
        for (size_t k = 0; k < sets.size(); ++k) labelled.push_back({names[k], sets[k].recording, {}});
        truth = pipeline::SolveSkeleton(labelled, sets.front().map, options);
      }
      double turning = NAN;
      const topo::Topology& t = truth->topology;
      for (size_t e = 0; e < t.edges.size(); ++e) {
        const std::set<std::string> edge{t.segments[t.edges[e].parent], t.segments[t.edges[e].child]};
        if (edge.count(s.name) && sets.front().truth.count(edge)) turning = truth->turning[e] / truth->noise_turning[e];
      }
      score.segments->unfound.emplace_back(s.name, turning);
    }
  }
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, map, options);
  score.session = ScoreSolution(solution, sets.front().truth);
  const topo::RecoveredSkeleton& s = solution.skeleton;
  for (size_t k = 0; k < sets.size(); ++k) {
    const pipeline::TrialResult& trial = solution.trials[k];
    if (!trial.rejected.empty()) continue;
    std::vector<double> sum_sq(s.names.size(), 0.0), axial_sq(s.names.size(), 0.0);
    std::vector<Eigen::Vector3d> axis(s.names.size(), Eigen::Vector3d::Zero());
    for (size_t i = 0; i < s.names.size(); ++i) {
      if (s.parent[i] >= 0 && IsHinge(s.names[i])) axis[i] = HingeAxis(s, i, trial.begin, trial.begin + trial.frames);
    }
    // Where the skeleton has each true joint: at the segment's own joint, or, where the tree
    // turned the edge round (the root a child of the clip's root), at its true parent's: the
    // root itself has no joint, only its frame's origin.
    std::vector<size_t> placed_at(s.names.size());
    for (size_t i = 0; i < s.names.size(); ++i) {
      placed_at[i] = i;
      const auto truth = sets[k].true_joints.find(s.names[i]);
      if (truth == sets[k].true_joints.end()) continue;
      const auto parent = std::find(s.names.begin(), s.names.end(), truth->second.parent);
      if (parent == s.names.end()) continue;
      const auto j = static_cast<size_t>(parent - s.names.begin());
      if (s.parent[j] == static_cast<int>(i)) placed_at[i] = j;
    }
    std::vector<Eigen::Vector3d> chain;
    for (size_t t = 0; t < trial.frames; ++t) {
      topo::JointPositions(s, trial.begin + t, chain);
      for (size_t i = 0; i < s.names.size(); ++i) {
        const auto truth = sets[k].true_joints.find(s.names[i]);
        if (truth == sets[k].true_joints.end()) continue;
        const Eigen::Vector3d error = chain[placed_at[i]] - truth->second.place[t];
        sum_sq[i] += error.squaredNorm();
        const double along = (s.poses[i][trial.begin + t].linear().transpose() * error).dot(axis[i]);
        axial_sq[i] += along * along;
      }
    }
    for (size_t i = 0; i < s.names.size(); ++i) {
      if (!sets[k].true_joints.count(s.names[i])) continue;
      score.joint_error_mm[s.names[i]].push_back(std::sqrt(sum_sq[i] / static_cast<double>(trial.frames)));
      if (IsHinge(s.names[i])) {
        score.hinge_axial_mm[s.names[i]].push_back(std::sqrt(axial_sq[i] / static_cast<double>(trial.frames)));
      }
    }
  }
  if (alone) {
    for (size_t k = 0; k < trials.size(); ++k) {
      try {
        const pipeline::SkeletonSolution trial = pipeline::SolveSkeleton({trials[k]}, map, options);
        score.alone.push_back(ScoreSolution(trial, sets[k].truth));
        score.alone_folded.push_back(ScoreSolution(trial, sets[k].truth, sets[k].locked, sets[k].true_turning));
      } catch (const pipeline::SolveError&) {
        TreeScore none;
        none.total = sets[k].truth.size();
        none.missed = {"(no tree: too little motion)"};
        score.alone.push_back(none);
        score.alone_folded.push_back(std::move(none));
      }
    }
  }
  return score;
}

}  // namespace app
