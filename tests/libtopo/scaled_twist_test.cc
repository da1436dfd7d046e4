#include "libtopo/scaled_twist.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace topo {
namespace {

TEST(ScaledTwist, RotationAboutAPointHasThatCentre) {
  // Rotation by 0.5 rad about (3, -2): v = omega (p_y, -p_x) (Eq. 3, c = 0).
  const ScaledTwist tau = ToScaledTwist(Xi(0.5 * -2.0, -0.5 * 3.0, 0.5, 0.0));
  EXPECT_EQ(tau.kind, MotionKind::kRotationScale);
  EXPECT_NEAR(tau.theta, 0.5, 1e-12);
  EXPECT_NEAR(tau.u.x(), 3.0, 1e-12);
  EXPECT_NEAR(tau.u.y(), -2.0, 1e-12);
  EXPECT_NEAR(tau.omega, 1.0, 1e-12);
  EXPECT_NEAR(tau.c, 0.0, 1e-12);
}

TEST(ScaledTwist, CentreIsTheFixedPointOfTheMotion) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Xi xi(20 * u(rng), 20 * u(rng), 2 * u(rng), 0.5 * u(rng));
    const ScaledTwist tau = ToScaledTwist(xi);
    ASSERT_EQ(tau.kind, MotionKind::kRotationScale);
    EXPECT_NEAR(tau.omega * tau.omega + tau.c * tau.c, 1.0, 1e-12);  // Eq. 4's normalisation
    EXPECT_LT((Exp(xi) * tau.u - tau.u).norm(), 1e-9 * (1.0 + tau.u.norm()));
  }
}

TEST(ScaledTwist, PureTranslationUsesEq5) {
  const ScaledTwist tau = ToScaledTwist(Xi(3.0, 4.0, 0.0, 0.0));
  EXPECT_EQ(tau.kind, MotionKind::kTranslation);
  EXPECT_DOUBLE_EQ(tau.theta, 5.0);
  EXPECT_NEAR(tau.u.x(), 0.6, 1e-15);
  EXPECT_NEAR(tau.u.y(), 0.8, 1e-15);
  EXPECT_EQ(tau.omega, 0.0);
  EXPECT_EQ(tau.c, 0.0);
}

TEST(ScaledTwist, IdentityIsReportedAsZero) {
  const ScaledTwist tau = ToScaledTwist(Xi::Zero());
  EXPECT_EQ(tau.kind, MotionKind::kIdentity);
  EXPECT_EQ(tau.theta, 0.0);
  EXPECT_EQ(tau.u, Eigen::Vector2d::Zero());
}

TEST(ScaledTwist, ToleranceTurnsNoiseIntoTranslationOrIdentity) {
  TwistTolerance tolerance{0.01, 0.5, {10.0, 0.0}};
  // A 0.001 rad wobble with a 3-unit slide: a translation along the slide.
  const ScaledTwist slide = ToScaledTwist(Xi(0.0, 3.0, 0.001, 0.0), tolerance);
  EXPECT_EQ(slide.kind, MotionKind::kTranslation);
  EXPECT_NEAR(slide.u.y(), 1.0, 1e-3);
  // The same wobble alone moves the reference point by 0.01: the identity.
  EXPECT_EQ(ToScaledTwist(Xi(0.0, 0.0, 0.001, 0.0), tolerance).kind, MotionKind::kIdentity);
  // A rotation above the tolerance stays one.
  EXPECT_EQ(ToScaledTwist(Xi(0.0, 0.0, 0.05, 0.0), tolerance).kind, MotionKind::kRotationScale);
}

TEST(ScaledTwist, XiRoundTripForEveryKind) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 600; ++trial) {
    Xi xi(30 * u(rng), 30 * u(rng), 3 * u(rng), 0.8 * u(rng));
    if (trial % 3 == 0) xi.tail<2>().setZero();  // translation
    if (trial % 3 == 1) xi[3] = 0.0;             // pure rotation
    const Xi back = ToXi(ToScaledTwist(xi));
    EXPECT_TRUE(back.isApprox(xi, 1e-10)) << xi.transpose() << " -> " << back.transpose();
  }
  EXPECT_EQ(ToXi(ToScaledTwist(Xi::Zero())), Xi::Zero());
}

// The coordinates tau lives in: (theta, u_x, u_y, atan2(c, omega)) for rotation/scale (omega^2 +
// c^2 = 1 leaves one angle), (theta, atan2(u_y, u_x)) for translation.
Eigen::Vector4d RotationCoordinates(const Xi& xi) {
  const ScaledTwist tau = ToScaledTwist(xi);
  return {tau.theta, tau.u.x(), tau.u.y(), std::atan2(tau.c, tau.omega)};
}

TEST(ScaledTwist, LogDetAMatchesFiniteDifferenceJacobianForRotation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Xi xi(10 * u(rng), 10 * u(rng), 1.5 * u(rng), 0.5 * u(rng));
    Eigen::Matrix4d jacobian;
    const double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      Xi plus = xi, minus = xi;
      plus[k] += h;
      minus[k] -= h;
      jacobian.col(k) = (RotationCoordinates(plus) - RotationCoordinates(minus)) / (2 * h);
    }
    const double expected = LogDetA(ToScaledTwist(xi));
    EXPECT_NEAR(std::log(std::abs(jacobian.determinant())), expected, 1e-5)
        << "theta " << ToScaledTwist(xi).theta;
  }
}

TEST(ScaledTwist, LogDetAMatchesFiniteDifferenceJacobianForTranslation) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto coordinates = [](const Eigen::Vector2d& v) {
    const ScaledTwist tau = ToScaledTwist(Xi(v.x(), v.y(), 0.0, 0.0));
    return Eigen::Vector2d(tau.theta, std::atan2(tau.u.y(), tau.u.x()));
  };
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector2d v(20 * u(rng), 20 * u(rng));
    Eigen::Matrix2d jacobian;
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d plus = v, minus = v;
      plus[k] += h;
      minus[k] -= h;
      jacobian.col(k) = (coordinates(plus) - coordinates(minus)) / (2 * h);
    }
    const double expected = LogDetA(ToScaledTwist(Xi(v.x(), v.y(), 0.0, 0.0)));
    EXPECT_NEAR(std::log(std::abs(jacobian.determinant())), expected, 1e-6);
  }
}

}  // namespace
}  // namespace topo
