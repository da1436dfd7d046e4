// The paper's mutual information carried to 3-D rigid motion (Taycher et al. 2002, Eqs. 10-16
// with 3-D poses in place of 2-D SPMs).
//
// What the kernel compares. In 2-D the Eq. 14 kernel puts two rotations close when their centres
// of rotation are close, so that a joint, whose relative motions all turn about one point, gives
// a concentrated density and a low entropy. A 3-D rotation has an axis, not a centre; what a ball
// joint's relative motions share is a point on every axis, with no slide along any. So K_R
// compares two rotations g1, g2 (angles theta_k, s_k = 2 sin(theta_k / 2)) by
//     d²(g1, g2) = min_x |g1 x - x|² / s1² + |g2 x - x|² / s2²,
// which for pure rotations is the least summed squared distance of a point from both axes (zero
// when they meet) and adds (slide / s)² for a screw. Condition 4 and the noise follow the 2-D
// estimator: a motion whose angle is within rotation_sigmas of the pair's rotation noise is no
// rotation; a translation if its shift exceeds shift_sigmas of the shift noise (K_T: a Gaussian
// on the axis of translation, both ways one axis), else the identity atom. Bandwidths: Silverman's
// rule in 3 dimensions on a robust scale. The Eq. 12 correction carried to 3-D: a twist
// xi = theta (omega, v) has |det d xi / d tau| = theta^5, so H(xi) = H(tau) + 5 E[log theta]
// over the rotations.
//
// Every frame counts. d² has a closed form: |g x - x|² / s² is x's squared distance from g's axis
// plus (slide / s)², and the least summed squared distance of a point from two lines is half the
// squared distance D between them. So d² = D²/2 + (slide1 / s1)² + (slide2 / s2)², and D² comes
// from dot products of the axes' directions w and moments m = p x w (Plücker coordinates): D =
// |w1.m2 + w2.m1| / |w1 x w2|. Each frame's kernel sum is then one vectorised pass over the
// other frames (MiMethod::kExact, quadratic in frames), or the passes of some frames over some
// references, both stratified draws over the recording, as many as the tolerance on the entropy's
// standard error asks (kSampled; mi_method.h).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "libtopo/mi_method.h"
#include "libtopo/rigid_fit.h"

namespace topo {

struct RigidMutualInformationOptions {
  MiMethod method = MiMethod::kSampled;
  SampledSumOptions sampled;  // with kSampled
  size_t min_common_frames = 10;
  double rotation_sigmas = 2.0;  // as the 2-D estimator's defaults
  double shift_sigmas = 0.6;
  double min_centre_bandwidth = 1e-6;     // length units
  double min_direction_bandwidth = 1e-3;  // radians
  bool jacobian = true;  // the Eq. 12 term
};

// Pose noise of a fitted track, from its marker residual and marker layout: the standard
// deviation of one pose's rotation angle (radians) and of its origin (length units).
struct PoseNoise {
  double angle = 0.0;
  double shift = 0.0;
};
PoseNoise RigidPoseNoise(const RigidTrack& track);

// d²(g1, g2) above; both must turn (theta > 0).
double SharedCentreDistanceSq(const Eigen::Isometry3d& g1, const Eigen::Isometry3d& g2);

// H(xi) of a set of motions (each against the first frame) under the kernel above, given the
// noise of one motion; leave-one-out (Eq. 13). Requires at least 2 motions.
double RigidMotionEntropy(const std::vector<Eigen::Isometry3d>& motions, const PoseNoise& noise,
                          const RigidMutualInformationOptions& options = {});

// I(M_i; M_j) = H(xi_j) - H(xi_j|i) (Eqs. 10-11), averaged over both directions: motions from the
// first frame in the world (Eq. 15) and in the other segment's frame (Eq. 16). Pairs with fewer
// than min_common_frames common frames get the matrix's lowest value minus 1. Zero diagonal.
Eigen::MatrixXd RigidMutualInformationMatrix(const std::vector<RigidTrack>& tracks,
                                             const RigidMutualInformationOptions& options = {});

}  // namespace topo
