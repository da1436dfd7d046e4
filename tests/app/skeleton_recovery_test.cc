// The main job on the shared recordings: labelled markers -> the anatomical tree -> a BVH whose
// forward kinematics follows the recovered joints; BVH clips -> their own hierarchy.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "../test_names.h"
#include "libtopo/joint_centre.h"
#include "libtopo/known_motion.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_mutual_information.h"
#include "libtopo/topology.h"
#include "mocap_io/bvh.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "pipeline/marker_topology.h"
#include "pipeline/rigid_bodies.h"

namespace {

using Edge = std::set<std::string>;

// The anatomical tree over the 15 segments of the marker sets.
std::set<Edge> AnatomicalTree() {
  std::set<Edge> tree{{"Pelvis", "Thorax"}, {"Thorax", "Head"}};
  for (const std::string side : {"_L", "_R"}) {
    tree.insert({"Thorax", "UpperArm" + side});
    tree.insert({"UpperArm" + side, "Forearm" + side});
    tree.insert({"Forearm" + side, "Hand" + side});
    tree.insert({"Pelvis", "Thigh" + side});
    tree.insert({"Thigh" + side, "Shank" + side});
    tree.insert({"Shank" + side, "Foot" + side});
  }
  return tree;
}

struct Recovered {
  std::vector<topo::RigidTrack> tracks;
  topo::Topology topology;
};

Recovered RecoverFromMarkers(const std::string& path, const std::string& markerset) {
  const mocap::LoadedRecording loaded = mocap::LoadRecording(path);
  const auto resolved = mocap::ResolveSegments(mocap::SegmentMapPreset(markerset), loaded.recording);
  pipeline::MarkerTopology r = pipeline::RecoverMarkerTopology(loaded.recording, resolved);
  return {std::move(r.tracks), std::move(r.topology)};
}

std::set<Edge> Edges(const topo::Topology& t) {
  std::set<Edge> edges;
  for (const auto& e : t.edges) edges.insert({t.segments[e.parent], t.segments[e.child]});
  return edges;
}

// The anatomical edges between the segments a recording has.
std::set<Edge> ExpectedOver(const std::vector<std::string>& segments) {
  const std::set<std::string> present(segments.begin(), segments.end());
  std::set<Edge> expected;
  for (const Edge& e : AnatomicalTree()) {
    if (std::all_of(e.begin(), e.end(), [&](const std::string& s) { return present.count(s); })) {
      expected.insert(e);
    }
  }
  return expected;
}

struct MarkerCase {
  const char* file;
  const char* markerset;
};
void PrintTo(const MarkerCase& c, std::ostream* out) { *out << c.file << " (" << c.markerset << ")"; }
class AnatomicalTopology : public ::testing::TestWithParam<MarkerCase> {};

TEST_P(AnatomicalTopology, RecoversTheAnatomicalTree) {
  REQUIRE_SHARED_DATA(shared);
  const Recovered r = RecoverFromMarkers((shared / "samples" / GetParam().file).string(), GetParam().markerset);
  const std::set<Edge> expected = ExpectedOver(r.topology.segments);
  ASSERT_EQ(expected.size() + 1, r.topology.segments.size()) << "the segments present form the tree";
  EXPECT_EQ(Edges(r.topology), expected);
  EXPECT_EQ(r.topology.segments[r.topology.root], "Pelvis");
}

INSTANTIATE_TEST_SUITE_P(
    Shared, AnatomicalTopology,
    ::testing::Values(MarkerCase{"trc/MOTEK/ballet_reduced.trc", "cmu41"},
                      MarkerCase{"cmu/01_01.c3d", "cmu41"},
                      MarkerCase{"c3d/PiG/PiG_Motion-FlatFoot-Full.c3d", "plugin-gait"},
                      MarkerCase{"c3d/PiG/PiG_Motion-FlatFoot-Hole.c3d", "plugin-gait"},
                      MarkerCase{"c3d/PiG/PiG_Motion3_FF.c3d", "plugin-gait"}),
    [](const auto& info) { return testing_names::FileStem(info.param.file); });

// The paper's MI carried to 3-D (--weights mi) on the same recordings: what it gets now, below
// the joint weight. Measured: 49 of 62 edges over the five, no tree exact; the misses are hips
// and shoulders, where limbs swing a lot in the world and so share much with everything.
TEST(AnatomicalTopology, RigidMutualInformationGetsMostEdges) {
  REQUIRE_SHARED_DATA(shared);
  size_t right = 0, total = 0;
  for (const MarkerCase& c : {MarkerCase{"trc/MOTEK/ballet_reduced.trc", "cmu41"}, MarkerCase{"cmu/01_01.c3d", "cmu41"},
                              MarkerCase{"c3d/PiG/PiG_Motion-FlatFoot-Full.c3d", "plugin-gait"},
                              MarkerCase{"c3d/PiG/PiG_Motion-FlatFoot-Hole.c3d", "plugin-gait"},
                              MarkerCase{"c3d/PiG/PiG_Motion3_FF.c3d", "plugin-gait"}}) {
    const Recovered r = RecoverFromMarkers((shared / "samples" / c.file).string(), c.markerset);
    const topo::Topology tree =
        topo::TreeFromWeights(r.topology.segments, topo::RigidMutualInformationMatrix(r.tracks));
    const std::set<Edge> expected = ExpectedOver(r.topology.segments);
    for (const Edge& e : Edges(tree)) right += expected.count(e);
    total += expected.size();
  }
  EXPECT_EQ(total, 62u);
  EXPECT_GE(right, 47u);
}

TEST(SkeletonExport, BvhFollowsTheJointChainWithConstantBones) {
  REQUIRE_SHARED_DATA(shared);
  const Recovered r = RecoverFromMarkers((shared / "samples/trc/MOTEK/ballet_reduced.trc").string(), "cmu41");
  std::vector<topo::DirectedEdge> edges;
  for (const auto& e : r.topology.edges) edges.push_back({e.parent, e.child});
  const topo::RecoveredSkeleton skeleton = topo::BuildSkeleton(r.tracks, edges, r.topology.root);
  const mocap::Skeleton bvh = pipeline::ToBvhSkeleton(skeleton, 1.0 / 30.0);
  // Read back through our own writer and reader: the same hierarchy.
  std::ostringstream out;
  mocap::WriteBvh(out, bvh);
  const mocap::Skeleton back = mocap::ParseBvh(out.str(), "skeleton.bvh");
  ASSERT_EQ(back.joints.size(), skeleton.names.size());
  std::vector<int> in_back(skeleton.names.size());
  for (size_t s = 0; s < skeleton.names.size(); ++s) {
    in_back[s] = back.Find(skeleton.names[s]);
    ASSERT_GE(in_back[s], 0) << skeleton.names[s];
    const int parent = back.joints[in_back[s]].parent;
    EXPECT_EQ(parent < 0 ? "" : back.joints[parent].name,
              skeleton.parent[s] < 0 ? "" : skeleton.names[skeleton.parent[s]]);
  }
  EXPECT_EQ(back.num_frames, 100u);
  // Forward kinematics puts every joint on the recovered chain, in every frame, within 1 mm.
  double worst = 0.0;
  for (size_t t = 0; t < back.num_frames; ++t) {
    const auto global = mocap::GlobalPoses(back, t);
    const auto chain = topo::JointPositions(skeleton, t);
    for (size_t s = 0; s < chain.size(); ++s) {
      worst = std::max(worst, (global[in_back[s]].translation() - chain[s]).norm());
    }
  }
  EXPECT_LT(worst, 1.0);
  // And the chain stays near what each joint's own segments say: a few marker-noise widths.
  const topo::JointChainSummary summary = topo::SummariseJointChain(skeleton, r.tracks);
  EXPECT_EQ(summary.deviation_rms[0], 0.0);  // the root's joint is its own origin
  for (size_t s = 1; s < skeleton.names.size(); ++s) {
    EXPECT_LT(summary.deviation_rms[s], 60.0) << skeleton.names[s];
    EXPECT_GT(summary.deviation_rms[s], 0.0) << skeleton.names[s];  // noisy centres: never exact
  }
  // The mean chained position is the mean over frames of JointPositions.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t t = 0; t < back.num_frames; ++t) mean += topo::JointPositions(skeleton, t)[3];
  EXPECT_LT((mean / static_cast<double>(back.num_frames) - summary.mean_position[3]).norm(), 1e-9);
}

// BVH clips: the joints' known rigid motion gives back the file's own hierarchy.
class BvhTopology : public ::testing::TestWithParam<const char*> {};

// The recovered tree's edges and the file's own (after the ground root and merges), under the
// 3-D MI (the default for BVH input) or the joint weight.
std::pair<std::set<Edge>, std::set<Edge>> RecoveredAndTrue(const std::filesystem::path& file, bool mi) {
  const mocap::Skeleton skeleton = mocap::ReadBvh(file.string());
  const topo::PreparedBodies bodies = topo::PrepareKnownMotion(pipeline::KnownBodies(skeleton));
  std::vector<std::string> names;
  for (const auto& t : bodies.tracks) names.push_back(t.name);
  const Eigen::MatrixXd weights =
      mi ? topo::RigidMutualInformationMatrix(bodies.tracks) : topo::JointWeights(bodies.tracks).weight;
  const topo::Topology topology = topo::TreeFromWeights(names, weights);
  std::set<Edge> truth;
  for (size_t s = 0; s < names.size(); ++s) {
    if (bodies.file_parent[s] >= 0) truth.insert({names[bodies.file_parent[s]], names[s]});
  }
  return {Edges(topology), truth};
}

TEST_P(BvhTopology, RecoversTheFilesOwnHierarchy) {
  REQUIRE_SHARED_DATA(shared);
  for (const bool mi : {true, false}) {
    const auto [recovered, truth] = RecoveredAndTrue(shared / "samples" / GetParam(), mi);
    EXPECT_EQ(recovered, truth) << (mi ? "mi" : "joint");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shared, BvhTopology,
    ::testing::Values("bvh/bandai/dataset-1_dance-short_normal_001.bvh",
                      "bvh/bandai/dataset-1_kick_normal_001.bvh",
                      "bvh/bandai/dataset-1_punch_normal_001.bvh",
                      "bvh/bandai/dataset-1_run_normal_001.bvh",
                      "bvh/bandai/dataset-1_walk_normal_001.bvh",
                      "bvh/bandai/dataset-1_walk_normal_002.bvh"),
    [](const auto& info) { return testing_names::FileStem(info.param); });

// Not yet the whole tree. In this clip the forearm turns against the upper arm almost only about
// its own long axis, so the wrist is as fixed in the upper arm as the elbow is and the motion
// cannot tell upper arm-hand from upper arm-forearm; the joint weight also swaps the chest's two
// spine joints. Floors on what is recovered now (MI 24 of 26 edges, joint 23).
TEST(BvhTopology, Cmu0101RecoversMostOfItsHierarchy) {
  REQUIRE_SHARED_DATA(shared);
  for (const bool mi : {true, false}) {
    const auto [recovered, truth] = RecoveredAndTrue(shared / "samples/cmu/01_01.bvh", mi);
    size_t correct = 0;
    for (const Edge& e : truth) correct += recovered.count(e);
    EXPECT_EQ(truth.size(), 26u);
    EXPECT_GE(correct, mi ? 24u : 23u) << (mi ? "mi" : "joint");
  }
}

// Why no weight gets the whole tree from this clip: pairs that are not jointed in the file turn
// against each other about a point fixed in both, as exactly as the file's own joints do. The
// forearms turn against the upper arms about their own long axis, which holds the wrist still in
// the upper arm; Spine1 is a point, so Spine turns against Neck about it; the thumb and the finger
// base both start at the hand's end. The motion alone cannot choose between these and the truth.
TEST(BvhTopology, Cmu0101HasFalsePairsThatAreExactJoints) {
  REQUIRE_SHARED_DATA(shared);
  const topo::PreparedBodies bodies =
      topo::PrepareKnownMotion(pipeline::KnownBodies(mocap::ReadBvh((shared / "samples/cmu/01_01.bvh").string())));
  auto track = [&](const std::string& name) -> const topo::RigidTrack& {
    for (const auto& t : bodies.tracks) {
      if (t.name == name) return t;
    }
    throw std::runtime_error("no segment " + name);
  };
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"LeftArm", "LeftHand"}, {"RightArm", "RightHand"}, {"Spine", "Neck"}, {"RightFingerBase", "RThumb"}}) {
    const auto joint = topo::FitJointCentre(track(a), track(b));
    ASSERT_TRUE(joint.has_value()) << a << "-" << b;
    EXPECT_GT(joint->rotation_rms, 0.3) << a << "-" << b;  // they do turn against each other ...
    EXPECT_LT(joint->rms, 1e-5) << a << "-" << b;          // ... about a point fixed in both
  }
}

