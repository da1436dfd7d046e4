// Which edges of a recovered tree the data decide: the weights' spread under resamplings of the
// frames in blocks, and for each tree edge the replacements the spread cannot tell from it.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "libtopo/joint_centre.h"
#include "libtopo/mutual_information.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/spanning_tree.h"

namespace topo {

struct BootstrapOptions {
  int replicas = 20;
  // Frames a block: motion is smooth, so frames near each other are not independent draws; a
  // block never crosses the start of a trial.
  size_t block = 15;
  std::uint64_t seed = 1;
  // Called as the resampling goes with how much is done and of how much, on the calling thread:
  // the MI's half-samples weighed, the joint weights' pairs resampled (each pair is resampled by
  // every replica at once). Over a long recording they take seconds, and the log says how far.
  std::function<void(int done, int total)> progress;
};

// The joint weights (ResampledJointWeights) of `replicas` resamplings of the frames: each draws
// blocks of consecutive frames at random, with replacement, until it has as many frames as the
// tracks (no segments, no replicas). Deterministic for a seed. Where `whole` is given it also
// receives the recording's own JointWeights, from the same fits (ResampledJointWeights).
std::vector<Eigen::MatrixXd> BootstrapJointWeights(const std::vector<RigidTrack>& tracks,
                                                   const JointFitOptions& fit = {},
                                                   const std::vector<size_t>& trial_starts = {},
                                                   const BootstrapOptions& options = {},
                                                   PairwiseJoints* whole = nullptr);

// The paper's 2-D MI of `replicas` half-samples of the frames: the recording cut into blocks,
// half of them drawn without replacement and kept in time order. Not the bootstrap above: the
// MI's leave-one-out kernel density would count a repeated frame as its own neighbour. A half
// sample's spread is about sqrt(2) times the whole recording's, so it flags more, never fewer.
// Deterministic for a seed.
std::vector<Eigen::MatrixXd> HalfSampleMutualInformation(const std::vector<PoseTrack>& tracks,
                                                         const MutualInformationOptions& mi = {},
                                                         const BootstrapOptions& options = {});

// The same for the 3-D MI of rigid tracks.
std::vector<Eigen::MatrixXd> HalfSampleRigidMutualInformation(const std::vector<RigidTrack>& tracks,
                                                              const RigidMutualInformationOptions& mi = {},
                                                              const BootstrapOptions& options = {});

struct EdgeAlternative {
  int a = 0, b = 0;     // the replacing edge
  double weight = 0.0;  // its weight in the data
  double share = 0.0;   // of the replicas, those in which it weighs at least as much as the edge
  bool exact_joint = false;  // an exact joint of noise-free motion, as the edge is (whatever the share)
  // The replacing edge's end that is one body, within the noise, with the edge's own end there
  // (AddStillNeighbourAlternatives); -1 where not.
  int still_with = -1;
};

// For each tree edge, its replacements (ReplacementEdges) that outweigh it in at least
// `min_share` of the replicas, most often first: edges the data cannot tell from it.
std::vector<std::vector<EdgeAlternative>> EdgeAlternatives(const Eigen::MatrixXd& weights,
                                                           const std::vector<UndirectedEdge>& tree,
                                                           const std::vector<Eigen::MatrixXd>& replicas,
                                                           double min_share = 0.1);

// `alternatives` (one list a tree edge) with, for each tree edge that is an exact joint, its
// replacements (ReplacementEdges) that are exact joints too (topo::ExactJoints): the data hold
// both joints exactly, so none of the weights can say which is the recording's. Those already
// listed are marked, the others added after them with share 0.
void AddExactJointAlternatives(const Eigen::MatrixXd& weights, const std::vector<UndirectedEdge>& tree,
                               const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& exact,
                               std::vector<std::vector<EdgeAlternative>>& alternatives);

// `alternatives` (one list a tree edge) with the replacements through a still neighbour. Where
// a tree edge (a, b) joins two segments that do not move against each other beyond the noise
// (`still`, one flag a tree edge: undetermined or rigid), a and b are one body within the noise,
// and a joint of b with c is a joint of a with c as nearly: the weights of (b, c) and (a, c) then
// differ by their two noise floors at the joint, a bias that no resampling of the frames varies.
// So each tree edge (b, c) lists (a, c) when its weight is within `max_gap` of its own (and
// likewise at c's end); those already listed are marked, the others added after them with share
// 0.
void AddStillNeighbourAlternatives(const Eigen::MatrixXd& weights, const std::vector<UndirectedEdge>& tree,
                                   const std::vector<bool>& still, double max_gap,
                                   std::vector<std::vector<EdgeAlternative>>& alternatives);

}  // namespace topo
