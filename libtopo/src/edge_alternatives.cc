#include "libtopo/edge_alternatives.h"

#include <algorithm>
#include <iterator>
#include <numeric>
#include <random>

namespace topo {

std::vector<Eigen::MatrixXd> BootstrapJointWeights(const std::vector<RigidTrack>& tracks, const JointFitOptions& fit,
                                                   const std::vector<size_t>& trial_starts,
                                                   const BootstrapOptions& options, PairwiseJoints* whole) {
  if (tracks.empty()) {
    if (whole) *whole = {};  // JointWeights' of no segments
    return {};
  }
  const size_t frames = tracks.front().poses.size();
  // Where a block may start: anywhere it fits inside its trial (a trial shorter than a block is
  // one block).
  std::vector<std::pair<size_t, size_t>> trials;  // [begin, end)
  std::vector<size_t> starts = trial_starts.empty() ? std::vector<size_t>{0} : trial_starts;
  for (size_t k = 0; k < starts.size(); ++k) trials.emplace_back(starts[k], k + 1 < starts.size() ? starts[k + 1] : frames);
  std::vector<std::pair<size_t, size_t>> blocks;
  for (const auto& [begin, end] : trials) {
    if (end <= begin) continue;
    const size_t length = std::min(options.block, end - begin);
    for (size_t b = begin; b + length <= end; ++b) blocks.emplace_back(b, b + length);
  }
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<size_t> pick(0, blocks.size() - 1);
  std::vector<std::vector<FrameRange>> replicas(std::max(options.replicas, 0));
  for (auto& ranges : replicas) {
    size_t drawn = 0;
    while (drawn < frames) {
      const auto [begin, end] = blocks[pick(rng)];
      ranges.emplace_back(begin, std::min(end, begin + (frames - drawn)));
      drawn += ranges.back().second - begin;
    }
  }
  return ResampledJointWeights(tracks, replicas, fit, options.progress, whole);
}

namespace {

// For each of `replicas` half-samples of the frames (the recording cut into blocks, half of them
// drawn without replacement, kept in time order), `weights` of the tracks cut down to them.
template <typename Track, typename Weights>
std::vector<Eigen::MatrixXd> HalfSamples(const std::vector<Track>& tracks, const BootstrapOptions& options,
                                         const Weights& weights) {
  if (tracks.empty()) return {};
  const size_t frames = tracks.front().poses.size(), block = std::max<size_t>(options.block, 1);
  std::vector<size_t> blocks((frames + block - 1) / block);
  std::iota(blocks.begin(), blocks.end(), size_t{0});
  std::mt19937_64 rng(options.seed);
  std::vector<Eigen::MatrixXd> replicas;
  for (int r = 0; r < options.replicas; ++r) {
    std::vector<size_t> kept;
    std::sample(blocks.begin(), blocks.end(), std::back_inserter(kept), std::max<size_t>(blocks.size() / 2, 1), rng);
    std::vector<Track> half = tracks;
    for (size_t s = 0; s < tracks.size(); ++s) {
      half[s].poses.clear();
      for (const size_t b : kept) {  // std::sample keeps the order: time order
        for (size_t t = b * block; t < std::min(frames, (b + 1) * block); ++t) half[s].poses.push_back(tracks[s].poses[t]);
      }
    }
    replicas.push_back(weights(half));
    if (options.progress) options.progress(r + 1, options.replicas);
  }
  return replicas;
}

// The alternative (a, b) of one tree edge: the one already listed, else a new one after them with
// share 0, which the caller then marks with its reason.
EdgeAlternative& ListedAlternative(std::vector<EdgeAlternative>& listed, int a, int b, double weight) {
  const auto found = std::find_if(listed.begin(), listed.end(),
                                  [&](const EdgeAlternative& x) { return std::minmax(x.a, x.b) == std::minmax(a, b); });
  if (found != listed.end()) return *found;
  return listed.emplace_back(EdgeAlternative{a, b, weight});
}

}  // namespace

std::vector<Eigen::MatrixXd> HalfSampleMutualInformation(const std::vector<PoseTrack>& tracks,
                                                         const MutualInformationOptions& mi,
                                                         const BootstrapOptions& options) {
  return HalfSamples(tracks, options,
                     [&](const std::vector<PoseTrack>& half) { return MutualInformationMatrix(half, mi); });
}

std::vector<Eigen::MatrixXd> HalfSampleRigidMutualInformation(const std::vector<RigidTrack>& tracks,
                                                              const RigidMutualInformationOptions& mi,
                                                              const BootstrapOptions& options) {
  // The per-frame covariances are not the MI's: only the poses are cut down.
  return HalfSamples(tracks, options, [&](std::vector<RigidTrack>& half) {
    for (auto& t : half) t.pose_covariance.clear();
    return RigidMutualInformationMatrix(half, mi);
  });
}

std::vector<std::vector<EdgeAlternative>> EdgeAlternatives(const Eigen::MatrixXd& weights,
                                                           const std::vector<UndirectedEdge>& tree,
                                                           const std::vector<Eigen::MatrixXd>& replicas,
                                                           double min_share) {
  const std::vector<std::vector<UndirectedEdge>> replacements = ReplacementEdges(static_cast<int>(weights.rows()), tree);
  std::vector<std::vector<EdgeAlternative>> alternatives(tree.size());
  if (replicas.empty()) return alternatives;
  for (size_t e = 0; e < tree.size(); ++e) {
    const auto [i, j] = tree[e];
    for (const auto& [a, b] : replacements[e]) {
      int outweighs = 0;
      for (const Eigen::MatrixXd& w : replicas) outweighs += w(a, b) >= w(i, j);
      const double share = static_cast<double>(outweighs) / static_cast<double>(replicas.size());
      if (share >= min_share) alternatives[e].push_back({a, b, weights(a, b), share});
    }
    std::stable_sort(alternatives[e].begin(), alternatives[e].end(),
                     [](const auto& x, const auto& y) { return x.share > y.share; });
  }
  return alternatives;
}

void AddExactJointAlternatives(const Eigen::MatrixXd& weights, const std::vector<UndirectedEdge>& tree,
                               const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& exact,
                               std::vector<std::vector<EdgeAlternative>>& alternatives) {
  const std::vector<std::vector<UndirectedEdge>> replacements = ReplacementEdges(static_cast<int>(weights.rows()), tree);
  alternatives.resize(tree.size());
  for (size_t e = 0; e < tree.size(); ++e) {
    if (!exact(tree[e].first, tree[e].second)) continue;
    for (const auto& [a, b] : replacements[e]) {
      if (!exact(a, b)) continue;
      ListedAlternative(alternatives[e], a, b, weights(a, b)).exact_joint = true;
    }
  }
}

void AddStillNeighbourAlternatives(const Eigen::MatrixXd& weights, const std::vector<UndirectedEdge>& tree,
                                   const std::vector<bool>& still, double max_gap,
                                   std::vector<std::vector<EdgeAlternative>>& alternatives) {
  alternatives.resize(tree.size());
  for (size_t e = 0; e < tree.size(); ++e) {
    for (size_t o = 0; o < tree.size(); ++o) {
      if (o == e || !still[o]) continue;
      // The still edge's end shared with e, and its other end: one body with the shared end. The
      // partner lies on the shared end's side of e's cut, so (partner, e's far end) crosses it.
      const auto [p, q] = tree[o];
      const auto [b, c] = tree[e];
      const int shared = (p == b || q == b) ? b : (p == c || q == c) ? c : -1;
      if (shared < 0) continue;
      const int partner = p == shared ? q : p, far = shared == b ? c : b;
      const double weight = weights(partner, far);
      if (!(weights(b, c) - weight <= max_gap)) continue;  // also where the pair has no weight
      ListedAlternative(alternatives[e], partner, far, weight).still_with = partner;
    }
  }
}

}  // namespace topo
