// The paper's Section 6 experiments, over many seeds.
#include <set>

#include <gtest/gtest.h>

#include "libtopo/spm_fit.h"
#include "libtopo/synthetic_body.h"
#include "libtopo/topology.h"

namespace topo {
namespace {

bool RecoversTrueTree(const SyntheticPreset& preset, std::uint64_t seed) {
  const SyntheticRecording rec = SimulatePreset(preset, seed);
  std::vector<PoseTrack> tracks;
  for (const auto& segment : rec.points) tracks.push_back(FitPoseTrack(segment));
  const Topology topology = RecoverTopology(tracks);
  std::set<std::pair<int, int>> truth, found;
  for (size_t s = 0; s < rec.body.segments.size(); ++s) {
    const int parent = rec.body.segments[s].parent;
    if (parent >= 0) truth.emplace(std::min<int>(parent, s), std::max<int>(parent, s));
  }
  for (const TopologyEdge& e : topology.edges) {
    found.emplace(std::min(e.parent, e.child), std::max(e.parent, e.child));
  }
  return truth == found;
}

int ExactTrees(const SyntheticPreset& preset, int seeds) {
  int exact = 0;
  for (int seed = 1; seed <= seeds; ++seed) exact += RecoversTrueTree(preset, seed);
  return exact;
}

TEST(SyntheticTopology, Chain3TrueTreeInAtLeast98Of100Seeds) {
  EXPECT_GE(ExactTrees({"chain3", 0, 0, 1.0}, 100), 98);
}

TEST(SyntheticTopology, Torso5TrueTreeInAtLeast98Of100Seeds) {
  EXPECT_GE(ExactTrees({"torso5", 0, 0, 1.0}, 100), 98);
}

TEST(SyntheticTopology, Random10Segments300FramesTrueTreeInAtLeast90Of100Seeds) {
  EXPECT_GE(ExactTrees({"random", 10, 300, 1.0}, 100), 90);
}

TEST(SyntheticTopology, NoiselessRandomBodiesAreAllRecovered) {
  EXPECT_EQ(ExactTrees({"random", 10, 300, 0.0}, 30), 30);
}

TEST(SyntheticTopology, PresetsKeepThePapersScale) {
  for (const char* name : {"chain3", "torso5", "random"}) {
    const SyntheticRecording rec = SimulatePreset({name, 10, 0, 1.0}, 5);
    for (const BodySegment& s : rec.body.segments) {
      EXPECT_GE(s.length, 40.0);
      EXPECT_LE(s.length, 120.0);
      EXPECT_GE(s.points.size(), 3u);
      EXPECT_LE(s.points.size(), 6u);
    }
  }
  EXPECT_EQ(SimulatePreset({"chain3", 0, 0, 1.0}, 1).points[0].frames.size(), 100u);
  EXPECT_EQ(SimulatePreset({"torso5", 0, 0, 1.0}, 1).points[0].frames.size(), 150u);
  EXPECT_EQ(SimulatePreset({"torso5", 0, 0, 1.0}, 1).body.segments.size(), 5u);
  EXPECT_THROW(SimulatePreset({"octopus", 0, 0, 1.0}, 1), std::invalid_argument);
}

TEST(SyntheticTopology, Chain3HasTheJointsOfFigure61) {
  const ArticulatedBody body = Chain3Body(1);
  ASSERT_EQ(body.segments.size(), 3u);
  EXPECT_EQ(body.segments[1].parent, 0);
  EXPECT_EQ(body.segments[1].joint, JointType::kRotational);
  EXPECT_EQ(body.segments[2].parent, 1);
  EXPECT_EQ(body.segments[2].joint, JointType::kPrismatic);
}

TEST(SyntheticTopology, SameSeedSameRecording) {
  const auto a = SimulatePreset({"torso5", 0, 0, 1.0}, 9);
  const auto b = SimulatePreset({"torso5", 0, 0, 1.0}, 9);
  const auto c = SimulatePreset({"torso5", 0, 0, 1.0}, 10);
  EXPECT_EQ(*a.points[3].frames[77][1], *b.points[3].frames[77][1]);
  EXPECT_NE(*a.points[3].frames[77][1], *c.points[3].frames[77][1]);
}

}  // namespace
}  // namespace topo
