#include "mocap_io/segment_map.h"

#include <sstream>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "mocap_io/c3d.h"
#include "mocap_io/io_error.h"
#include "mocap_io/trc.h"
#include "test_files.h"

namespace mocap {
namespace {

const std::vector<std::string> kSegmentNames{
    "Head",   "Thorax",   "Pelvis",  "UpperArm_L", "Forearm_L", "Hand_L",  "UpperArm_R", "Forearm_R",
    "Hand_R", "Thigh_L",  "Shank_L", "Foot_L",     "Thigh_R",   "Shank_R", "Foot_R"};

std::vector<std::string> Names(const ResolvedSegments& r) {
  std::vector<std::string> names;
  for (const auto& s : r.segments) names.push_back(s.name);
  return names;
}

TEST(SegmentMap, ReadsJsonInFileOrder) {
  testing_files::ScratchDir dir;
  const SegmentMap map = ReadSegmentMap(
      dir.Write("m.json", R"({"segments": {"Zeta": ["A", "B"], "Alpha": ["B", "C", "D"]}})"));
  ASSERT_EQ(map.segments.size(), 2u);
  EXPECT_EQ(map.segments[0].name, "Zeta");
  EXPECT_EQ(map.segments[1].labels, (std::vector<std::string>{"B", "C", "D"}));
}

TEST(SegmentMap, WrittenMapReadsBackTheSame) {
  SegmentMap map;
  map.segments = {{"Zeta", {"A", "B"}}, {"Alpha", {"B", "C \"quoted\""}}, {"Empty", {}}};
  std::ostringstream out;
  WriteSegmentMap(out, map);
  testing_files::ScratchDir dir;
  const SegmentMap back = ReadSegmentMap(dir.Write("m.json", out.str()));
  ASSERT_EQ(back.segments.size(), 3u);
  for (size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(back.segments[s].name, map.segments[s].name);
    EXPECT_EQ(back.segments[s].labels, map.segments[s].labels);
  }
}

TEST(SegmentMap, BadJsonNamesTheFault) {
  testing_files::ScratchDir dir;
  EXPECT_THROW(ReadSegmentMap(dir.Write("a.json", "{")), IoError);
  EXPECT_THROW(ReadSegmentMap(dir.Write("b.json", R"({"segs": {}})")), IoError);
  EXPECT_THROW(ReadSegmentMap(dir.Write("c.json", R"({"segments": {"A": [1]}})")), IoError);
}

TEST(SegmentMap, SubjectPrefixesMatchBareNamesAndUnknownLabelsAreCounted) {
  MarkerRecording rec;
  rec.labels = {"Jo:A", "Jo:B", "C", "Jo:LKneeAngles", "*12"};
  const SegmentMap map{{{"S", {"A", "B", "C"}}, {"T", {"C", "Q"}}}};
  const ResolvedSegments r = ResolveSegments(map, rec);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_EQ(r.segments[0].points, (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(r.dropped, std::vector<std::string>{"T"});
  EXPECT_EQ(r.unknown, (std::vector<std::string>{"Jo:LKneeAngles", "*12"}));
}

TEST(SegmentMap, PresetsUseTheAgreedSegmentNames) {
  for (const std::string& preset : SegmentMapPresetNames()) {
    std::vector<std::string> names;
    for (const auto& s : SegmentMapPreset(preset).segments) names.push_back(s.name);
    EXPECT_EQ(names, kSegmentNames) << preset;
  }
  EXPECT_THROW(SegmentMapPreset("nope"), std::invalid_argument);
}

TEST(SegmentMapSamples, Cmu41CoversTheCmuAndBalletRecordings) {
  REQUIRE_SHARED_DATA(shared);
  const SegmentMap map = SegmentMapPreset("cmu41");
  const ResolvedSegments cmu = ResolveSegments(map, ReadC3d((shared / "samples/cmu/01_01.c3d").string()).recording);
  EXPECT_EQ(Names(cmu), kSegmentNames);
  EXPECT_EQ(cmu.unknown.size(), 1u);  // the 42nd point
  const ResolvedSegments ballet = ResolveSegments(
      map, ReadTrc((shared / "samples/trc/MOTEK/ballet_reduced.trc").string()).recording);
  EXPECT_EQ(Names(ballet), kSegmentNames);
  EXPECT_TRUE(ballet.unknown.empty());
}

TEST(SegmentMapSamples, PluginGaitCoversEveryPigMotionFile) {
  REQUIRE_SHARED_DATA(shared);
  const SegmentMap map = SegmentMapPreset("plugin-gait");
  for (const char* file : {"PiG_Motion-FlatFoot-Full.c3d", "PiG_Motion-FlatFoot-Hole.c3d", "PiG_Motion3_FF.c3d"}) {
    SCOPED_TRACE(file);
    const C3dFile c3d = ReadC3d((shared / "samples/c3d/PiG" / file).string());
    const ResolvedSegments r = ResolveSegments(map, c3d.recording);
    // Full body, or lower body (pelvis and legs) at least.
    EXPECT_GE(r.segments.size(), 7u);
    for (const char* needed : {"Pelvis", "Thigh_L", "Shank_L", "Foot_L", "Thigh_R", "Shank_R", "Foot_R"}) {
      EXPECT_NE(std::find(Names(r).begin(), Names(r).end(), needed), Names(r).end()) << needed;
    }
    EXPECT_FALSE(r.unknown.empty());  // model outputs such as angles are ignored
  }
}

}  // namespace
}  // namespace mocap
