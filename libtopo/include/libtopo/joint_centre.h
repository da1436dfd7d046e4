// Joint centres from 3-D rigid motion, and the edge weight they give (the joint-centre
// residual of O'Brien et al. 2000, "Automatic joint parameter estimation from magnetic motion
// capture data"; Kirk, O'Brien & Forsyth 2005).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "libtopo/rigid_fit.h"

namespace topo {

struct JointCentre {
  Eigen::Vector3d in_a = Eigen::Vector3d::Zero();  // the centre in segment a's frame
  Eigen::Vector3d in_b = Eigen::Vector3d::Zero();  // ... and in b's
  // rms distance between the two over the frames, each weighted as the robust loss weighs it:
  // 0 for a perfect joint
  double rms = 0.0;
  // How far they turn against each other: the rms angle of the relative rotation away from the
  // first common frame's (radians).
  double rotation_rms = 0.0;
  size_t frames = 0;
};

struct JointFitOptions {
  int robust_iterations = 5;  // reweighting rounds of the Huber loss
  // The Huber loss's scale, in medians of the residuals. Measured with virtual markers (20
  // placements on each Bandai clip, 1 mm): 0.5-1 give the most exact trees, 2 loses 1-5 a clip
  // and 3 more; the shared marker recordings stay exact throughout.
  double huber_scale = 1.0;
  size_t min_frames = 10;
  // The joint weight credits relative rotation up to this rms angle (radians): a pair that turns
  // less than this cannot show where its joint is, and its small residual says nothing. Measured
  // with virtual markers on the Bandai clips (20 placements each, 1 mm noise): 0.02 and below rank
  // pairs by residual alone and give the most exact trees; 0.05 loses trees on the walks, 0.1 and
  // 0.2 lose most of them (trunk joints turn 0.03-0.1 rad); every value from 0.01 to 0.2 gives the
  // anatomical tree on the shared marker recordings.
  double rotation_cap = 0.02;
  // The residual is compared with the displacement the capped rotation makes this far from the
  // joint (length units): a common factor, it changes no tree, only makes the weight read as
  // log(displacement / residual).
  double lever = 100.0;
};

// The point fixed in both segments' frames: c_a, c_b minimising sum_t rho(|A_t c_a - B_t c_b|)
// over the frames both have, by iteratively reweighted least squares under a Huber loss whose
// scale follows the residuals' median (huber_scale). nullopt with fewer than min_frames common
// frames.
std::optional<JointCentre> FitJointCentre(const RigidTrack& a, const RigidTrack& b,
                                          const JointFitOptions& options = {});

// The "joint" edge weight of every pair: log(min(rotation_rms, rotation_cap) * lever / rms),
// large when a pair turns against each other about a point that stays fixed in both. Pairs that
// hardly turn against each other get little credit however small their residual; pairs without
// enough common frames get the matrix's lowest weight minus 1.
struct PairwiseJoints {
  Eigen::MatrixXd weight;
  Eigen::MatrixXd rotation_rms;  // radians, 0 where unknown
};
PairwiseJoints JointWeights(const std::vector<RigidTrack>& tracks, const JointFitOptions& options = {});

}  // namespace topo
