// Segments that never move against each other beyond their poses' noise in a recording are one
// rigid body there: the recording shows no joint between them (issue #12: standing feet, a chest
// that does not bend against the hips).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "libtopo/rigid_fit.h"

namespace topo {

// Per pair of segments, symmetric, over the frames both are posed in (0 where fewer than
// min_frames, but for noise_turning, which is the segments' own): how far they move against each
// other about their mean relative pose, and how far the poses' predicted noise
// (RigidTrack::pose_covariance) alone would move them. A pair never posed together thus turns 0
// against a noise that is not: it shows no joint. About the mean, not away from the first common
// frame: that frame's own noise entered every frame's figure, so that a still pair's rms over
// its noise's ranged from 0.76 to 1.41 (10th to 95th percentile, the virtual-marker trials'
// locked joints) as that one frame's error fell.
struct RelativeStillness {
  // rms angle of Q̄ᵀ Q_t, Q_t = R_aᵀ R_b (rad), Q̄ the rotation nearest the mean of the Q_t, and
  // of its noise: a relative rotation carries two poses' noise, E|dθ|² = tr P_a + tr P_b, with
  // each segment's tr P averaged over its posed frames.
  Eigen::MatrixXd turning, noise_turning;
  // rms distance of x_t = R_aᵀ (t_b - t_a) (b's origin in a's frame, a the lower index) from
  // its mean (mm), and of its noise: E|x_t - x̄|² = mean_t (tr C_a,t(x_t) + tr C_b,t(0)), C the
  // covariance of where a frame's pose puts a point (PoseCovariance::AtPoint).
  Eigen::MatrixXd shift, noise_shift;
  Eigen::MatrixXi frames;  // the common frames measured over (0 where fewer than min_frames)
};

// Tracks without pose covariance (known motion, the axis model) predict no noise: their pairs
// have noise 0 and are never still.
RelativeStillness MeasureStillness(const std::vector<RigidTrack>& tracks, size_t min_frames);

// The rigid groups of one recording or of several (a session's trials, each measured alone): a
// pair is still where it turns less than `sigmas` times noise_turning and shifts less than
// `sigmas` times noise_shift in every recording that measures it, and at least one does. Groups
// of 2 segments or more are grown by complete linkage, the stillest pairs first: two groups join
// only where every pair across them is still, so that a segment whose own noise is large (still
// against everything) cannot chain bodies that move against each other into one. Each group's
// indices ascend; groups are ordered by their first index.
std::vector<std::vector<int>> RigidGroups(const std::vector<RelativeStillness>& recordings, double sigmas);

}  // namespace topo
