#include "session_experiment.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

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

TreeScore ScoreSolution(const pipeline::SkeletonSolution& solution, const NamedEdgeSet& truth) {
  const topo::Topology& topology = solution.topology;
  TreeScore score = ScoreTree(topology, truth);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const bool right = truth.count({topology.segments[topology.edges[e].parent], topology.segments[topology.edges[e].child]});
    const bool flagged = !solution.alternatives[e].empty() || solution.undetermined[e];
    score.silent += !right && !flagged;
    score.flagged_right += right && flagged;
    const double share = solution.alternatives[e].empty() ? 0.0 : solution.alternatives[e].front().share;
    score.evidence.push_back({right, solution.turning[e] / solution.noise_turning[e], share});
  }
  return score;
}

SessionScore ScoreSession(const std::vector<VirtualMarkerSet>& sets, const std::vector<std::string>& names,
                          const pipeline::SkeletonSolveOptions& options, bool alone) {
  std::vector<pipeline::Trial> trials;
  for (size_t k = 0; k < sets.size(); ++k) trials.push_back({names[k], sets[k].recording});
  SessionScore score;
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, sets.front().map, options);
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
    for (size_t t = 0; t < trial.frames; ++t) {
      const std::vector<Eigen::Vector3d> chain = topo::JointPositions(s, trial.begin + t);
      for (size_t i = 0; i < s.names.size(); ++i) {
        const auto truth = sets[k].true_joints.find(s.names[i]);
        if (truth == sets[k].true_joints.end()) continue;
        const Eigen::Vector3d error = chain[i] - truth->second.place[t];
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
    for (const pipeline::Trial& trial : trials) {
      try {
        score.alone.push_back(ScoreSolution(pipeline::SolveSkeleton({trial}, sets.front().map, options), sets.front().truth));
      } catch (const pipeline::SolveError&) {
        TreeScore none;
        none.total = sets.front().truth.size();
        none.missed = {"(no tree: too little motion)"};
        score.alone.push_back(std::move(none));
      }
    }
  }
  return score;
}

}  // namespace app
