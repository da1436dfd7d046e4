// Mutual information between segment motions (Taycher et al. 2002, Eqs. 10-11).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "libtopo/motion_entropy.h"
#include "libtopo/pose_track.h"

namespace topo {

struct MutualInformationOptions {
  EntropyOptions entropy;
  // Noise makes every motion a rotation about some far point (method notes, 1). A motion whose
  // rotation/scale |(omega~, c~)| is within rotation_sigmas of its noise standard deviation
  // (from the tracks' angle_sigma) is no rotation: a translation, or the identity when its
  // displacement is also within shift_sigmas of its noise (from shift_sigma). The defaults
  // gave the most exact trees on the synthetic bodies (random, 10 segments, 100 seeds).
  double rotation_sigmas = 2.0;
  double shift_sigmas = 0.6;
  // Pairs that share fewer frames get weight 0.
  int min_common_frames = 10;
};

// I(M_i; M_j) = H(xi_j) - H(xi_j|i) (Eqs. 10-11), averaged with the same quantity with i and j
// exchanged so that it is symmetric. Motions are taken from the first frame t1 both tracks
// have (Eqs. 15-16) over the frames both have.
double MutualInformation(const PoseTrack& track_i, const PoseTrack& track_j,
                         const MutualInformationOptions& options = {});

// The N x N matrix of MutualInformation over all pairs (zero diagonal), computed in parallel.
Eigen::MatrixXd MutualInformationMatrix(const std::vector<PoseTrack>& tracks,
                                        const MutualInformationOptions& options = {});

}  // namespace topo
