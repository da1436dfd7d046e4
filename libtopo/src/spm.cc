#include "libtopo/spm.h"

#include <cmath>
#include <complex>

namespace topo {
namespace {

using Complex = std::complex<double>;

// (e^z - 1) / z, continuous at z = 0 where it is 1; the series keeps precision for small |z|.
Complex ExpM1OverZ(Complex z) {
  if (std::abs(z) < 1e-5) return 1.0 + z / 2.0 + z * z / 6.0;
  return (std::exp(z) - 1.0) / z;
}

}  // namespace

Spm Spm::FromRotationScaleTranslation(double angle, double scale, const Eigen::Vector2d& t) {
  return {scale * std::cos(angle), scale * std::sin(angle), t.x(), t.y()};
}

double Spm::Scale() const { return std::hypot(a_, b_); }
double Spm::Angle() const { return std::atan2(b_, a_); }

Eigen::Matrix3d Spm::Matrix() const {
  Eigen::Matrix3d m;
  m << a_, -b_, e_, b_, a_, f_, 0, 0, 1;
  return m;
}

Eigen::Vector2d Spm::operator*(const Eigen::Vector2d& x) const {
  return {a_ * x.x() - b_ * x.y() + e_, b_ * x.x() + a_ * x.y() + f_};
}

Spm Spm::operator*(const Spm& rhs) const {
  const Eigen::Vector2d t = (*this) * rhs.Translation();
  return {a_ * rhs.a_ - b_ * rhs.b_, a_ * rhs.b_ + b_ * rhs.a_, t.x(), t.y()};
}

Spm Spm::Inverse() const {
  // Linear part (a + ib)^-1; translation -(a + ib)^-1 (e + if).
  const Complex inv = 1.0 / Complex(a_, b_);
  const Complex t = -inv * Complex(e_, f_);
  return {inv.real(), inv.imag(), t.real(), t.imag()};
}

// Eq. 2. In complex notation the generator is [[z, v], [0, 0]] with z = c~ + i omega~ and
// v = v~_x + i v~_y, so its exponential is [[e^z, (e^z - 1)/z v], [0, 1]].
Spm Exp(const Xi& xi) {
  const Complex z(xi[3], xi[2]);
  const Complex linear = std::exp(z);
  const Complex t = ExpM1OverZ(z) * Complex(xi[0], xi[1]);
  return {linear.real(), linear.imag(), t.real(), t.imag()};
}

Xi Log(const Spm& m) {
  const Complex z = std::log(Complex(m.a(), m.b()));  // principal branch: arg in (-pi, pi]
  const Complex v = Complex(m.e(), m.f()) / ExpM1OverZ(z);
  return {v.real(), v.imag(), z.imag(), z.real()};
}

}  // namespace topo
