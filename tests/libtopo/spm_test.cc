#include "libtopo/spm.h"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace topo {
namespace {

void ExpectSpmNear(const Spm& expected, const Spm& actual, double tolerance) {
  EXPECT_NEAR(expected.a(), actual.a(), tolerance);
  EXPECT_NEAR(expected.b(), actual.b(), tolerance);
  EXPECT_NEAR(expected.e(), actual.e(), tolerance);
  EXPECT_NEAR(expected.f(), actual.f(), tolerance);
}

TEST(Spm, MatrixHasTheFormOfEq1) {
  const Spm m(0.5, 0.25, 3.0, -2.0);
  Eigen::Matrix3d expected;
  expected << 0.5, -0.25, 3.0, 0.25, 0.5, -2.0, 0, 0, 1;
  EXPECT_TRUE(m.Matrix().isApprox(expected));
}

TEST(Spm, ComposeAndInverseAgreeWithMatrices) {
  const Spm a = Spm::FromRotationScaleTranslation(0.7, 1.3, {4.0, -1.0});
  const Spm b = Spm::FromRotationScaleTranslation(-2.1, 0.6, {-3.0, 8.0});
  EXPECT_TRUE((a * b).Matrix().isApprox(a.Matrix() * b.Matrix(), 1e-12));
  EXPECT_TRUE(a.Inverse().Matrix().isApprox(a.Matrix().inverse(), 1e-12));
  const Eigen::Vector2d x(2.0, 5.0);
  EXPECT_TRUE((a * x).isApprox((a.Matrix() * x.homogeneous()).head<2>(), 1e-12));
}

TEST(Spm, ExpOfZeroIsIdentity) {
  ExpectSpmNear(Spm::Identity(), Exp(Xi::Zero()), 0.0);
  EXPECT_EQ(Log(Spm::Identity()), Xi::Zero());
}

TEST(Spm, ExpOfPureTranslationTranslates) {
  ExpectSpmNear(Spm(1, 0, 3, -4), Exp(Xi(3, -4, 0, 0)), 1e-15);
}

TEST(Spm, ExpOfPureRotationRotatesAboutTheCentreOfEq3) {
  // Rotation by 0.8 rad about p: from Eq. 3 with c = 0, v = omega (p_y, -p_x).
  const Eigen::Vector2d p(2.0, -1.0);
  const double omega = 0.8;
  const Spm m = Exp(Xi(omega * p.y(), -omega * p.x(), omega, 0.0));
  EXPECT_NEAR(m.Angle(), omega, 1e-12);
  EXPECT_NEAR(m.Scale(), 1.0, 1e-12);
  EXPECT_TRUE((m * p).isApprox(p, 1e-12));  // the centre is fixed
}

TEST(Spm, ExpOfPureScaleScalesAboutTheCentreOfEq3) {
  const Eigen::Vector2d p(-3.0, 5.0);
  const double c = std::log(1.5);
  const Spm m = Exp(Xi(-c * p.x(), -c * p.y(), 0.0, c));
  EXPECT_NEAR(m.Scale(), 1.5, 1e-12);
  EXPECT_NEAR(m.Angle(), 0.0, 1e-12);
  EXPECT_TRUE((m * p).isApprox(p, 1e-12));
}

// Random motions of every kind: Log(Exp(xi)) = xi for rotations in (-pi, pi), and
// Exp(Log(M)) = M for any SPM.
TEST(Spm, ExpLogRoundTripForEveryKind) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const int kind = trial % 6;  // translation, rotation, scale, rot+scale, all, tiny
    Xi xi(10 * u(rng), 10 * u(rng), 3.0 * u(rng), 0.9 * u(rng));
    if (kind == 0) xi.tail<2>().setZero();
    if (kind == 1) xi[3] = 0.0;
    if (kind == 2) xi[2] = 0.0;
    if (kind == 3) xi.head<2>().setZero();
    if (kind == 5) xi *= 1e-7;
    const Xi back = Log(Exp(xi));
    ASSERT_TRUE(back.isApprox(xi, 1e-9) || (back - xi).norm() < 1e-12)
        << "kind " << kind << ": " << xi.transpose() << " -> " << back.transpose();
    const Spm m = Spm::FromRotationScaleTranslation(4.0 * u(rng), std::exp(u(rng)),
                                                    {50 * u(rng), 50 * u(rng)});
    ExpectSpmNear(m, Exp(Log(m)), 1e-9);
  }
}

TEST(Spm, LogTakesThePrincipalAngle) {
  const Spm m = Spm::FromRotationScaleTranslation(3.0 * std::numbers::pi / 2.0, 1.0, {0, 0});
  EXPECT_NEAR(Log(m)[2], -std::numbers::pi / 2.0, 1e-12);
}

}  // namespace
}  // namespace topo