TEST(BvhTopology, GroundRootAndLockedJointsAreSetAside) {
  REQUIRE_SHARED_DATA(shared);
  const topo::PreparedBodies bandai = topo::PrepareKnownMotion(
      pipeline::KnownBodies(mocap::ReadBvh((shared / "samples/bvh/bandai/dataset-1_walk_normal_001.bvh").string())));
  ASSERT_EQ(bandai.tracks.size(), 21u);  // 22 joints less the ground root
  EXPECT_EQ(bandai.tracks[0].name, "Hips");
  const topo::PreparedBodies cmu =
      topo::PrepareKnownMotion(pipeline::KnownBodies(mocap::ReadBvh((shared / "samples/cmu/01_01.bvh").string())));
  std::set<std::string> names;
  for (const auto& t : cmu.tracks) names.insert(t.name);
  EXPECT_EQ(names.count("LHipJoint"), 0u);  // never moves against Hips: merged into it
  EXPECT_EQ(names.count("Hips"), 1u);
  EXPECT_EQ(names.count("LeftUpLeg"), 1u);
  EXPECT_FALSE(cmu.notes.empty());
}

}  // namespace

// The virtual-marker experiment (see 'mocaptopo virtual-markers'): floors on what the main job
// recovers now from markers on real motion, 20 placements and noise draws each, to be raised as
// the weights improve. Measured at 1 mm: dance 399/400 edges (19/20 exact trees), kick 396/400
// (16/20), run 387/400 (10/20); with 6 markers a segment walk 001 18/20 and the run 19/20.
#include "virtual_markers.h"

