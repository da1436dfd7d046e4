// The 2-D Scaled Prismatic Model (Taycher et al. 2002, Section 3): rotation, uniform scale and
// translation in the image plane, and its exponential coordinates.
#pragma once

#include <Eigen/Core>

namespace topo {

// Exponential coordinates xi = theta (v_x, v_y, omega, c) of Eq. 2, stored with theta folded in:
// (v~_x, v~_y, omega~, c~).
using Xi = Eigen::Vector4d;

// An SPM transformation (Eq. 1):
//       | a  -b  e |
//   M = | b   a  f |
//       | 0   0  1 |
// The linear part is the complex number a + ib (scale |a+ib|, rotation arg(a+ib)).
class Spm {
 public:
  Spm() = default;  // the identity
  Spm(double a, double b, double e, double f) : a_(a), b_(b), e_(e), f_(f) {}

  static Spm Identity() { return {}; }
  // Rotation by angle radians and scaling by scale about the origin, then translation by t.
  static Spm FromRotationScaleTranslation(double angle, double scale, const Eigen::Vector2d& t);

  double a() const { return a_; }
  double b() const { return b_; }
  double e() const { return e_; }
  double f() const { return f_; }
  double Scale() const;
  double Angle() const;
  Eigen::Vector2d Translation() const { return {e_, f_}; }
  Eigen::Matrix3d Matrix() const;

  Eigen::Vector2d operator*(const Eigen::Vector2d& x) const;
  Spm operator*(const Spm& rhs) const;
  // Requires a non-zero scale.
  Spm Inverse() const;

 private:
  double a_ = 1.0, b_ = 0.0, e_ = 0.0, f_ = 0.0;
};

// M = exp(xi^) of Eq. 2, in closed form.
Spm Exp(const Xi& xi);
// The principal logarithm: the xi with rotation angle omega~ in (-pi, pi] and Exp(xi) == M.
// Requires a non-zero scale.
Xi Log(const Spm& m);

}  // namespace topo
