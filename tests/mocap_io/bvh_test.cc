#include "mocap_io/bvh.h"

#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "../test_names.h"
#include "mocap_io/io_error.h"

namespace mocap {
namespace {

// Two roots; a 6-channel child with a rotation order other than ZXY; CRLF and tabs.
constexpr const char* kSmall =
    "HIERARCHY\r\n"
    "ROOT Hips\r\n{\r\n\tOFFSET 0 0 0\r\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
    "\tJOINT Knee Joint\r\n\t{\r\n\t\tOFFSET 0 -10 0\r\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\r\n"
    "\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 -5 0\r\n\t\t}\r\n\t}\r\n}\r\n"
    "ROOT Prop\r\n{\r\n\tOFFSET 1 2 3\r\n\tCHANNELS 3 Xposition Yposition Zposition\r\n}\r\n"
    "MOTION\r\nFrames: 2\r\nFrame Time: 0.5\r\n"
    "1 2 3 0 0 0 90 0 0 4 5 6\r\n"
    "1 2 3 90 0 0 0 0 0 7 8 9\r\n";

TEST(Bvh, ParsesHierarchyChannelsAndMotion) {
  const Skeleton s = ParseBvh(kSmall, "small.bvh");
  ASSERT_EQ(s.joints.size(), 3u);
  EXPECT_EQ(s.joints[1].name, "Knee Joint");
  EXPECT_EQ(s.joints[1].parent, 0);
  EXPECT_EQ(s.joints[2].parent, -1);  // a second root
  EXPECT_EQ(s.joints[0].channels.size(), 6u);
  EXPECT_EQ(s.joints[0].channels[4], Channel::kXrotation);
  ASSERT_TRUE(s.joints[1].end_site);
  EXPECT_EQ(*s.joints[1].end_site, Eigen::Vector3d(0, -5, 0));
  EXPECT_EQ(s.num_frames, 2u);
  EXPECT_EQ(s.frame_time, 0.5);
  EXPECT_EQ(s.NumChannels(), 12u);
}

TEST(Bvh, ForwardKinematicsFollowsTheChannelOrder) {
  const Skeleton s = ParseBvh(kSmall, "small.bvh");
  // Frame 0: hips at (1, 2, 3) unrotated; the knee rotated 90 degrees about X moves nothing
  // of its own origin, which is 10 below the hips.
  std::vector<Eigen::Isometry3d> g = GlobalPoses(s, 0);
  EXPECT_TRUE(g[0].translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(g[1].translation().isApprox(Eigen::Vector3d(1, -8, 3)));
  // Position channels replace the offset.
  EXPECT_TRUE(g[2].translation().isApprox(Eigen::Vector3d(4, 5, 6)));
  // Frame 1: hips rotated 90 degrees about Z: the knee, 10 below, swings to +X.
  g = GlobalPoses(s, 1);
  EXPECT_TRUE(g[1].translation().isApprox(Eigen::Vector3d(11, 2, 3), 1e-12));
}

TEST(Bvh, WriteThenReadRoundTripsExactly) {
  const Skeleton s = ParseBvh(kSmall, "small.bvh");
  std::ostringstream out;
  WriteBvh(out, s);
  const Skeleton back = ParseBvh(out.str(), "back.bvh");
  ASSERT_EQ(back.joints.size(), s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j) {
    EXPECT_EQ(back.joints[j].name, s.joints[j].name);
    EXPECT_EQ(back.joints[j].parent, s.joints[j].parent);
    EXPECT_EQ(back.joints[j].offset, s.joints[j].offset);
    EXPECT_EQ(back.joints[j].channels, s.joints[j].channels);
  }
  EXPECT_EQ(back.motion, s.motion);
  EXPECT_EQ(back.frame_time, s.frame_time);
}

TEST(Bvh, SkeletonsNotInDepthFirstOrderWriteTheirMotionInFileOrder) {
  // Breadth-first joints: A, then its children B and C, then B's child D.
  Skeleton s;
  const std::vector<Channel> rz{Channel::kZrotation};
  s.joints = {{"A", -1, {0, 0, 0}, rz, std::nullopt}, {"B", 0, {1, 0, 0}, rz, std::nullopt},
              {"C", 0, {0, 1, 0}, rz, std::nullopt}, {"D", 1, {1, 0, 0}, rz, std::nullopt}};
  s.num_frames = 1;
  s.frame_time = 0.1;
  s.motion = {10, 20, 30, 40};
  std::ostringstream out;
  WriteBvh(out, s);
  const Skeleton back = ParseBvh(out.str(), "order.bvh");
  const auto ours = GlobalPoses(s, 0), theirs = GlobalPoses(back, 0);
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const int k = back.Find(s.joints[j].name);
    ASSERT_GE(k, 0);
    EXPECT_TRUE(theirs[k].isApprox(ours[j], 1e-12)) << s.joints[j].name;
  }
}

// A window keeps its frames alone and still reads and checks the rest: a fault outside it is
// named all the same, and the file's frame count is the file's.
TEST(Bvh, AWindowKeepsItsFramesAndChecksEveryOther) {
  const Skeleton whole = ParseBvh(kSmall, "small.bvh");
  size_t file_frames = 0;
  const Skeleton second = ParseBvh(kSmall, "small.bvh", {1, 1}, &file_frames);
  EXPECT_EQ(file_frames, 2u);
  ASSERT_EQ(second.num_frames, 1u);
  EXPECT_EQ(second.motion, std::vector<double>(whole.motion.begin() + 12, whole.motion.end()));
  const Skeleton none = ParseBvh(kSmall, "small.bvh", {0, 0});
  EXPECT_EQ(none.num_frames, 0u);
  EXPECT_TRUE(none.motion.empty());
  EXPECT_EQ(ParseBvh(kSmall, "small.bvh", {5, 1}).num_frames, 0u);  // past the end: nothing kept
  std::string bad = kSmall;
  bad.replace(bad.rfind("7 8 9"), 5, "7 8 q");
  try {
    ParseBvh(bad, "bad.bvh", {0, 1});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.where(), "line 25");
    EXPECT_NE(e.reason().find("'q' is not a number"), std::string::npos) << e.what();
  }
}

struct BadBvh {
  const char* text;
  const char* where;
  const char* reason;
};
void PrintTo(const BadBvh& bad, std::ostream* out) { *out << bad.where << ": " << bad.reason; }
class BvhErrors : public ::testing::TestWithParam<BadBvh> {};

TEST_P(BvhErrors, NameTheLineAndTheReason) {
  try {
    ParseBvh(GetParam().text, "bad.bvh");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.where(), GetParam().where);
    EXPECT_NE(e.reason().find(GetParam().reason), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, BvhErrors,
    ::testing::Values(
        BadBvh{"", "", "empty"},
        BadBvh{"HIERARCH\n", "line 1", "expected 'HIERARCHY'"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0\n", "line 4", "ends where"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Wrotation\n}\n", "line 5", "unknown channel"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 3\nFrame Time: 1\n1\n2\n",
               "line 11", "truncated"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1 2\n",
               "line 10", "more motion values"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 x\n", "line 4", "not a number"},
        // Motion values that are not plain decimals take the checked path, which names them.
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 2\nFrame Time: 1\n1\n\n2x\n",
               "line 12", "'2x' is not a number"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1e400\n",
               "line 10", "'1e400' is not a number"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\nnan\n",
               "line 10", "'nan' is not a number"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n+-1\n",
               "line 10", "'+-1' is not a number"},
        BadBvh{"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 99999 Xrotation\n", "line 5", "channel count"},
        BadBvh{"HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 1\n", "line 2", "no ROOT"}),
    [](const auto& info) { return testing_names::Indexed(info.index, info.param.reason); });

TEST(BvhSamples, EverySharedBvhLoadsAndRoundTrips) {
  REQUIRE_SHARED_DATA(shared);
  std::vector<std::filesystem::path> files{shared / "samples/cmu/01_01.bvh"};
  for (const auto& entry : std::filesystem::directory_iterator(shared / "samples/bvh/bandai")) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  ASSERT_GE(files.size(), 7u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const Skeleton s = ReadBvh(file.string());
    EXPECT_GT(s.num_frames, 0u);
    EXPECT_EQ(s.motion.size(), s.num_frames * s.NumChannels());
    std::ostringstream out;
    WriteBvh(out, s);
    const Skeleton back = ParseBvh(out.str(), "back.bvh");
    EXPECT_EQ(back.motion, s.motion);
    ASSERT_EQ(back.joints.size(), s.joints.size());
    for (size_t j = 0; j < s.joints.size(); ++j) EXPECT_EQ(back.joints[j].parent, s.joints[j].parent);
  }
}

TEST(BvhSamples, BandaiHas21JointsAGroundRootAndSixChannelsEverywhere) {
  REQUIRE_SHARED_DATA(shared);
  const Skeleton s = ReadBvh((shared / "samples/bvh/bandai/dataset-1_walk_normal_001.bvh").string());
  EXPECT_EQ(s.joints.size(), 22u);
  EXPECT_EQ(s.joints[0].name, "joint_Root");
  for (const SkeletonJoint& j : s.joints) EXPECT_EQ(j.channels.size(), 6u) << j.name;
  EXPECT_NEAR(1.0 / s.frame_time, 30.0, 1e-3);
}

}  // namespace
}  // namespace mocap
