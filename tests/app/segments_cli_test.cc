// `mocaptopo segments`, and skeleton / batch with --segments auto, run as a user would run them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../mocap_io/test_files.h"
#include "../shared_data.h"
#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using testing_cli::Cli;
using testing_cli::CliRun;

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(testing_files::ReadAll(path.string())); }

// Each segment of a map as its set of labels.
std::set<std::set<std::string>> Groups(const nlohmann::json& map) {
  std::set<std::set<std::string>> groups;
  for (const auto& [name, labels] : map["segments"].items()) groups.insert(labels.get<std::set<std::string>>());
  return groups;
}

// `synth session --seed 6 --frames 200` with the options given, in `session`: its four trials'
// paths, each after a space.
std::string SynthSession(const fs::path& session, const std::string& options = "") {
  EXPECT_EQ(Cli("-q synth session --seed 6 --frames 200 " + options + " -o " + session.string()).exit_code, 0);
  std::string inputs;
  for (const char* t : {"rom", "reach", "wave", "steps"}) inputs += " " + (session / (std::string(t) + ".trc")).string();
  return inputs;
}

// A TRC of 8 markers that only translate together: one rigid body, nothing to tell apart.
std::string WriteStillTrc(const testing_files::ScratchDir& dir) {
  std::string text = "PathFileType\t4\t(X/Y/Z)\tstill.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\t"
                     "OrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t200\t8\tmm\t100\t1\t200\nFrame#\tTime";
  for (int m = 1; m <= 8; ++m) text += "\tM" + std::to_string(m) + "\t\t";
  text += "\n\t";
  for (int m = 1; m <= 8; ++m) text += "\tX" + std::to_string(m) + "\tY" + std::to_string(m) + "\tZ" + std::to_string(m);
  text += "\n\n";
  for (int f = 0; f < 200; ++f) {
    text += std::to_string(f + 1) + "\t" + std::to_string(f * 0.01);
    for (int m = 0; m < 8; ++m) {
      for (int axis = 0; axis < 3; ++axis) {
        text += "\t" + std::to_string(100.0 * std::sin(0.37 * (m * 3 + axis)) + 0.5 * f + 0.3 * std::sin(1.3 * f + m + axis));
      }
    }
    text += "\n";
  }
  return dir.Write("still.trc", text);
}

TEST(CliSegments, ASessionsMarkersGroupAsItsSegmentsAndSkeletonAndBatchUseThem) {
  testing_files::ScratchDir dir;
  const fs::path session = dir.path() / "s";
  const std::string inputs = SynthSession(session);
  const fs::path found = dir.path() / "found.json";
  const CliRun run = Cli("segments" + inputs + " -o " + found.string());
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json map = ReadJson(found);
  // The humanoid's 15 segments exactly, named by size, with what they were found from beside them.
  EXPECT_EQ(Groups(map), Groups(ReadJson(session / "segments.json")));
  EXPECT_TRUE(map["segments"].contains("S1"));
  EXPECT_EQ(map["found"]["from"].size(), 4u);
  EXPECT_EQ(map["left_out"].size(), 0u);
  // Every joint of the humanoid's session moves: the rigid fits part even the nearest segments
  // far beyond the warning's z of 20, and the log does not warn.
  const nlohmann::json& parting = map["found"]["weakest_parting"];
  ASSERT_EQ(parting["segments"].size(), 2u);
  EXPECT_TRUE(map["segments"].contains(parting["segments"][0].get<std::string>()));
  EXPECT_GT(parting["z"].get<double>(), 20.0);
  EXPECT_EQ(run.out.find("barely parts"), std::string::npos) << run.out;

  // skeleton --segments auto: the same map, solved, and in the report.
  const fs::path out = dir.path() / "out";
  const CliRun skeleton = Cli("-q skeleton" + inputs + " --segments auto -o " + out.string());
  ASSERT_EQ(skeleton.exit_code, 0) << skeleton.out;
  const nlohmann::json report = ReadJson(out / "skeleton.json");
  EXPECT_EQ(Groups(report["segments_found"]), Groups(map));
  EXPECT_EQ(report["edges"].size(), 14u);
  // ...and the found map given back as a file solves the same tree.
  const fs::path again = dir.path() / "again";
  ASSERT_EQ(Cli("-q skeleton" + inputs + " --segments " + found.string() + " -o " + again.string()).exit_code, 0);
  const nlohmann::json again_report = ReadJson(again / "skeleton.json");
  EXPECT_EQ(again_report["edges"].size(), 14u);
  std::set<std::set<std::string>> auto_tree, file_tree;
  for (const auto& e : report["edges"]) auto_tree.insert({e["parent"].get<std::string>(), e["child"].get<std::string>()});
  for (const auto& e : again_report["edges"]) file_tree.insert({e["parent"].get<std::string>(), e["child"].get<std::string>()});
  EXPECT_EQ(auto_tree, file_tree);

  // batch --segments auto: each session without a segments.json gets its own found map.
  const fs::path archive = dir.path() / "archive" / "subject1" / "session1";
  fs::create_directories(archive);
  for (const char* t : {"rom", "reach", "wave", "steps"}) {
    fs::copy_file(session / (std::string(t) + ".trc"), archive / (std::string(t) + ".trc"));
  }
  const fs::path batch_out = dir.path() / "batch";
  const CliRun batch = Cli("-q batch " + (dir.path() / "archive").string() + " -o " + batch_out.string() +
                           " --segments auto -j 2");
  ASSERT_EQ(batch.exit_code, 0) << batch.out;
  const nlohmann::json batch_report = ReadJson(batch_out / "subject1/session1/skeleton.json");
  EXPECT_EQ(Groups(batch_report["segments_found"]), Groups(map));
  EXPECT_EQ(batch_report["edges"].size(), 14u);
}