namespace {

double EdgeRate(const std::filesystem::path& clip_path, double noise, int seeds, int* exact, int markers = 4) {
  const mocap::Skeleton clip = mocap::ReadBvh(clip_path.string());
  size_t right = 0, total = 0;
  *exact = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    app::VirtualMarkerOptions options;
    options.noise_mm = noise;
    options.markers_per_segment = markers;
    const app::VirtualMarkerSet set = app::MakeVirtualMarkers(clip, options, static_cast<std::uint64_t>(seed));
    const pipeline::MarkerTopology r = pipeline::RecoverMarkerTopology(set.recording, mocap::ResolveSegments(set.map, set.recording));
    const std::set<Edge> found = Edges(r.topology);
    size_t here = 0;
    for (const Edge& e : set.truth) here += found.count(e);
    *exact += here == set.truth.size();
    right += here;
    total += set.truth.size();
  }
  return static_cast<double>(right) / static_cast<double>(total);
}

TEST(VirtualMarkers, MarkersFollowTheirBonesWithTheNoiseAsked) {
  REQUIRE_SHARED_DATA(shared);
  const mocap::Skeleton clip = mocap::ReadBvh((shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh").string());
  app::VirtualMarkerOptions options;
  options.noise_mm = 0.0;
  options.missing = 0.0;
  const app::VirtualMarkerSet set = app::MakeVirtualMarkers(clip, options, 1);
  EXPECT_EQ(set.map.segments.size(), 21u);
  EXPECT_EQ(set.truth.size(), 20u);
  EXPECT_NEAR(set.mm_per_unit, 10.0, 1.0);  // Bandai clips are in centimetres
  // Without noise the markers are rigid on their segments: every pose fits exactly.
  const pipeline::MarkerTopology r = pipeline::RecoverMarkerTopology(set.recording, mocap::ResolveSegments(set.map, set.recording));
  for (const auto& t : r.tracks) EXPECT_LT(t.rms, 1e-6) << t.name;
}

// The fitted joint centres against the clip's own joints: none off without noise; with noise, the
// farther the more noise.
TEST(VirtualMarkers, JointCentreErrorsGrowWithTheNoise) {
  REQUIRE_SHARED_DATA(shared);
  const mocap::Skeleton clip = mocap::ReadBvh((shared / "samples/bvh/bandai/dataset-1_punch_normal_001.bvh").string());
  auto median_error = [&](double noise, int seeds) {
    std::vector<double> errors;
    for (int seed = 1; seed <= seeds; ++seed) {
      app::VirtualMarkerOptions options;
      options.noise_mm = noise;
      const app::VirtualMarkerSet set = app::MakeVirtualMarkers(clip, options, static_cast<std::uint64_t>(seed));
      const pipeline::MarkerTopology r = pipeline::RecoverMarkerTopology(set.recording, mocap::ResolveSegments(set.map, set.recording));
      const std::map<std::string, double> by_joint = app::JointCentreErrors(set, r.tracks);
      EXPECT_EQ(by_joint.size(), set.truth.size());
      for (const auto& [joint, error] : by_joint) errors.push_back(error);
    }
    std::sort(errors.begin(), errors.end());
    return errors[errors.size() / 2];
  };
  const double exact = median_error(0.0, 1), low = median_error(0.25, 5), high = median_error(2.0, 5);
  EXPECT_LT(exact, 0.01);
  EXPECT_GT(low, exact);
  EXPECT_GT(high, 2.0 * low);
}

TEST(VirtualMarkers, DanceClipAtOneMillimetre) {
  REQUIRE_SHARED_DATA(shared);
  int exact = 0;
  const double rate = EdgeRate(shared / "samples/bvh/bandai/dataset-1_dance-short_normal_001.bvh", 1.0, 20, &exact);
  EXPECT_GE(rate, 0.99);
  EXPECT_GE(exact, 18);
}

TEST(VirtualMarkers, KickClipAtOneMillimetre) {
  REQUIRE_SHARED_DATA(shared);
  int exact = 0;
  EXPECT_GE(EdgeRate(shared / "samples/bvh/bandai/dataset-1_kick_normal_001.bvh", 1.0, 20, &exact), 0.98);
  EXPECT_GE(exact, 14);
}

TEST(VirtualMarkers, RunClipAtOneMillimetre) {
  REQUIRE_SHARED_DATA(shared);
  int exact = 0;
  EXPECT_GE(EdgeRate(shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh", 1.0, 20, &exact), 0.95);
  EXPECT_GE(exact, 8);
}

// What the walks lack at 1 mm is markers, not a better weight: with 6 a segment walk 001 gives
// 18 of 20 exact trees (4 markers: 9) and the run 19 (10).
TEST(VirtualMarkers, SixMarkersASegmentGiveTheWalkAndTheRun) {
  REQUIRE_SHARED_DATA(shared);
  int four = 0, six = 0;
  EdgeRate(shared / "samples/bvh/bandai/dataset-1_walk_normal_001.bvh", 1.0, 20, &four);
  EdgeRate(shared / "samples/bvh/bandai/dataset-1_walk_normal_001.bvh", 1.0, 20, &six, 6);
  EXPECT_GE(six, 17);
  EXPECT_GE(six, four + 5);
  EdgeRate(shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh", 1.0, 20, &six, 6);
  EXPECT_GE(six, 18);
}

}  // namespace
