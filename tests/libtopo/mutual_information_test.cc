#include "libtopo/mutual_information.h"

#include <set>

#include <gtest/gtest.h>

#include "libtopo/edge_alternatives.h"
#include "libtopo/spm_fit.h"
#include "libtopo/synthetic_body.h"
#include "libtopo/topology.h"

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

// The sampled sums against the exact ones on random 10-segment bodies over 4 000 frames: the
// same trees, and each MI within four of its standard errors (an MI is a difference of three
// entropies, each sampled to within the tolerance: sqrt(1/4 + 1/4 + 1) = 1.22 tolerances).
TEST(MutualInformation, SampledSumsKeepTheExactTreeOn4000Frames) {
  for (std::uint64_t seed = 301; seed <= 303; ++seed) {
    const SyntheticRecording rec = SimulatePreset({"random", 10, 4000, 1.0}, seed);
    std::vector<PoseTrack> tracks;
    for (const auto& segment : rec.points) tracks.push_back(FitPoseTrack(segment));
    MutualInformationOptions exact, sampled;
    exact.entropy.method = MiMethod::kExact;
    sampled.entropy.method = MiMethod::kSampled;
    const Eigen::MatrixXd mi_exact = MutualInformationMatrix(tracks, exact);
    const Eigen::MatrixXd mi_sampled = MutualInformationMatrix(tracks, sampled);
    EXPECT_LT((mi_exact - mi_sampled).cwiseAbs().maxCoeff(), 4.0 * 1.22 * sampled.entropy.sampled.tolerance)
        << "seed " << seed;
    std::vector<std::string> names;
    for (const auto& t : tracks) names.push_back(t.name);
    const auto edges = [](const Topology& t) {
      std::set<std::pair<int, int>> e;
      for (const auto& edge : t.edges) e.emplace(std::min(edge.parent, edge.child), std::max(edge.parent, edge.child));
      return e;
    };
    EXPECT_EQ(edges(TreeFromWeights(names, mi_exact)), edges(TreeFromWeights(names, mi_sampled))) << "seed " << seed;
  }
}

// Half-samples of the frames for the 2-D MI's edge alternatives: as many replicas as asked, the
// same for a seed, and in chain3 (seeds 1-20) the two joints outweigh the pair that is not one in
// nearly every replica.
TEST(MutualInformation, HalfSamplesKeepTheJointsAheadOfTheUnjointedPair) {
  BootstrapOptions options;
  options.replicas = 10;
  EXPECT_EQ(HalfSampleMutualInformation(Chain3Tracks(3, 1.0), {}, options).size(), 10u);
  EXPECT_EQ(HalfSampleMutualInformation(Chain3Tracks(3, 1.0), {}, options)[4],
            HalfSampleMutualInformation(Chain3Tracks(3, 1.0), {}, options)[4]);
  topo::BootstrapOptions first_seed = options;
  options.seed = 2;
  EXPECT_NE(HalfSampleMutualInformation(Chain3Tracks(3, 1.0), {}, options)[4],
            HalfSampleMutualInformation(Chain3Tracks(3, 1.0), {}, first_seed)[4]);
  // Progress is told after each replica, in order.
  std::vector<int> told;
  first_seed.progress = [&](int done, int total) {
    EXPECT_EQ(total, 10);
    told.push_back(done);
  };
  HalfSampleMutualInformation(Chain3Tracks(3, 1.0), {}, first_seed);
  EXPECT_EQ(told, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  int ordered = 0, replicas = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const Eigen::MatrixXd& mi : HalfSampleMutualInformation(Chain3Tracks(seed, 1.0), {}, options)) {
      ++replicas;
      if (mi(0, 1) > mi(0, 2) && mi(1, 2) > mi(0, 2)) ++ordered;
    }
  }
  EXPECT_GE(ordered, replicas * 9 / 10) << "of " << replicas << " replicas";
}

}  // namespace
}  // namespace topo
