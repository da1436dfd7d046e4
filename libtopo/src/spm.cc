#include "libtopo/spm.h"

#include <cmath>
#include <complex>

namespace topo {
namespace {

using Complex = std::complex<double>;

// p / q written out: std::complex's division (__divdc3) and log (clog, whose x² + y² - 1 sorts
// its terms with qsort) guard against infinities no pose has, and took a quarter of the 2-D
// MI's time.
Complex Divide(Complex p, Complex q) { return p * std::conj(q) / std::norm(q); }

// (e^z - 1) / z, continuous at z = 0 where it is 1; the series keeps precision for small |z|.
Complex ExpM1OverZ(Complex z) {
  if (std::norm(z) < 1e-10) return 1.0 + z / 2.0 + z * z / 6.0;
  return Divide(std::exp(z) - 1.0, z);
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
  const Complex inv = Divide(1.0, Complex(a_, b_));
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
  // The principal branch, arg in (-pi, pi]; log |a + ib| as log1p(a² + b² - 1), which keeps the
  // precision of a scale near 1.
  const double a = m.a(), b = m.b();
  const Complex z(0.5 * std::log1p((a - 1.0) * (a + 1.0) + b * b), std::atan2(b, a));
  // (e^z - 1) / z with e^z = a + ib itself, where the series is not needed.
  const Complex expm1_over_z = std::norm(z) < 1e-10 ? ExpM1OverZ(z) : Divide(Complex(a - 1.0, b), z);
  const Complex v = Divide(Complex(m.e(), m.f()), expm1_over_z);
  return {v.real(), v.imag(), z.imag(), z.real()};
}

}  // namespace topo
