#include "libtopo/scaled_twist.h"

#include <cassert>
#include <cmath>

namespace topo {

ScaledTwist ToScaledTwist(const Xi& xi, const TwistTolerance& tolerance) {
  const double v_x = xi[0], v_y = xi[1], omega = xi[2], c = xi[3];
  const double rotation_scale_sq = omega * omega + c * c;
  ScaledTwist tau;
  if (std::sqrt(rotation_scale_sq) > tolerance.rotation) {
    // Eq. 4: theta = |(omega~, c~)|, and the centre u from inverting Eq. 3.
    tau.kind = MotionKind::kRotationScale;
    tau.theta = std::sqrt(rotation_scale_sq);
    tau.u = Eigen::Vector2d(-c * v_x - omega * v_y, omega * v_x - c * v_y) / rotation_scale_sq;
    tau.omega = omega / tau.theta;
    tau.c = c / tau.theta;
    return tau;
  }
  Eigen::Vector2d displacement(v_x, v_y);
  if (tolerance.rotation > 0.0 || tolerance.shift > 0.0) {
    displacement = Exp(xi) * tolerance.reference - tolerance.reference;
  }
  const double length = displacement.norm();
  if (length <= tolerance.shift) return tau;  // identity
  // Eq. 5: theta = |v~|, u the unit direction.
  tau.kind = MotionKind::kTranslation;
  tau.theta = length;
  tau.u = displacement / length;
  return tau;
}

Xi ToXi(const ScaledTwist& tau) {
  switch (tau.kind) {
    case MotionKind::kIdentity:
      return Xi::Zero();
    case MotionKind::kTranslation:
      return {tau.theta * tau.u.x(), tau.theta * tau.u.y(), 0.0, 0.0};
    case MotionKind::kRotationScale: {
      // Eq. 3 with omega~ = theta omega, c~ = theta c.
      const double omega = tau.theta * tau.omega, c = tau.theta * tau.c;
      return {-c * tau.u.x() + omega * tau.u.y(), -omega * tau.u.x() - c * tau.u.y(), omega, c};
    }
  }
  return Xi::Zero();
}

double LogDetA(const ScaledTwist& tau) {
  assert(tau.kind != MotionKind::kIdentity);
  const double power = tau.kind == MotionKind::kRotationScale ? 3.0 : 1.0;
  return -power * std::log(tau.theta);
}

}  // namespace topo