TEST(CliSegments, SegmentsTheMotionBarelyPartsAreWarnedOf) {
  // The same session under 6 mm of marker noise: two segments are still found apart, but the
  // rigid fits part them by less than the warning's z.
  testing_files::ScratchDir dir;
  const fs::path session = dir.path() / "s";
  const std::string inputs = SynthSession(session, "--noise 6");
  const CliRun run = Cli("segments" + inputs + " -o " + dir.File("found.json"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json parting = ReadJson(dir.File("found.json"))["found"]["weakest_parting"];
  EXPECT_LT(parting["z"].get<double>(), 20.0);
  EXPECT_NE(run.out.find("the motion barely parts segments " + parting["segments"][0].get<std::string>() + " and " +
                         parting["segments"][1].get<std::string>()),
            std::string::npos)
      << run.out;
}

TEST(CliSegments, NothingMovingExitsThreeAndWritesNothing) {
  testing_files::ScratchDir dir;
  const std::string still = WriteStillTrc(dir);
  const CliRun run = Cli("segments " + still + " -o " + dir.File("map.json"));
  EXPECT_EQ(run.exit_code, 3) << run.out;
  EXPECT_NE(run.out.find("no two segments move against each other"), std::string::npos) << run.out;
  EXPECT_FALSE(fs::exists(dir.File("map.json")));
  const CliRun skeleton = Cli("skeleton " + still + " --segments auto -o " + dir.File("still.bvh"));
  EXPECT_EQ(skeleton.exit_code, 3) << skeleton.out;
  EXPECT_NE(skeleton.out.find("--segments auto"), std::string::npos) << skeleton.out;
  // Both name the recording the motion was missing from.
  EXPECT_NE(run.out.find(fs::path(still).stem().string() + ": "), std::string::npos) << run.out;
  EXPECT_NE(skeleton.out.find(fs::path(still).stem().string() + ": "), std::string::npos) << skeleton.out;
  EXPECT_FALSE(fs::exists(dir.File("still.bvh")));
  // Not a recording of markers; a map that cannot be written; no input.
  EXPECT_EQ(Cli("segments " + dir.Write("x.bvh", "HIERARCHY\n") + " -o " + dir.File("m.json")).exit_code, 1);
  EXPECT_EQ(Cli("segments " + still + " -o /nonexistent-dir/m.json").exit_code, 1);
  EXPECT_EQ(Cli("segments -o " + dir.File("m.json")).exit_code, 2);
  EXPECT_EQ(Cli("segments " + still + " -o m.json --rigidity 1.5 --rigidity-mm 3").exit_code, 2);
  // The finding options belong to --segments auto: without --segments they are a usage error.
  EXPECT_EQ(Cli("skeleton " + still + " --markerset cmu41 --rigidity 2 -o " + dir.File("x.bvh")).exit_code, 2);
  EXPECT_NE(Cli("segments --help").out.find("Example"), std::string::npos);
}

// Dance.c3d: 40 markers named Channel101..., no labels to go on.
TEST(CliSegmentsOnSharedData, DanceGivesEightGroupsOrMoreAndASkeleton) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string dance = (shared / "samples/c3d/c3d.org/sample13/Dance.c3d").string();
  ASSERT_EQ(Cli("-q segments " + dance + " -o " + dir.File("dance.json")).exit_code, 0);
  const nlohmann::json map = ReadJson(dir.File("dance.json"));
  EXPECT_GE(map["segments"].size(), 8u);
  size_t placed = 0;
  for (const auto& [name, labels] : map["segments"].items()) placed += labels.size();
  EXPECT_EQ(placed + map["left_out"].size(), 40u);
  const CliRun skeleton = Cli("-q skeleton " + dance + " --segments auto -o " + dir.File("dance.bvh") + " --json " +
                              dir.File("report.json"));
  ASSERT_EQ(skeleton.exit_code, 0) << skeleton.out;
  const nlohmann::json report = ReadJson(dir.File("report.json"));
  EXPECT_EQ(report["edges"].size(), map["segments"].size() - 1);
  EXPECT_EQ(nlohmann::json::parse(Cli("-q info --json " + dir.File("dance.bvh")).out)["points"],
            map["segments"].size());
}

// Plug-in Gait stores its computed angles, forces, moments and powers as points: `info` names
// them, and the segments are found from the markers alone.
TEST(CliSegmentsOnSharedData, APlugInGaitFilesComputedPointsAreNoMarkers) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string pig = (shared / "samples/c3d/PiG/PiG_Motion3_FF.c3d").string();
  const nlohmann::json info = nlohmann::json::parse(Cli("-q info --json " + pig).out);
  const auto computed = info["computed_labels"].get<std::vector<std::string>>();
  ASSERT_EQ(computed.size(), 36u);
  ASSERT_EQ(Cli("-q segments " + pig + " -o " + dir.File("map.json")).exit_code, 0);
  const nlohmann::json map = ReadJson(dir.File("map.json"));
  size_t placed = 0;
  for (const auto& [name, labels] : map["segments"].items()) {
    for (const auto& label : labels) {
      EXPECT_EQ(std::count(computed.begin(), computed.end(), label.get<std::string>()), 0) << label;
      ++placed;
    }
  }
  for (const auto& left : map["left_out"]) {
    EXPECT_EQ(std::count(computed.begin(), computed.end(), left["label"].get<std::string>()), 0) << left;
  }
  EXPECT_EQ(placed + map["left_out"].size(), info["points"].get<size_t>() - computed.size());
}

}  // namespace
