// Scaled twists (Taycher et al. 2002, Eqs. 3-6): an SPM motion split into its kind, its amount
// theta, and its "spatial" part u (centre of rotation/expansion, or direction of translation).
#pragma once

#include <Eigen/Core>

#include "libtopo/spm.h"

namespace topo {

enum class MotionKind {
  kIdentity,       // theta = 0: reported as tau_I = 0
  kRotationScale,  // (omega, c) != 0: u is the centre of rotation/expansion, omega^2 + c^2 = 1
  kTranslation,    // omega = c = 0: u is the unit direction of translation
};

// tau = (theta, u_x, u_y, omega, c).
struct ScaledTwist {
  MotionKind kind = MotionKind::kIdentity;
  double theta = 0.0;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  double omega = 0.0;
  double c = 0.0;
};

// How far from zero a motion's parts must be to count, for motions measured with noise.
// The defaults (zero) are the paper's exact conditions.
struct TwistTolerance {
  // |(omega~, c~)| at or below this is no rotation or scale (radians).
  double rotation = 0.0;
  // Without rotation or scale, a displacement of `reference` at or below this is the identity.
  double shift = 0.0;
  // The point whose displacement tells a translation from the identity.
  Eigen::Vector2d reference = Eigen::Vector2d::Zero();
};

// Eq. 4 (rotation/scale) or Eq. 5 (pure translation) applied to xi = (v~_x, v~_y, omega~, c~).
// With a tolerance, a translation's direction and amount are those of `reference`'s displacement.
ScaledTwist ToScaledTwist(const Xi& xi, const TwistTolerance& tolerance = {});

// The inverse of Eqs. 4-5 (Eq. 3 for rotation/scale).
Xi ToXi(const ScaledTwist& tau);

// log det(A) of Eq. 6: -3 log theta for rotation/scale, -log theta for translation.
// Requires a non-identity tau.
double LogDetA(const ScaledTwist& tau);

}  // namespace topo
