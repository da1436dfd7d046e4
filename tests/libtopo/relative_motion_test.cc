#include "libtopo/relative_motion.h"

#include <random>

#include <gtest/gtest.h>

#include "libtopo/scaled_twist.h"

namespace topo {
namespace {

Spm RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Spm::FromRotationScaleTranslation(3.0 * u(rng), std::exp(0.3 * u(rng)),
                                           {300 * u(rng), 200 * u(rng)});
}

bool Near(const Spm& a, const Spm& b) { return a.Matrix().isApprox(b.Matrix(), 1e-9); }

TEST(RelativeMotion, Eq15ComposesBackToThePose) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    const Spm p_t1 = RandomPose(rng), p_t = RandomPose(rng);
    EXPECT_TRUE(Near(MotionSinceFrame(p_t, p_t1) * p_t1, p_t));
  }
}

TEST(RelativeMotion, Eq16ComposesBackToTheAbsoluteMotion) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Spm p1_t1 = RandomPose(rng), p2_t1 = RandomPose(rng);
    const Spm p1_t = RandomPose(rng), p2_t = RandomPose(rng);
    const Spm m_rel = RelativeMotionSinceFrame(p1_t, p2_t, p1_t1, p2_t1);
    // P_2^t = P_1^t M_{2|1} P_{2|1}^{t1}
    EXPECT_TRUE(Near(p1_t * m_rel * RelativePose(p1_t1, p2_t1), p2_t));
    // M_2 = M_1 (P_1^{t1} M_{2|1} P_1^{t1 -1}): s2's motion is s1's and the relative one.
    EXPECT_TRUE(Near(MotionSinceFrame(p2_t, p2_t1),
                     MotionSinceFrame(p1_t, p1_t1) * p1_t1 * m_rel * p1_t1.Inverse()));
  }
}

TEST(RelativeMotion, ChildOfARotationalJointRotatesAboutTheJointInTheParentsFrame) {
  std::mt19937_64 rng(3);
  const Eigen::Vector2d joint(40.0, 5.0);  // in the parent's frame
  const Spm child_in_parent_t1 =
      Spm::FromRotationScaleTranslation(0.3, 1.0, joint) *
      Spm::FromRotationScaleTranslation(0.0, 1.0, {-10.0, 0.0});
  for (int trial = 0; trial < 50; ++trial) {
    const double angle = 0.1 + trial * 0.02;
    const Spm child_in_parent_t = Spm::FromRotationScaleTranslation(0.3 + angle, 1.0, joint) *
                                  Spm::FromRotationScaleTranslation(0.0, 1.0, {-10.0, 0.0});
    const Spm p1_t1 = RandomPose(rng), p1_t = RandomPose(rng);
    const Spm m = RelativeMotionSinceFrame(p1_t, p1_t * child_in_parent_t, p1_t1,
                                           p1_t1 * child_in_parent_t1);
    const ScaledTwist tau = ToScaledTwist(Log(m));
    ASSERT_EQ(tau.kind, MotionKind::kRotationScale);
    EXPECT_NEAR(tau.theta, angle, 1e-9);
    EXPECT_LT((tau.u - joint).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace topo
