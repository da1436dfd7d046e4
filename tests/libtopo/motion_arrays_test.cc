// The 3-D MI's per-frame steps over motion arrays against Eigen's isometries and quaternions.
#include "motion_arrays.h"

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "kernel_rows.h"
#include "rigid_chain.h"

namespace {

using topo::ArraysOf;
using topo::MotionArrays;

using topo_test::RandomPose;

Eigen::Isometry3d PoseAt(const MotionArrays& a, size_t k) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(a.w[k], a.x[k], a.y[k], a.z[k]).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(a.tx[k], a.ty[k], a.tz[k]);
  return pose;
}

// Motions since the first frame g_k g_0^-1 (Eq. 15), and relative ones (a_k^-1 b_k) (a_0^-1
// b_0)^-1 (Eq. 16), 1 000 frames of random poses (odd counts too, which leave a vector's tail).
TEST(MotionArrays, MotionsSinceTheFirstAreTheIsometryProducts) {
  std::mt19937_64 rng(3);
  for (const size_t n : {1UL, 7UL, 1000UL}) {
    std::vector<Eigen::Isometry3d> a, b;
    for (size_t k = 0; k < n; ++k) a.push_back(RandomPose(rng)), b.push_back(RandomPose(rng));
    MotionArrays since, relative;
    topo::MotionsSinceFirst(ArraysOf(a), since);
    topo::RelativeMotionsSinceFirst(ArraysOf(a), ArraysOf(b), relative);
    ASSERT_EQ(since.size(), n);
    ASSERT_EQ(relative.size(), n);
    const Eigen::Isometry3d first = a[0].inverse() * b[0];
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Isometry3d expected_since = a[k] * a[0].inverse();
      const Eigen::Isometry3d expected_relative = a[k].inverse() * b[k] * first.inverse();
      EXPECT_LT((PoseAt(since, k).matrix() - expected_since.matrix()).norm(), 1e-9) << k;
      EXPECT_LT((PoseAt(relative, k).matrix() - expected_relative.matrix()).norm(), 1e-9) << k;
    }
  }
}

// Turns made w >= 0 describe the same rotation; their half sine is sin(theta / 2) and the shift
// length |t|.
TEST(MotionArrays, CanonicalTurnsKeepTheRotationAndStateTheHalfSine) {
  std::mt19937_64 rng(4);
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 200; ++k) poses.push_back(RandomPose(rng));
  MotionArrays arrays = ArraysOf(poses);
  for (size_t k = 0; k < arrays.size(); k += 2) {  // every other one of the opposite sign
    arrays.w[k] = -arrays.w[k], arrays.x[k] = -arrays.x[k], arrays.y[k] = -arrays.y[k], arrays.z[k] = -arrays.z[k];
  }
  std::vector<double> half_sine(arrays.size()), shift_length(arrays.size());
  topo::CanonicalTurns(arrays, half_sine.data(), shift_length.data());
  int flipped = 0;
  for (size_t k = 0; k < arrays.size(); ++k) {
    EXPECT_GE(arrays.w[k], 0.0);
    EXPECT_LT((PoseAt(arrays, k).matrix() - poses[k].matrix()).norm(), 1e-9);
    const double theta = Eigen::AngleAxisd(poses[k].linear()).angle();
    EXPECT_NEAR(half_sine[k], std::sin(theta / 2.0), 1e-12);
    EXPECT_NEAR(shift_length[k], poses[k].translation().norm(), 1e-9);
    flipped += arrays.w[k] != Eigen::Quaterniond(poses[k].linear()).w() ? 1 : 0;
  }
  EXPECT_GT(flipped, 0);
}

// The features describe each motion's screw axis: its direction, the axis point nearest the
// centre (fixed by the rotation, up to the slide along the axis), its moment and the slide.
TEST(MotionArrays, AxisLineFeaturesAreEachMotionsScrewAxis) {
  std::mt19937_64 rng(5);
  std::vector<Eigen::Isometry3d> motions;
  for (int k = 0; k < 100; ++k) motions.push_back(RandomPose(rng));
  MotionArrays arrays = ArraysOf(motions);
  std::vector<double> half_sine(arrays.size()), shift_length(arrays.size());
  topo::CanonicalTurns(arrays, half_sine.data(), shift_length.data());
  const std::array<double, 3> centre{10.0, -20.0, 30.0};
  std::vector<std::vector<double>> features(topo::kAxisLineFeatures, std::vector<double>(arrays.size()));
  std::vector<double> px(arrays.size()), py(arrays.size()), pz(arrays.size());
  topo::NearestAxisPoints(arrays, half_sine.data(), px.data(), py.data(), pz.data());
  features[6] = px, features[7] = py, features[8] = pz;  // where AxisLineFeatures finds them
  std::array<double*, topo::kAxisLineFeatures> columns;
  for (int c = 0; c < topo::kAxisLineFeatures; ++c) columns[c] = features[c].data();
  topo::AxisLineFeatures(arrays, half_sine.data(), centre.data(), columns.data());
  const Eigen::Vector3d c(centre[0], centre[1], centre[2]);
  for (size_t k = 0; k < arrays.size(); ++k) {
    const Eigen::Isometry3d& g = motions[k];
    const Eigen::Vector3d w(features[0][k], features[1][k], features[2][k]);
    const Eigen::Vector3d m(features[3][k], features[4][k], features[5][k]);
    const Eigen::Vector3d p(features[6][k], features[7][k], features[8][k]);
    const Eigen::AngleAxisd turn(g.linear());
    EXPECT_NEAR(std::abs(w.dot(turn.axis())), 1.0, 1e-9);
    // g moves an axis point only along the axis, by the slide w.t.
    const double slide = w.dot(g.translation());
    EXPECT_LT((g * (p + c) - (p + c) - slide * w).norm(), 1e-6) << k;
    const Eigen::Vector3d nearest_origin(px[k], py[k], pz[k]);
    EXPECT_LT((g * nearest_origin - nearest_origin - slide * w).norm(), 1e-6);
    EXPECT_NEAR(p.dot(w), 0.0, 1e-9);  // nearest the centre
    EXPECT_LT((m - p.cross(w)).norm(), 1e-9);
    EXPECT_NEAR(features[9][k], p.squaredNorm(), 1e-6);
    EXPECT_NEAR(features[10][k], std::pow(slide / (2.0 * std::sin(turn.angle() / 2.0)), 2), 1e-6);
  }
}

}  // namespace
