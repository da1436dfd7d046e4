// Joint centres from 3-D rigid motion, and the joint-centre edge weight.
#include "libtopo/joint_centre.h"

#include <gtest/gtest.h>

#include "libtopo/topology.h"
#include "rigid_chain.h"

namespace {

TEST(FitJointCentre, FindsThePointFixedInBothFrames) {
  const auto tracks = topo_test::RigidChain(2, 200, 1);
  const auto joint = topo::FitJointCentre(tracks[0], tracks[1]);
  ASSERT_TRUE(joint);
  // Segment 1 hangs 300 along segment 0's x axis, at its own origin.
  // The solver's tiny ridge moves the centre by a few parts in 10^8 of the segment length.
  EXPECT_LT((joint->in_a - Eigen::Vector3d(300, 0, 0)).norm(), 1e-4);
  EXPECT_LT(joint->in_b.norm(), 1e-4);
  EXPECT_LT(joint->rms, 1e-4);
  EXPECT_GT(joint->rotation_rms, 0.1);
  EXPECT_EQ(joint->frames, 200u);
}

TEST(FitJointCentre, APairWithoutAJointLeavesAResidual) {
  const auto tracks = topo_test::RigidChain(3, 200, 2);
  const auto skipped = topo::FitJointCentre(tracks[0], tracks[2]);
  ASSERT_TRUE(skipped);
  EXPECT_GT(skipped->rms, 10.0);  // two joints 300 apart cannot act as one
}

TEST(FitJointCentre, NeedsEnoughCommonFrames) {
  auto tracks = topo_test::RigidChain(2, 40, 3);
  for (size_t t = 0; t < 40; ++t) (t % 2 == 0 ? tracks[0] : tracks[1]).poses[t].reset();
  EXPECT_FALSE(topo::FitJointCentre(tracks[0], tracks[1]));
}

// The joint weight ranks jointed pairs above the rest: the chain's tree, over many seeds, with
// pose noise.
TEST(JointWeights, RecoverRandomChains) {
  int exact = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto tracks = topo_test::RigidChain(6, 150, seed, 0.002);
    const topo::PairwiseJoints joints = topo::JointWeights(tracks);
    std::vector<std::string> names;
    for (const auto& t : tracks) names.push_back(t.name);
    const topo::Topology tree = topo::TreeFromWeights(names, joints.weight);
    bool all = true;
    for (const auto& e : tree.edges) all &= std::abs(e.parent - e.child) == 1;
    exact += all;
    EXPECT_NEAR(joints.weight(0, 1), joints.weight(1, 0), 1e-12);
  }
  EXPECT_GE(exact, 19);
}

TEST(JointWeights, PairsWithoutCommonFramesRankLowest) {
  auto tracks = topo_test::RigidChain(3, 60, 4);
  for (size_t t = 0; t < 60; ++t) (t < 30 ? tracks[0] : tracks[2]).poses[t].reset();
  const topo::PairwiseJoints joints = topo::JointWeights(tracks);
  EXPECT_LT(joints.weight(0, 2), joints.weight(0, 1));
  EXPECT_LT(joints.weight(0, 2), joints.weight(1, 2));
  EXPECT_EQ(joints.weight(0, 2), joints.weight.minCoeff());
}

}  // namespace
