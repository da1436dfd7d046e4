#include "libtopo/mutual_information.h"

#include <gtest/gtest.h>

#include "libtopo/spm_fit.h"
#include "libtopo/synthetic_body.h"

namespace topo {
namespace {

std::vector<PoseTrack> Chain3Tracks(std::uint64_t seed, double noise) {
  SyntheticPreset preset{"chain3", 0, 0, noise};
  const SyntheticRecording rec = SimulatePreset(preset, seed);
  std::vector<PoseTrack> tracks;
  for (const auto& segment : rec.points) tracks.push_back(FitPoseTrack(segment));
  return tracks;
}

TEST(MutualInformation, MatrixIsSymmetricWithZeroDiagonal) {
  const Eigen::MatrixXd mi = MutualInformationMatrix(Chain3Tracks(1, 1.0));
  ASSERT_EQ(mi.rows(), 3);
  EXPECT_TRUE(mi.isApprox(mi.transpose()));
  EXPECT_EQ(mi.diagonal(), Eigen::Vector3d::Zero());
}

TEST(MutualInformation, JointedPairsShareMoreThanTheUnjointedPair) {
  int ordered = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Eigen::MatrixXd mi = MutualInformationMatrix(Chain3Tracks(seed, 1.0));
    // S1-S2 and S2-S3 are joints; S1-S3 is not.
    if (mi(0, 1) > mi(0, 2) && mi(1, 2) > mi(0, 2)) ++ordered;
  }
  EXPECT_GE(ordered, 19) << "of 20 seeds";
}

TEST(MutualInformation, IsThePairwiseValueOfTheMatrix) {
  const auto tracks = Chain3Tracks(2, 1.0);
  const Eigen::MatrixXd mi = MutualInformationMatrix(tracks);
  EXPECT_DOUBLE_EQ(mi(0, 2), MutualInformation(tracks[0], tracks[2]));
  EXPECT_DOUBLE_EQ(mi(0, 2), MutualInformation(tracks[2], tracks[0]));
}

TEST(MutualInformation, UsesOnlyFramesBothSegmentsHave) {
  auto tracks = Chain3Tracks(3, 1.0);
  const double full = MutualInformation(tracks[0], tracks[1]);
  // Knock out every other frame of S2: the MI is estimated from the remaining half, and stays
  // that of a joint.
  for (size_t t = 1; t < tracks[1].poses.size(); t += 2) tracks[1].poses[t].reset();
  const double half = MutualInformation(tracks[0], tracks[1]);
  EXPECT_NE(full, half);
  EXPECT_GT(half, MutualInformation(tracks[0], tracks[2]));
  // Too few common frames: no evidence, weight 0.
  for (auto& pose : tracks[1].poses) pose.reset();
  EXPECT_EQ(MutualInformation(tracks[0], tracks[1]), 0.0);
}

}  // namespace
}  // namespace topo
