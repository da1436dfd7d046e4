#include "libtopo/mutual_information.h"

#include <cmath>
#include <optional>
#include <vector>

#include "libtopo/relative_motion.h"
#include "pairwise.h"

namespace topo {
namespace {

std::vector<size_t> CommonFrames(const PoseTrack& a, const PoseTrack& b) {
  std::vector<size_t> frames;
  const size_t n = std::min(a.poses.size(), b.poses.size());
  for (size_t t = 0; t < n; ++t) {
    if (a.poses[t] && b.poses[t]) frames.push_back(t);
  }
  return frames;
}

// What noise alone does to a motion, as the thresholds of its scaled twist.
TwistTolerance ToleranceFor(const MutualInformationOptions& options, double angle_sigma,
                            double shift_sigma, const Eigen::Vector2d& reference) {
  return {options.rotation_sigmas * angle_sigma, options.shift_sigmas * shift_sigma, reference};
}

// Each pose's inverse, computed once for every pair that needs it (an inverse a frame and a pair
// was a tenth of the sampled 2-D MI's time).
std::vector<std::optional<Spm>> InversePoses(const PoseTrack& track) {
  std::vector<std::optional<Spm>> inverses(track.poses.size());
  for (size_t t = 0; t < track.poses.size(); ++t) {
    if (track.poses[t]) inverses[t] = track.poses[t]->Inverse();
  }
  return inverses;
}

// H(xi_j) over `frames`: the entropy of segment j's own motions M_j^{t1 t} (Eq. 15).
double MarginalEntropy(const PoseTrack& j, const std::vector<size_t>& frames,
                       const MutualInformationOptions& options) {
  const Spm& p_t1 = *j.poses[frames.front()];
  // Two poses enter each motion, so its noise is sqrt(2) times a pose's.
  const double angle_sigma = std::sqrt(2.0) * j.angle_sigma;
  const double shift_sigma = std::sqrt(2.0) * j.shift_sigma;
  const TwistTolerance tolerance =
      ToleranceFor(options, angle_sigma, shift_sigma, p_t1.Translation());
  // MotionSinceFrame(p_t, p_t1) = p_t p_t1^-1, the inverse taken once.
  const Spm p_t1_inverse = p_t1.Inverse();
  std::vector<ScaledTwist> taus;
  taus.reserve(frames.size() - 1);
  for (size_t k = 1; k < frames.size(); ++k) {
    taus.push_back(ToScaledTwist(Log(*j.poses[frames[k]] * p_t1_inverse), tolerance));
  }
  return TwistEntropy(taus, options.entropy);
}

// H(xi_j|i) = H(xi_{j|i}) over `frames` (Eq. 11): the entropy of j's motions against i (Eq. 16),
// given i's inverse poses.
double ConditionalEntropy(const PoseTrack& i, const std::vector<std::optional<Spm>>& i_inverse,
                          const PoseTrack& j, const std::vector<size_t>& frames,
                          const MutualInformationOptions& options) {
  const size_t t1 = frames.front();
  const Spm& pi_t1 = *i.poses[t1];
  const Spm& pj_t1 = *j.poses[t1];
  // j's origin in i's frame at t1: i's rotation noise moves it by its distance from i's origin.
  const Eigen::Vector2d reference = RelativePose(pi_t1, pj_t1).Translation();
  const double lever = reference.norm();
  const double angle_sigma =
      std::sqrt(2.0 * (i.angle_sigma * i.angle_sigma + j.angle_sigma * j.angle_sigma));
  const double shift_sigma =
      std::sqrt(2.0 * (i.shift_sigma * i.shift_sigma + j.shift_sigma * j.shift_sigma +
                       lever * lever * i.angle_sigma * i.angle_sigma));
  const TwistTolerance tolerance = ToleranceFor(options, angle_sigma, shift_sigma, reference);
  // RelativeMotionSinceFrame written out: (p_i^-1 p_j)(t) (p_i^-1 p_j)(t1)^-1.
  const Spm relative_t1_inverse = (*i_inverse[t1] * pj_t1).Inverse();
  std::vector<ScaledTwist> taus;
  taus.reserve(frames.size() - 1);
  for (size_t k = 1; k < frames.size(); ++k) {
    const size_t t = frames[k];
    taus.push_back(ToScaledTwist(Log((*i_inverse[t] * *j.poses[t]) * relative_t1_inverse), tolerance));
  }
  return TwistEntropy(taus, options.entropy);
}

// Eqs. 10-11 in both directions over `frames`, given the marginal entropies H(xi_i), H(xi_j).
double SymmetricMutualInformation(const PoseTrack& i, const std::vector<std::optional<Spm>>& i_inverse,
                                  const PoseTrack& j, const std::vector<std::optional<Spm>>& j_inverse,
                                  const std::vector<size_t>& frames, double marginal_i,
                                  double marginal_j, const MutualInformationOptions& options) {
  return 0.5 * ((marginal_j - ConditionalEntropy(i, i_inverse, j, frames, options)) +
                (marginal_i - ConditionalEntropy(j, j_inverse, i, frames, options)));
}

bool EnoughFrames(const std::vector<size_t>& frames, const MutualInformationOptions& options) {
  return static_cast<int>(frames.size()) >= std::max(options.min_common_frames, 3);
}

}  // namespace

double MutualInformation(const PoseTrack& track_i, const PoseTrack& track_j,
                         const MutualInformationOptions& options) {
  const std::vector<size_t> frames = CommonFrames(track_i, track_j);
  if (!EnoughFrames(frames, options)) return 0.0;
  return SymmetricMutualInformation(track_i, InversePoses(track_i), track_j, InversePoses(track_j), frames,
                                    MarginalEntropy(track_i, frames, options),
                                    MarginalEntropy(track_j, frames, options), options);
}

Eigen::MatrixXd MutualInformationMatrix(const std::vector<PoseTrack>& tracks,
                                        const MutualInformationOptions& options) {
  const auto n = static_cast<int>(tracks.size());
  // A segment's marginal entropy over all its frames serves every pair that shares them all,
  // which in a complete recording is every pair.
  std::vector<std::vector<size_t>> own_frames(n);
  std::vector<double> own_marginal(n, 0.0);
  std::vector<std::vector<std::optional<Spm>>> inverses(n);
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < n; ++i) {
    inverses[i] = InversePoses(tracks[i]);
    own_frames[i] = CommonFrames(tracks[i], tracks[i]);
    if (EnoughFrames(own_frames[i], options)) {
      own_marginal[i] = MarginalEntropy(tracks[i], own_frames[i], options);
    }
  }
  const auto marginal = [&](int s, const std::vector<size_t>& frames) {
    return frames == own_frames[s] ? own_marginal[s] : MarginalEntropy(tracks[s], frames, options);
  };

  Eigen::MatrixXd mi = Eigen::MatrixXd::Zero(n, n);
  ForEachPairInParallel(n, [&](int i, int j) {
    const std::vector<size_t> frames = CommonFrames(tracks[i], tracks[j]);
    if (!EnoughFrames(frames, options)) return;
    mi(i, j) = mi(j, i) = SymmetricMutualInformation(tracks[i], inverses[i], tracks[j], inverses[j], frames,
                                                     marginal(i, frames), marginal(j, frames),
                                                     options);
  });
  return mi;
}

}  // namespace topo
