// The mocaptopo command line, run as a user would run it.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../mocap_io/test_files.h"
#include "cli_run.h"

namespace {

using testing_cli::Cli;
using testing_cli::CliRun;
using testing_cli::Shell;

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(testing_files::ReadAll(path));
}

// --help lists every subcommand in one short line; each subcommand's own --help has the detail
// and an example.
TEST(Cli, HelpNamesEverySubcommand) {
  const CliRun run = Cli("--help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* sub : {"info", "skeleton", "batch", "segments", "convert", "synth", "virtual-markers", "topology", "eval"}) {
    SCOPED_TRACE(sub);
    const size_t at = run.out.find(std::string("\n  ") + sub + " ");
    ASSERT_NE(at, std::string::npos);
    const std::string line = run.out.substr(at + 1, run.out.find('\n', at + 1) - at - 1);
    EXPECT_LE(line.size(), 130u) << line;
    const CliRun own = Cli(std::string(sub) + " --help");
    EXPECT_EQ(own.exit_code, 0);
    EXPECT_NE(own.out.find("Example"), std::string::npos) << own.out;
    EXPECT_NE(own.out.find(std::string("mocaptopo ") + sub), std::string::npos) << own.out;
  }
  EXPECT_NE(Cli("topology --help").out.find("--json"), std::string::npos);
  EXPECT_NE(Cli("synth --help").out.find("points2d"), std::string::npos);
}

// --version names the release and, built from a git checkout (a linked worktree too), the commit
// checked out: what batch's resume keys carry, so that a build that gives other results solves
// every session again.
TEST(Cli, VersionNamesTheReleaseAndTheCommit) {
  const CliRun run = Cli("--version");
  EXPECT_EQ(run.exit_code, 0);
  // MAJOR.MINOR.PATCH, then +g and 12 hex digits of the commit from a git checkout. (Checked by
  // hand: std::regex trips GCC 12's maybe-uninitialized warning in the sanitizer build.)
  ASSERT_FALSE(run.out.empty());
  ASSERT_EQ(run.out.back(), '\n') << run.out;
  const std::string version = run.out.substr(0, run.out.size() - 1);
  const size_t plus = version.find('+');
  const std::string release = version.substr(0, plus);
  EXPECT_EQ(std::count(release.begin(), release.end(), '.'), 2) << version;
  EXPECT_TRUE(std::all_of(release.begin(), release.end(), [](char c) { return c == '.' || std::isdigit(c); })) << version;
  // The build asks git as this does; without git or a checkout the version is the release alone.
  const CliRun head = Shell("git -C '" + std::string(MOCAPTOPO_SOURCE_DIR) + "' rev-parse --short=12 HEAD");
  if (head.exit_code == 0) {
    ASSERT_NE(plus, std::string::npos) << version;
    EXPECT_EQ(version.substr(plus + 1), "g" + head.out.substr(0, head.out.find('\n')))
        << "built from another commit than the one checked out: rebuild";
  } else {
    EXPECT_EQ(plus, std::string::npos) << version;
  }
}

// A program copied out of its build still finds the build's commands module. Of another version
// (here the copy's version string rewritten, as a program saved from an older commit would
// have), it refuses to run the module's commands in its name, and says which module and which
// versions; a copy of the same version runs them.
TEST(Cli, ACopiedProgramRunsNoCommandsModuleOfAnotherVersion) {
  const CliRun run = Cli("--version");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const std::string version = run.out.substr(0, run.out.find('\n'));
  std::ifstream in(MOCAPTOPO_CLI, std::ios::binary);
  std::string program((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = program.find(version + '\0');
  ASSERT_NE(at, std::string::npos) << "the program does not hold its version string " << version;
  testing_files::ScratchDir dir;
  const auto write = [&](const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  };
  write(dir.File("same"), program);
  const CliRun same = Shell(dir.File("same") + " synth --help");
  EXPECT_EQ(same.exit_code, 0) << same.out;
  std::string other_version = version;
  other_version.back() = other_version.back() == '0' ? '1' : '0';  // same length, other commit or release
  program.replace(at, version.size(), other_version);
  write(dir.File("other"), program);
  const CliRun other = Shell(dir.File("other") + " synth --help");
  EXPECT_NE(other.exit_code, 0) << other.out;
  EXPECT_NE(other.out.find("mocaptopo " + other_version + ": its commands module"), std::string::npos) << other.out;
  EXPECT_NE(other.out.find("libmocaptopo_commands.so is of version " + version), std::string::npos) << other.out;
  EXPECT_EQ(other.out.find("Generate synthetic"), std::string::npos) << other.out;
  // info needs no module: it runs.
  EXPECT_EQ(Shell(dir.File("other") + " info --help").exit_code, 0);
}

TEST(Cli, SynthTopologyEvalEndToEnd) {
  testing_files::ScratchDir dir;
  const std::string points = dir.File("torso5.csv"), truth = dir.File("truth.json"),
                    result = dir.File("result.json");
  ASSERT_EQ(Cli("synth torso5 --seed 4 -o " + points + " --truth " + truth).exit_code, 0);
  const CliRun topology = Cli("topology " + points + " --json " + result + " -q");
  ASSERT_EQ(topology.exit_code, 0) << topology.out;

  const nlohmann::json json = ReadJson(result);
  const auto segments = json["segments"].get<std::vector<std::string>>();
  EXPECT_EQ(segments, (std::vector<std::string>{"S1", "S2", "S3", "S4", "S5"}));
  ASSERT_EQ(json["mi"].size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    ASSERT_EQ(json["mi"][i].size(), 5u);
    for (size_t j = 0; j < 5; ++j) EXPECT_DOUBLE_EQ(json["mi"][i][j], json["mi"][j][i]);
  }
  ASSERT_EQ(json["edges"].size(), 4u);
  std::set<std::string> children;
  for (const auto& e : json["edges"]) {
    children.insert(e["child"].get<std::string>());
    const auto p = std::find(segments.begin(), segments.end(), e["parent"]) - segments.begin();
    const auto c = std::find(segments.begin(), segments.end(), e["child"]) - segments.begin();
    EXPECT_DOUBLE_EQ(e["weight"], json["mi"][p][c]);
  }
  // A tree: every segment but the root is a child exactly once.
  EXPECT_EQ(children.size(), 4u);
  EXPECT_EQ(children.count(json["root"].get<std::string>()), 0u);

  // eval counts the undirected matches between the two files.
  std::set<std::set<std::string>> found;
  const auto undirected = [](const nlohmann::json& e) {
    return std::set<std::string>{e["parent"].get<std::string>(), e["child"].get<std::string>()};
  };
  for (const auto& e : json["edges"]) found.insert(undirected(e));
  int matches = 0;
  const nlohmann::json truth_json = ReadJson(truth);
  for (const auto& e : truth_json["edges"]) matches += found.count(undirected(e));
  const CliRun eval = Cli("eval " + result + " " + truth);
  EXPECT_EQ(eval.exit_code, 0);
  EXPECT_NE(eval.out.find(std::to_string(matches) + " / 4 edges correct"), std::string::npos)
      << eval.out;
}

TEST(Cli, EvalAcceptsPairLists) {
  testing_files::ScratchDir dir;
  const std::string result =
      dir.Write("r.json", R"({"edges": [{"parent": "A", "child": "B"}, {"parent": "B", "child": "C"}]})");
  const std::string truth = dir.Write("t.json", R"([["B", "A"], ["A", "C"]])");
  const CliRun run = Cli("eval " + result + " " + truth);
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("1 / 2 edges correct"), std::string::npos) << run.out;
}

TEST(Cli, RootOptionChoosesTheRoot) {
  testing_files::ScratchDir dir;
  const std::string points = dir.File("c.csv"), result = dir.File("r.json");
  ASSERT_EQ(Cli("synth chain3 --seed 2 -o " + points).exit_code, 0);
  ASSERT_EQ(Cli("topology " + points + " --root S3 --json " + result + " -q").exit_code, 0);
  EXPECT_EQ(ReadJson(result)["root"], "S3");
  EXPECT_EQ(ReadJson(result)["edges"][0]["parent"], "S3");
  EXPECT_EQ(Cli("topology " + points + " --root Nope -q").exit_code, 1);
}

TEST(Cli, MalformedInputNamesFileAndLineAndWritesNothing) {
  testing_files::ScratchDir dir;
  const std::string bad = dir.Write(
      "bad.csv", "# mocaptopo points2d 1\nframe,segment,point,x,y\n0,S1,a,1,2\n1,S1,a,oops,2\n");
  const std::string result = dir.File("r.json");
  const CliRun run = Cli("topology " + bad + " --json " + result);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find(bad + ", line 4"), std::string::npos) << run.out;
  EXPECT_FALSE(std::filesystem::exists(result));
  EXPECT_NE(Cli("topology /nonexistent.csv").exit_code, 0);
}

TEST(Cli, TooFewFramesIsTooLittleMotion) {
  testing_files::ScratchDir dir;
  const std::string points = dir.File("short.csv");
  ASSERT_EQ(Cli("synth chain3 --frames 5 -o " + points).exit_code, 0);
  const CliRun run = Cli("topology " + points);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.out.find("too little motion"), std::string::npos) << run.out;
}

TEST(Cli, UnwritableOutputFailsCleanly) {
  const CliRun run = Cli("synth chain3 -o /nonexistent-dir/x.csv");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("/nonexistent-dir/x.csv"), std::string::npos) << run.out;
}

// One output that cannot be written fails the run before it writes any other.
TEST(Cli, AnUnwritableOutputFailsTheRunWhole) {
  testing_files::ScratchDir dir;
  const std::string trc = dir.File("h.trc");
  CliRun run = Cli("synth humanoid -o " + trc + " --map /nonexistent-dir/h.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("/nonexistent-dir/h.json"), std::string::npos) << run.out;
  EXPECT_FALSE(std::filesystem::exists(trc));
  ASSERT_EQ(Cli("synth humanoid --frames 120 -o " + trc + " --map " + dir.File("h.json")).exit_code, 0);
  const std::string skeleton = "skeleton " + trc + " --segments " + dir.File("h.json") + " -o " + dir.File("out.bvh");
  for (const std::string& bad : std::vector<std::string>{" --export " + dir.File("out.obj"), " --json /nonexistent-dir/r.json",
                                                         " --dot /nonexistent-dir/t.dot",
                                                         " --figures " + trc + "/figures"}) {
    run = Cli(skeleton + bad);
    EXPECT_EQ(run.exit_code, 1) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir.File("out.bvh"))) << bad;
  }
  run = Cli("virtual-markers " + trc + " --json /nonexistent-dir/v.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("/nonexistent-dir/v.json"), std::string::npos) << run.out;  // before the clip
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(Cli("skeleton").exit_code, 2);                       // no input
  EXPECT_EQ(Cli("synth bogus -o x.csv").exit_code, 2);           // no such preset
  EXPECT_EQ(Cli("virtual-markers x.bvh --seeds 0").exit_code, 2);  // out of range
  EXPECT_EQ(Cli("--no-such-option").exit_code, 2);
  EXPECT_EQ(Cli("skeleton --help").exit_code, 0);
}

}  // namespace

// info, on the shared samples.
#include "../shared_data.h"

namespace {

TEST(CliInfo, JsonMatchesTheC3dReferenceForEveryReadableFile) {
  REQUIRE_SHARED_DATA(shared);
  std::ifstream in(shared / "reference" / "c3d_reference.jsonl");
  std::string line;
  int checked = 0;
  while (std::getline(in, line)) {
    const nlohmann::json ref = nlohmann::json::parse(line);
    if (!ref["ok"].get<bool>()) continue;
    const std::string path = (shared / "samples/c3d" / ref["file"].get<std::string>()).string();
    const CliRun run = Cli("-q info --json --frame 0 '" + path + "'");
    ASSERT_EQ(run.exit_code, 0) << run.out;
    const nlohmann::json info = nlohmann::json::parse(run.out);
    EXPECT_EQ(info["frames"], ref["frames"]) << path;
    EXPECT_EQ(info["points"], ref["points"]) << path;
    EXPECT_EQ(info["rate"].get<double>(), ref["rate"].get<double>()) << path;
    EXPECT_EQ(info["first_frame"], ref["first_frame"]) << path;
    EXPECT_EQ(info["labels"], ref["labels"]) << path;
    EXPECT_EQ(info["units"], ref["units"]) << path;
    for (const auto& sample : ref["samples"]) {
      if (sample["frame"] != 0) continue;
      const auto& ours = info["xyz"][sample["point"].get<size_t>()];
      if (sample["xyz"].is_null()) {
        EXPECT_TRUE(ours.is_null()) << path;
      } else {
        ASSERT_FALSE(ours.is_null()) << path;
        for (int axis = 0; axis < 3; ++axis) {
          EXPECT_NEAR(ours[axis].get<double>(), sample["xyz"][axis].get<double>(), 0.06) << path;
        }
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 34);
}

TEST(CliInfo, TrcAndBvhGiveTheSameFields) {
  REQUIRE_SHARED_DATA(shared);
  const CliRun trc = Cli("-q info --json --frame 2 " + (shared / "samples/trc/MOTEK/ballet_reduced.trc").string());
  ASSERT_EQ(trc.exit_code, 0) << trc.out;
  const nlohmann::json t = nlohmann::json::parse(trc.out);
  EXPECT_EQ(t["format"], "TRC");
  EXPECT_EQ(t["points"], 41);
  EXPECT_EQ(t["frames"], 100);
  EXPECT_EQ(t["units"], "mm");
  EXPECT_EQ(t["xyz"].size(), 41u);
  const CliRun bvh = Cli("-q info --json --frame 0 " + (shared / "samples/cmu/01_01.bvh").string());
  ASSERT_EQ(bvh.exit_code, 0) << bvh.out;
  const nlohmann::json b = nlohmann::json::parse(bvh.out);
  EXPECT_EQ(b["format"], "BVH");
  EXPECT_EQ(b["points"], 31);  // joints
  EXPECT_EQ(b["labels"][0], "Hips");
  EXPECT_TRUE(b["units"].is_null());
  EXPECT_NEAR(b["rate"].get<double>(), 120.0, 0.01);
}

// `info` on a BVH holds only the frame it shows, and the program runs it without loading the
// commands module, whose solver and assimp libraries were most of its time (issue #14): the
// dynamic loader's own list of what it loaded says so. The frame shown is the whole clip's.
TEST(CliInfo, ABvhIsDescribedWithoutTheSolverAndItsFrameIsTheClips) {
  testing_files::ScratchDir dir;
  const std::string clip = dir.Write(
      "w.bvh",
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Knee\n\t{\n\t\tOFFSET 0 -10 0\n\t\tCHANNELS 1 Zrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -5 0\n"
      "\t\t}\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.25\n1 2 3 0 0 0 0\n4 5 6 90 0 0 0\n7 8 9 0 0 0 45\n");
  const CliRun run = testing_cli::Shell("LD_DEBUG=files LD_DEBUG_OUTPUT=" + dir.File("ld") + " " + MOCAPTOPO_CLI +
                                        " -q info --json --frame 1 " + clip);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["frames"], 3);
  EXPECT_EQ(info["frame"], 1);
  // Frame 1: the hips at (4, 5, 6) turned 90 degrees about Z; the knee, 10 below, swings to +X.
  EXPECT_EQ(info["xyz"][0], nlohmann::json::array({4.0, 5.0, 6.0}));
  EXPECT_NEAR(info["xyz"][1][0].get<double>(), 14.0, 1e-12);
  EXPECT_NEAR(info["xyz"][1][1].get<double>(), 5.0, 1e-12);
  std::string loaded;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    if (entry.path().filename().string().rfind("ld.", 0) == 0) loaded += testing_files::ReadAll(entry.path().string());
  }
  ASSERT_NE(loaded.find("libspdlog"), std::string::npos) << loaded;  // the list is the program's
  for (const char* library : {"mocaptopo_commands", "libceres", "libcholmod", "libassimp", "libgomp"}) {
    EXPECT_EQ(loaded.find(library), std::string::npos) << library;
  }
  const CliRun past = Cli("info --frame 3 " + clip);
  EXPECT_EQ(past.exit_code, 1);
  EXPECT_NE(past.out.find("the file has frames 0 to 2"), std::string::npos) << past.out;
}

// A C3D's analog channels (force plates, EMG), as info describes them.
TEST(CliInfo, C3dAnalogChannelsAreDescribed) {
  REQUIRE_SHARED_DATA(shared);
  const CliRun run = Cli("-q info --json " + (shared / "samples/c3d/others/Gait.c3d").string());
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json analog = nlohmann::json::parse(run.out)["analog"];
  EXPECT_EQ(analog["channels"], 28);
  EXPECT_EQ(analog["rate"], 1000.0);
  ASSERT_EQ(analog["labels"].size(), 28u);
  EXPECT_EQ(analog["labels"][0], "F1X");
  EXPECT_EQ(analog["units"][0], "N");
  const CliRun text = Cli("-q info " + (shared / "samples/c3d/others/Gait.c3d").string());
  EXPECT_NE(text.out.find("28 channels at 1000 Hz"), std::string::npos) << text.out;
}

TEST(CliInfo, BrokenFilesFailWithTheFileInTheMessage) {
  REQUIRE_SHARED_DATA(shared);
  for (const auto* file : {"c3d/others/Empty.c3d", "c3d/others/badParameterOffset.c3d",
                           "trc/Empty.trc", "trc/Truncated.trc"}) {
    const std::string path = (shared / "samples" / file).string();
    const CliRun run = Cli("info " + path);
    EXPECT_EQ(run.exit_code, 1) << file;
    EXPECT_NE(run.out.find(path), std::string::npos) << run.out;
  }
  const CliRun out_of_range = Cli("info --frame 5000 " + (shared / "samples/trc/MOTEK/T.trc").string());
  EXPECT_EQ(out_of_range.exit_code, 1);
  EXPECT_NE(out_of_range.out.find("out of range"), std::string::npos);
}

// TRC to C3D and back: what info reports of each is the same recording (labels, frames, rate,
// first frame, coordinates of a frame within 0.001 mm).
TEST(CliConvert, TrcToC3dAndBackKeepTheRecording) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string trc = (shared / "samples/trc/MOTEK/ballet_reduced.trc").string();
  const std::string c3d = dir.File("ballet.c3d"), back = dir.File("ballet.trc");
  ASSERT_EQ(Cli("-q convert " + trc + " " + c3d).exit_code, 0);
  ASSERT_EQ(Cli("-q convert " + c3d + " " + back).exit_code, 0);
  std::vector<nlohmann::json> infos;
  for (const std::string& file : {trc, c3d, back}) {
    const CliRun run = Cli("-q info --json --frame 3 " + file);
    ASSERT_EQ(run.exit_code, 0) << run.out;
    infos.push_back(nlohmann::json::parse(run.out));
  }
  EXPECT_EQ(infos[1]["format"], "C3D");
  for (const size_t k : {1u, 2u}) {
    SCOPED_TRACE(k);
    for (const char* field : {"frames", "points", "rate", "first_frame", "labels"}) {
      EXPECT_EQ(infos[k][field], infos[0][field]) << field;
    }
    ASSERT_EQ(infos[k]["xyz"].size(), infos[0]["xyz"].size());
    for (size_t p = 0; p < infos[0]["xyz"].size(); ++p) {
      ASSERT_EQ(infos[k]["xyz"][p].is_null(), infos[0]["xyz"][p].is_null()) << p;
      if (infos[0]["xyz"][p].is_null()) continue;
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(infos[k]["xyz"][p][axis].get<double>(), infos[0]["xyz"][p][axis].get<double>(), 1e-3);
      }
    }
  }
}

// virtual-markers writes its markers as C3D with their map; skeleton solves them.
TEST(CliConvert, VirtualMarkersWriteC3dThatSkeletonReads) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string clip = (shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh").string();
  const std::string c3d = dir.File("run.c3d");
  ASSERT_EQ(Cli("-q virtual-markers " + clip + " --seeds 1 --write-markers " + c3d).exit_code, 0);
  const CliRun info = Cli("-q info --json " + c3d);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const nlohmann::json i = nlohmann::json::parse(info.out);
  EXPECT_EQ(i["format"], "C3D");
  const nlohmann::json map = ReadJson(dir.File("run.segments.json"));
  EXPECT_EQ(i["points"].get<size_t>(), 4 * map["segments"].size());
  EXPECT_EQ(i["frames"], nlohmann::json::parse(Cli("-q info --json " + clip).out)["frames"]);
  const CliRun solved = Cli("-q skeleton " + c3d + " --segments " + dir.File("run.segments.json") + " -o " + dir.File("run.bvh"));
  EXPECT_EQ(solved.exit_code, 0) << solved.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.File("run.bvh")));
}

// The Bandai knees and elbows are exact hinges (one rotation channel each): the motion leaves
// their place along the axis free, and the report says which joints were set level with their
// neighbours there, and the axis. On the dance's virtual markers those are the four, and only.
TEST(CliSkeleton, TheReportNamesTheHingesLevelledWithTheirNeighbours) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string clip = (shared / "samples/bvh/bandai/dataset-1_dance-short_normal_001.bvh").string();
  ASSERT_EQ(Cli("-q virtual-markers " + clip + " --seeds 1 --write-markers " + dir.File("dance.c3d")).exit_code, 0);
  const CliRun solved = Cli("skeleton " + dir.File("dance.c3d") + " --segments " + dir.File("dance.segments.json") +
                            " -o " + dir.File("dance.bvh") + " --json " + dir.File("dance.json"));
  ASSERT_EQ(solved.exit_code, 0) << solved.out;
  EXPECT_NE(solved.out.find("set level with their neighbouring joints"), std::string::npos) << solved.out;
  std::set<std::string> levelled;
  const nlohmann::json report = ReadJson(dir.File("dance.json"));
  for (const auto& edge : report["edges"]) {
    if (!edge["hinge_levelled"].get<bool>()) {
      EXPECT_FALSE(edge.contains("hinge_axis_in_parent")) << edge;
      continue;
    }
    levelled.insert(edge["child"].get<std::string>());
    double norm_sq = 0.0;
    for (const auto& x : edge["hinge_axis_in_parent"]) norm_sq += x.get<double>() * x.get<double>();
    EXPECT_NEAR(norm_sq, 1.0, 1e-9) << edge;
  }
  EXPECT_EQ(levelled, (std::set<std::string>{"LowerLeg_L", "LowerLeg_R", "LowerArm_L", "LowerArm_R"}));
}

// synth writes its markers as C3D on request, and skeleton solves them as it solves the TRC.
TEST(CliConvert, SynthHumanoidAndSessionWriteC3d) {
  testing_files::ScratchDir dir;
  ASSERT_EQ(Cli("-q synth humanoid --frames 200 --c3d -o " + dir.File("h.c3d") + " --map " + dir.File("h.json")).exit_code, 0);
  const nlohmann::json info = nlohmann::json::parse(Cli("-q info --json " + dir.File("h.c3d")).out);
  EXPECT_EQ(info["format"], "C3D");
  EXPECT_EQ(info["frames"], 200);
  EXPECT_EQ(info["points"], 60);
  EXPECT_EQ(Cli("-q skeleton " + dir.File("h.c3d") + " --segments " + dir.File("h.json") + " -o " + dir.File("h.bvh")).exit_code, 0);
  ASSERT_EQ(Cli("-q synth session --seed 2 --frames 120 --c3d -o " + dir.File("session")).exit_code, 0);
  for (const char* trial : {"rom", "reach", "wave", "steps"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() / "session" / (std::string(trial) + ".c3d"))) << trial;
  }
}

TEST(CliConvert, BadInputOrOutputFailsAndWritesNothing) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string trc = (shared / "samples/trc/MOTEK/ballet_reduced.trc").string();
  const CliRun extension = Cli("convert " + trc + " " + dir.File("out.obj"));
  EXPECT_EQ(extension.exit_code, 1);
  EXPECT_NE(extension.out.find("use .c3d or .trc"), std::string::npos) << extension.out;
  const CliRun broken = Cli("convert " + (shared / "samples/trc/Truncated.trc").string() + " " + dir.File("out.c3d"));
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.out.find("Truncated.trc"), std::string::npos) << broken.out;
  const CliRun bvh = Cli("convert " + (shared / "samples/cmu/01_01.bvh").string() + " " + dir.File("out.c3d"));
  EXPECT_EQ(bvh.exit_code, 1);
  EXPECT_NE(bvh.out.find("marker recordings"), std::string::npos) << bvh.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// convert writes the points only: a C3D's force-plate channels are said to be left behind, and a
// file is never written over itself, which would lose them.
TEST(CliConvert, WhatIsNotCarriedOverIsSaidAndNeverWrittenOverItsInput) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::filesystem::path fp1 = shared / "samples/c3d/c3d.org/sample15/FP1.C3D";
  const CliRun converted = Cli("convert " + fp1.string() + " " + dir.File("fp1.c3d"));
  EXPECT_EQ(converted.exit_code, 0) << converted.out;
  EXPECT_NE(converted.out.find("12 analog channels (600 Hz"), std::string::npos) << converted.out;
  EXPECT_NE(converted.out.find("not carried over"), std::string::npos) << converted.out;
  const CliRun markers_only = Cli("convert " + (shared / "samples/trc/MOTEK/T.trc").string() + " " + dir.File("t.c3d"));
  EXPECT_EQ(markers_only.exit_code, 0) << markers_only.out;
  EXPECT_EQ(markers_only.out.find("analog"), std::string::npos) << markers_only.out;

  const std::string copy = dir.File("copy.c3d");
  std::filesystem::copy_file(fp1, copy);
  const auto size = std::filesystem::file_size(copy);
  for (const std::string& out : {copy, dir.path().string() + "/./copy.c3d"}) {
    const CliRun over = Cli("convert " + copy + " " + out);
    EXPECT_EQ(over.exit_code, 1) << over.out;
    EXPECT_NE(over.out.find("is also an input of this run"), std::string::npos) << over.out;
    EXPECT_EQ(std::filesystem::file_size(copy), size);
  }
  EXPECT_EQ(std::filesystem::file_size(copy), std::filesystem::file_size(fp1));
}

// An output named like one of the run's inputs (a slip: `--json trial.trc`) fails before any
// work and leaves the input as it was, in every command that reads and writes files.
TEST(CliOutputs, AnOutputThatIsAnInputFailsAndLeavesItWhole) {
  testing_files::ScratchDir dir;
  const std::string trc = dir.File("h.trc"), map = dir.File("h.json");
  ASSERT_EQ(Cli("-q synth humanoid --frames 200 -o " + trc + " --map " + map).exit_code, 0);
  const std::string bvh = dir.File("h.bvh");
  ASSERT_EQ(Cli("-q skeleton " + trc + " --segments " + map + " -o " + bvh).exit_code, 0);
  const std::string trc_text = testing_files::ReadAll(trc), map_text = testing_files::ReadAll(map),
                    bvh_text = testing_files::ReadAll(bvh);
  for (const std::string& args :
       {"skeleton " + trc + " --segments " + map + " -o " + bvh + " --json " + trc,
        "skeleton " + trc + " --segments " + map + " -o " + bvh + " --json " + dir.path().string() + "/./h.json",
        "skeleton " + trc + " --segments " + map + " -o " + trc, "segments " + trc + " -o " + trc,
        "topology " + bvh + " --json " + bvh, "convert " + trc + " " + trc}) {
    const CliRun run = Cli(args);
    EXPECT_EQ(run.exit_code, 1) << args << "\n" << run.out;
    EXPECT_NE(run.out.find("is also an input of this run"), std::string::npos) << args << "\n" << run.out;
    EXPECT_EQ(testing_files::ReadAll(trc), trc_text) << args;
    EXPECT_EQ(testing_files::ReadAll(map), map_text) << args;
    EXPECT_EQ(testing_files::ReadAll(bvh), bvh_text) << args;
  }
}

}  // namespace

namespace {

TEST(CliSkeleton, BalletGivesABvhAReportAndAGltf) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string bvh = dir.File("ballet.bvh"), report = dir.File("report.json"), gltf = dir.File("ballet.gltf");
  const CliRun run = Cli("-q skeleton " + (shared / "samples/trc/MOTEK/ballet_reduced.trc").string() +
                         " --markerset cmu41 -o " + bvh + " --json " + report + " --gltf " + gltf);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json["segments"].size(), 15u);
  EXPECT_EQ(json["root"], "Pelvis");
  EXPECT_EQ(json["weights"], "joint");
  ASSERT_EQ(json["edges"].size(), 14u);
  for (const auto& e : json["edges"]) {
    EXPECT_EQ(e["joint_centre_mean_mm"].size(), 3u);
    EXPECT_TRUE(e["weight"].is_number());
    EXPECT_GT(e["confidence"].get<double>(), 0.0);  // every tree edge beats its replacement
  }
  EXPECT_EQ(json["segment_fits"]["Thigh_L"]["model"], "axis");
  EXPECT_EQ(json["segment_fits"]["Shank_L"]["model"], "rigid");
  EXPECT_LT(json["segment_fits"]["Head"]["fit_rms_mm"].get<double>(), 10.0);
  // Both files read back: ours as BVH, the glTF through info-less import in mocap_io tests.
  const CliRun info = Cli("-q info --json " + bvh);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_EQ(nlohmann::json::parse(info.out)["points"], 15);
  EXPECT_EQ(nlohmann::json::parse(info.out)["frames"], 100);
  EXPECT_TRUE(std::filesystem::exists(gltf));
}

// The skeleton's motion carries real recordings' markers near where they were seen. Whole
// Gauss-Newton steps raised the cost in a third of 01_01.c3d's frames (its markers 10.8 mm rms
// from the skeleton's, 182 mm at worst; now 8.1 and 116) and ran PlugInC3D.c3d's astray (30.5
// mm rms, 1 316 at worst; now 3.2 and 72): a step that raises the cost is halved.
TEST(CliSkeleton, RealRecordingsMarkersStayNearTheSkeleton) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const struct {
    const char *file, *markerset;
    double rms, largest;
  } cases[] = {{"samples/cmu/01_01.c3d", "cmu41", 9.5, 150.0},
               {"samples/c3d/c3d.org/sample09/PlugInC3D.c3d", "plugin-gait", 8.0, 200.0}};
  for (const auto& c : cases) {
    const std::string report = dir.File("report.json");
    const CliRun run = Cli("-q skeleton " + (shared / c.file).string() + " --markerset " + c.markerset + " -o " +
                           dir.File("out.bvh") + " --json " + report);
    ASSERT_EQ(run.exit_code, 0) << c.file << ": " << run.out;
    const nlohmann::json trial = ReadJson(report)["trials"].at(0);
    EXPECT_LT(trial["marker_rms_mm"].get<double>(), c.rms) << c.file;
    EXPECT_LT(trial["marker_max_mm"].get<double>(), c.largest) << c.file;
  }
}

// The embedded default of the README's first command: a made-up humanoid's markers -> skeleton.
TEST(CliSkeleton, SynthHumanoidGivesItsOwnTree) {
  testing_files::ScratchDir dir;
  const std::string trc = dir.File("h.trc"), map = dir.File("h.json"), truth = dir.File("truth.json"),
                    clip = dir.File("clip.bvh"), bvh = dir.File("out.bvh"), report = dir.File("report.json");
  const CliRun synth = Cli("synth humanoid --seed 2 -o " + trc + " --map " + map + " --truth " + truth + " --bvh " + clip);
  ASSERT_EQ(synth.exit_code, 0) << synth.out;
  const CliRun info = Cli("-q info --json " + trc);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_EQ(nlohmann::json::parse(info.out)["points"], 60);
  EXPECT_EQ(nlohmann::json::parse(info.out)["frames"], 600);
  EXPECT_EQ(nlohmann::json::parse(info.out)["rate"], 60.0);
  EXPECT_EQ(nlohmann::json::parse(Cli("-q info --json " + clip).out)["points"], 15);
  ASSERT_EQ(Cli("synth humanoid --markers 5 -o " + dir.File("five.trc")).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(Cli("-q info --json " + dir.File("five.trc")).out)["points"], 75);
  const CliRun skeleton = Cli("-q skeleton " + trc + " --segments " + map + " -o " + bvh + " --json " + report);
  ASSERT_EQ(skeleton.exit_code, 0) << skeleton.out;
  EXPECT_EQ(ReadJson(report)["root"], "Pelvis");
  const CliRun eval = Cli("eval " + report + " " + truth);
  EXPECT_NE(eval.out.find("14 / 14"), std::string::npos) << eval.out;
  EXPECT_NE(Cli("synth --help").out.find("humanoid"), std::string::npos);
}

// Sessions of clips with their trials alone: each edge's evidence names the trial it is from
// (-1 for the session's tree), so rates can be told apart by kind of trial.
// The README's first command ends in scripts/demo.sh: the main job on generated data. It runs
// whole and scores every tree it prints.
TEST(Demo, TheReadmesMainJobRunsAndScoresItsTrees) {
  testing_files::ScratchDir dir;
  const CliRun run = Shell("MOCAPTOPO=" + std::string(MOCAPTOPO_CLI) + " MOCAPTOPO_DATASETS=" + dir.File("data") +
                           " bash " + std::string(MOCAPTOPO_SOURCE_DIR) + "/scripts/demo.sh");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  // The humanoid alone and both sessions' skeletons exact; the torso of the paper's experiment.
  size_t exact = 0;
  for (size_t at = run.out.find("14 / 14 edges correct"); at != std::string::npos;
       at = run.out.find("14 / 14 edges correct", at + 1)) {
    ++exact;
  }
  EXPECT_GE(exact, 3u) << run.out;
  EXPECT_NE(run.out.find("2 sessions, 8 trials: 8 solved, 0 reused, 0 failed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("4 / 4 edges correct"), std::string::npos) << run.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() / "data" / "archive-out" / "summary.json"));
}

TEST(CliVirtualMarkers, ASessionsEdgeEvidenceNamesItsTrialAndEdge) {
  testing_files::ScratchDir dir;
  ASSERT_EQ(Cli("-q synth session --seed 2 --frames 150 -o " + dir.File("s")).exit_code, 0);
  const std::string report = dir.File("vm.json");
  const CliRun run = Cli("-q virtual-markers " + dir.File("s/rom.clip.bvh") + " " + dir.File("s/reach.clip.bvh") +
                         " --seeds 2 --alone --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json json = ReadJson(report);
  ASSERT_EQ(json["trials"].size(), 2u);
  ASSERT_EQ(json["per_seed"].size(), 2u);
  for (const auto& seed : json["per_seed"]) {
    std::set<int> trials;
    std::set<std::string> session_names;
    size_t session_edges = 0;
    for (const auto& e : seed["edge_evidence"]) {
      ASSERT_EQ(e.size(), 11u) << e;
      // A best share means a listed alternative.
      if (e[3].get<double>() > 0.0) {
        EXPECT_GE(e[10].get<int>(), 1) << e;
      }
      const int trial = e[8].get<int>();
      const std::string edge = e[9].get<std::string>();
      const size_t dash = edge.find('-');
      ASSERT_NE(dash, std::string::npos) << e;
      EXPECT_NE(edge.substr(0, dash), edge.substr(dash + 1)) << e;
      if (trial < 0) {
        EXPECT_TRUE(session_names.insert(edge).second) << "listed twice: " << e;
      }
      EXPECT_EQ(e[0].get<bool>(), trial >= 0) << e;
      EXPECT_LT(trial, 2) << e;
      if (trial >= 0) trials.insert(trial);
      session_edges += trial < 0 && !e[6].get<bool>();
    }
    EXPECT_EQ(trials, (std::set<int>{0, 1}));
    EXPECT_EQ(session_edges, 14u);  // the humanoid's tree
  }
}

TEST(CliVirtualMarkers, CountsTreesAndSaysWhichEdgesWereMissed) {
  testing_files::ScratchDir dir;
  const std::string clip = dir.File("clip.bvh"), report = dir.File("vm.json");
  ASSERT_EQ(Cli("synth humanoid --seed 3 --frames 300 -o " + dir.File("h.trc") + " --bvh " + clip).exit_code, 0);
  const CliRun run = Cli("virtual-markers " + clip + " --seeds 3 --noise 3 --markers 5 --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("exact tree"), std::string::npos) << run.out;
  nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json["seeds"], 3);
  EXPECT_EQ(json["markers_per_segment"], 5);
  EXPECT_EQ(json["edges_total"], 42);
  EXPECT_GE(json["exact_trees"].get<int>(), 2);
  EXPECT_GT(json["joint_centre_error_mm"]["median"].get<double>(), 0.0);
  // At 20 mm edges are lost, and what each seed missed adds up to the edges not right and to the
  // counts by edge.
  ASSERT_EQ(Cli("virtual-markers " + clip + " --seeds 3 --noise 20 --json " + report).exit_code, 0);
  json = ReadJson(report);
  ASSERT_EQ(json["per_seed"].size(), 3u);
  size_t missed = 0, took = 0, counted = 0;
  for (const auto& s : json["per_seed"]) {
    missed += s["missed"].size();
    took += s["took"].size();
  }
  for (const auto& [edge, n] : json["missed"].items()) counted += n.get<size_t>();
  EXPECT_GT(missed, 0u);
  EXPECT_EQ(missed, 42u - json["edges_right"].get<size_t>());
  EXPECT_EQ(took, missed);  // a tree swaps edges one for one
  EXPECT_EQ(counted, missed);
  EXPECT_EQ(Cli("virtual-markers " + dir.File("h.trc")).exit_code, 1);  // not a BVH
}

// --model picks the pose model the tree is found with; the report says which each segment got.
// Metres stored as millimetres make a person 1.8 mm tall, and millimetres stated as metres 1.8 km:
// the solve would go on without a word. Reading the trial says the units may be wrong; the
// file as written says nothing.
TEST(CliSkeleton, UnitsThatMakeNoBodyAreSaidToBeWrong) {
  testing_files::ScratchDir dir;
  const std::string trc = dir.File("h.trc"), map = dir.File("h.json");
  ASSERT_EQ(Cli("-q synth humanoid --frames 100 -o " + trc + " --map " + map).exit_code, 0);
  const std::string text = testing_files::ReadAll(trc);
  // The same samples stated in metres (the header's units, row 3, column 5).
  std::string stated_m = text;
  const size_t header = stated_m.find("\tmm\t");
  ASSERT_NE(header, std::string::npos);
  stated_m.replace(header, 4, "\tm\t");
  // The samples divided by 1 000, as a file in metres labelled mm holds them.
  std::istringstream in(text);
  std::string in_metres, line;
  for (int row = 0; std::getline(in, line); ++row) {
    if (row >= 6 && !line.empty()) {
      std::istringstream cells(line);
      std::string cell, out;
      for (int c = 0; std::getline(cells, cell, '\t'); ++c) {
        out += (c ? "\t" : "") + (c >= 2 && !cell.empty() ? std::to_string(std::stod(cell) / 1000.0) : cell);
      }
      line = out;
    }
    in_metres += line + "\n";
  }
  const auto Said = [&](const std::string& name, const std::string& content) {
    return Cli("skeleton " + dir.Write(name, content) + " --segments " + map + " -o " + dir.File("out.bvh")).out;
  };
  EXPECT_EQ(Said("clean.trc", text).find("units"), std::string::npos);
  const std::string large = Said("large.trc", stated_m), small = Said("small.trc", in_metres);
  EXPECT_NE(large.find("far more than a body: the file's units (m) may be wrong"), std::string::npos) << large;
  EXPECT_NE(small.find("far less than a body: the file's units (mm) may be wrong (metres stored as millimetres?)"),
            std::string::npos)
      << small;
}

TEST(CliSkeleton, ModelsAndWeights) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string trc = (shared / "samples/trc/MOTEK/ballet_reduced.trc").string();
  const std::string bvh = dir.File("b.bvh"), report = dir.File("r.json");
  // The paper's 2-D SPM: MI weights, joints still from the 3-D fits.
  CliRun run = Cli("-q skeleton " + trc + " --markerset cmu41 --model spm --view xy -o " + bvh + " --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  nlohmann::json json = ReadJson(report);
  EXPECT_EQ(json["model"], "spm");
  EXPECT_EQ(json["weights"], "mi");
  EXPECT_EQ(json["edges"].size(), 14u);
  EXPECT_EQ(json["segment_fits"]["Head"]["model"], "spm");
  EXPECT_GT(json["segment_fits"]["Head"]["fit_rms_mm"].get<double>(), 0.0);
  EXPECT_EQ(json["segment_fits"]["Thigh_L"]["skeleton_model"], "axis");
  // Joint weights need 3-D poses.
  run = Cli("skeleton " + trc + " --markerset cmu41 --model spm --weights joint -o " + dir.File("x.bvh"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("needs 3-D poses"), std::string::npos) << run.out;
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.bvh")));
  // Rigid only: the 2-marker thighs are left out, with a warning; every other segment is rigid.
  run = Cli("skeleton " + trc + " --markerset cmu41 --model rigid -o " + bvh + " --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("segment Thigh_L left out: fewer than 3"), std::string::npos) << run.out;
  json = ReadJson(report);
  EXPECT_EQ(json["segments"].size(), 13u);
  for (const auto& [name, fit] : json["segment_fits"].items()) EXPECT_EQ(fit["model"], "rigid") << name;
  // MI of 3-D relative motion.
  run = Cli("-q skeleton " + trc + " --markerset cmu41 --weights mi -o " + bvh + " --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  json = ReadJson(report);
  EXPECT_EQ(json["model"], "auto");
  EXPECT_EQ(json["weights"], "mi");
  EXPECT_EQ(json["mi_method"], "sampled");
  EXPECT_EQ(json["mi_tolerance"], 0.05);
  EXPECT_EQ(json["mi_references"], 4096);
  EXPECT_EQ(json["segment_fits"]["Shank_L"]["model"], "rigid");
  EXPECT_EQ(json["mi"].size(), 15u);
  run = Cli("-q skeleton " + trc + " --markerset cmu41 --weights mi --mi exact -o " + bvh + " --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  json = ReadJson(report);
  EXPECT_EQ(json["mi_method"], "exact");
  EXPECT_FALSE(json.contains("mi_references"));
  EXPECT_FALSE(json.contains("mi_tolerance"));
}

// skeleton on a shared recording that it must refuse: the exit code, the messages, no output.
void ExpectSkeletonRefuses(const std::string& recording, const std::string& markerset, int exit_code,
                           const std::vector<std::string>& messages) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const CliRun run = Cli("skeleton " + (shared / "samples" / recording).string() + " --markerset " +
                         markerset + " -o " + dir.File("out.bvh"));
  EXPECT_EQ(run.exit_code, exit_code);
  for (const std::string& message : messages) EXPECT_NE(run.out.find(message), std::string::npos) << run.out;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.bvh")));
}

TEST(CliSkeleton, AMarkerSetTheFileDoesNotUseSaysWhatTheFileHas) {
  ExpectSkeletonRefuses("trc/Gait.trc", "plugin-gait", 1,
                        {"found 0", "its labels: R.Shoulder, R.Offset", "--segments MAP.json"});
}

TEST(CliSkeleton, AStaticTPoseIsTooLittleMotion) {
  ExpectSkeletonRefuses("trc/MOTEK/T.trc", "cmu41", 3, {"too little motion"});
}

// 90 % of the samples gone: hardly a frame has a segment's 3 markers, so no pair can be weighed.
TEST(CliSkeleton, MostlyGapsIsTooLittleMotion) {
  testing_files::ScratchDir dir;
  const std::string trc = dir.File("h.trc"), map = dir.File("h.json"), bvh = dir.File("out.bvh");
  ASSERT_EQ(Cli("synth humanoid --missing 0.9 -o " + trc + " --map " + map).exit_code, 0);
  const CliRun run = Cli("skeleton " + trc + " --segments " + map + " -o " + bvh);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.out.find("no two segments are posed together in more than"), std::string::npos) << run.out;
  EXPECT_FALSE(std::filesystem::exists(bvh));
}

TEST(CliSkeleton, NeedsAMapAndReadsOne) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string trc = (shared / "samples/trc/MOTEK/ballet_reduced.trc").string();
  EXPECT_NE(Cli("skeleton " + trc + " -o " + dir.File("a.bvh")).exit_code, 0);
  const std::string map = dir.Write("map.json", R"({"segments": {"Arm": ["LSHO", "LUPA", "LELB"],
      "Forearm": ["LELB", "LFRM", "LWRA", "LWRB"], "Hand": ["LWRA", "LWRB", "LFIN"]}})");
  const std::string report = dir.File("r.json");
  const CliRun run = Cli("-q skeleton " + trc + " --segments " + map + " -o " + dir.File("b.bvh") + " --json " + report);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  std::set<std::set<std::string>> edges;
  const nlohmann::json report_json = ReadJson(report);
  for (const auto& e : report_json["edges"]) {
    edges.insert({e["parent"].get<std::string>(), e["child"].get<std::string>()});
  }
  EXPECT_EQ(edges, (std::set<std::set<std::string>>{{"Arm", "Forearm"}, {"Forearm", "Hand"}}));
  EXPECT_EQ(Cli("-q skeleton " + trc + " --segments " + dir.Write("bad.json", "{") + " -o " + dir.File("c.bvh")).exit_code, 1);
}

TEST(CliTopology, BvhClipGivesItsHierarchyWithoutTheGroundRoot) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string json = dir.File("t.json");
  const CliRun run = Cli("-q topology " + (shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh").string() +
                         " --json " + json + " --root Hips");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json t = ReadJson(json);
  EXPECT_EQ(t["segments"].size(), 21u);
  EXPECT_EQ(t["root"], "Hips");
  EXPECT_EQ(t["edges"].size(), 20u);
  EXPECT_FALSE(t["notes"].empty());
  EXPECT_EQ(t["weights"], "mi");
  const CliRun joint = Cli("-q topology " + (shared / "samples/bvh/bandai/dataset-1_run_normal_001.bvh").string() +
                           " --weights joint --json " + json);
  ASSERT_EQ(joint.exit_code, 0) << joint.out;
  EXPECT_EQ(ReadJson(json)["weights"], "joint");
}

// A topology report's edges, each as the set of its two ends.
std::set<std::set<std::string>> UndirectedEdges(const nlohmann::json& report) {
  std::set<std::set<std::string>> edges;
  for (const auto& e : report["edges"]) edges.insert({e["parent"].get<std::string>(), e["child"].get<std::string>()});
  return edges;
}

// The largest difference between two reports' MI matrices.
double LargestMiDifference(const nlohmann::json& a, const nlohmann::json& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a["mi"].size(); ++i) {
    for (size_t j = 0; j < a["mi"].size(); ++j) {
      worst = std::max(worst, std::abs(a["mi"][i][j].get<double>() - b["mi"][i][j].get<double>()));
    }
  }
  return worst;
}

// The dance clip's 1901 frames are more than --mi sampled sums exactly (1 024), so the two ways
// differ, by little: the same tree, and every MI within four of its standard errors (an MI is a
// difference of three entropies, each drawn to --mi-tolerance: 1.22 tolerances), at the default
// tolerance (0.05) and at 0.01.
TEST(CliTopology, SampledMiGivesTheExactTreeOnEveryFrame) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const std::string clip = (shared / "samples/bvh/bandai/dataset-1_dance-short_normal_001.bvh").string();
  ASSERT_EQ(Cli("-q topology " + clip + " --replicas 0 --mi exact --json " + dir.File("exact.json")).exit_code, 0);
  ASSERT_EQ(Cli("-q topology " + clip + " --replicas 0 --json " + dir.File("sampled.json")).exit_code, 0);
  const nlohmann::json exact = ReadJson(dir.File("exact.json")), sampled = ReadJson(dir.File("sampled.json"));
  EXPECT_EQ(exact["mi_method"], "exact");
  EXPECT_EQ(sampled["mi_method"], "sampled");
  EXPECT_FALSE(exact.contains("mi_tolerance"));
  EXPECT_EQ(sampled["mi_tolerance"], 0.05);
  EXPECT_EQ(exact["edges"].size(), 20u);
  EXPECT_EQ(UndirectedEdges(sampled), UndirectedEdges(exact));
  EXPECT_GT(LargestMiDifference(exact, sampled), 0.0);
  EXPECT_LT(LargestMiDifference(exact, sampled), 4.0 * 1.22 * 0.05);
  ASSERT_EQ(Cli("-q topology " + clip + " --replicas 0 --mi-tolerance 0.01 --json " + dir.File("finer.json")).exit_code, 0);
  const nlohmann::json finer = ReadJson(dir.File("finer.json"));
  EXPECT_EQ(finer["mi_tolerance"], 0.01);
  EXPECT_EQ(UndirectedEdges(finer), UndirectedEdges(exact));
  EXPECT_LT(LargestMiDifference(exact, finer), 4.0 * 1.22 * 0.01);
  EXPECT_EQ(Cli("-q topology " + clip + " --mi fast").exit_code, 2);
  EXPECT_EQ(Cli("-q topology " + clip + " --mi-references 8").exit_code, 2);
  EXPECT_EQ(Cli("-q topology " + clip + " --mi-tolerance 0").exit_code, 2);
}

// The alternatives of a topology report's edge parent -> child, each as the set of its two ends;
// nullopt when the report has no such edge. Every edge must carry "alternatives".
std::optional<std::set<std::set<std::string>>> AlternativesOf(const nlohmann::json& report, const std::string& parent,
                                                             const std::string& child) {
  std::optional<std::set<std::set<std::string>>> found;
  for (const auto& e : report["edges"]) {
    EXPECT_TRUE(e.contains("alternatives")) << e.dump();
    if (e["parent"] != parent || e["child"] != child) continue;
    found.emplace();
    for (const auto& a : e["alternatives"]) found->insert({a["parent"].get<std::string>(), a["child"].get<std::string>()});
  }
  return found;
}

// 01_01.bvh's known motion cannot tell the left hand's joint to the upper arm from the true one
// to the forearm, nor the right thumb's to the finger base from the true one to the hand: each
// pair turns about a point fixed in both, exactly. The report lists the true edge among each
// wrong edge's alternatives: by the half-samples, or as an exact joint as well.
TEST(CliTopology, BvhWrongEdgeListsTheTrueEdgeAmongItsAlternatives) {
  REQUIRE_SHARED_DATA(shared);
  testing_files::ScratchDir dir;
  const CliRun run = Cli("-v topology " + (shared / "samples/cmu/01_01.bvh").string() + " --replicas 10 --json " +
                         dir.File("t.json"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json report = ReadJson(dir.File("t.json"));
  // The file's own hierarchy of the arms (its shoulders are merged into Spine1, locked to it).
  std::set<std::set<std::string>> truth;
  for (const std::string side : {"Left", "Right"}) {
    const std::string s = side.substr(0, 1);
    truth.insert({{"Spine1", side + "Arm"}, {side + "Arm", side + "ForeArm"}, {side + "ForeArm", side + "Hand"},
                  {side + "Hand", side + "FingerBase"}, {side + "FingerBase", s + "Fingers"}, {side + "Hand", s + "Thumb"}});
  }
  const auto in_arms = [](const std::string& name) {
    for (const char* part : {"Arm", "Hand", "Finger", "Thumb"}) {
      if (name.find(part) != std::string::npos) return true;
    }
    return false;
  };
  int wrong = 0;
  for (const auto& e : report["edges"]) {
    const std::string parent = e["parent"], child = e["child"];
    if (!in_arms(parent) || !in_arms(child) || truth.count({parent, child})) continue;
    ++wrong;
    const auto alternatives = AlternativesOf(report, parent, child);
    ASSERT_TRUE(alternatives);
    EXPECT_TRUE(std::any_of(alternatives->begin(), alternatives->end(), [&](const auto& a) { return truth.count(a) > 0; }))
        << parent << " -> " << child << ": " << e.dump();
    EXPECT_NE(run.out.find("edge " + parent + " -> " + child + " is not decided by the data"), std::string::npos) << run.out;
  }
  EXPECT_GE(wrong, 1) << "the misses this test pins are gone: " << run.out;
  const auto thumb = AlternativesOf(report, "RightFingerBase", "RThumb");
  if (thumb) {
    EXPECT_TRUE(thumb->count({"RightHand", "RThumb"})) << run.out;
  }
  // The half-samples take most of the run: the log follows them (each at -v).
  EXPECT_NE(run.out.find("half-sample 1 of 10 weighed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("half-sample 10 of 10 weighed"), std::string::npos) << run.out;
}

// The paper's 2-D path says which edges its data cannot decide: half-samples of the frames. A
// torso of seed 1048 (not among the seeds the thresholds were chosen on) hangs S2 from S5; the
// report lists S1-S2, the true edge, as its alternative, and draws it dashed. With a tenth of the
// noise every edge is decided.
TEST(CliTopology, Points2dEdgesTheDataCannotDecideListTheirAlternatives) {
  testing_files::ScratchDir dir;
  ASSERT_EQ(Cli("synth torso5 --seed 1048 -o " + dir.File("t.csv")).exit_code, 0);
  const CliRun run = Cli("topology " + dir.File("t.csv") + " --json " + dir.File("t.json") + " --figures " + dir.File("fig"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto alternatives = AlternativesOf(ReadJson(dir.File("t.json")), "S5", "S2");
  ASSERT_TRUE(alternatives) << "the miss this test pins is gone: " << run.out;
  EXPECT_TRUE(alternatives->count({"S1", "S2"})) << run.out;
  EXPECT_NE(run.out.find("edge S5 -> S2 is not decided by the data"), std::string::npos) << run.out;
  EXPECT_NE(testing_files::ReadAll(dir.File("fig") + "/tree.svg").find("stroke-dasharray"), std::string::npos);

  ASSERT_EQ(Cli("synth torso5 --seed 1048 --noise 0.1 -o " + dir.File("quiet.csv")).exit_code, 0);
  ASSERT_EQ(Cli("-q topology " + dir.File("quiet.csv") + " --json " + dir.File("quiet.json")).exit_code, 0);
  const nlohmann::json quiet = ReadJson(dir.File("quiet.json"));
  for (const auto& e : quiet["edges"]) EXPECT_TRUE(e["alternatives"].empty()) << e.dump();
  ASSERT_EQ(Cli("-q topology " + dir.File("t.csv") + " --replicas 0 --json " + dir.File("none.json")).exit_code, 0);
  EXPECT_FALSE(ReadJson(dir.File("none.json"))["edges"][0].contains("alternatives"));
}

// The paper's 2-D MI sums the same two ways: a random 8-segment body over 3 000 frames, within
// the same four standard errors at the default tolerance.
TEST(CliTopology, SampledMiOnPoints2dKeepsTheTrueTree) {
  testing_files::ScratchDir dir;
  const std::string points = dir.File("r.csv"), truth = dir.File("truth.json");
  ASSERT_EQ(Cli("synth random --segments 8 --frames 3000 --seed 41 -o " + points + " --truth " + truth).exit_code, 0);
  ASSERT_EQ(Cli("-q topology " + points + " --replicas 0 --mi exact --json " + dir.File("exact.json")).exit_code, 0);
  ASSERT_EQ(Cli("-q topology " + points + " --replicas 0 --json " + dir.File("sampled.json")).exit_code, 0);
  const nlohmann::json exact = ReadJson(dir.File("exact.json")), sampled = ReadJson(dir.File("sampled.json"));
  EXPECT_EQ(exact["mi_method"], "exact");
  EXPECT_EQ(sampled["mi_method"], "sampled");
  EXPECT_EQ(UndirectedEdges(exact), UndirectedEdges(ReadJson(truth)));
  EXPECT_EQ(UndirectedEdges(sampled), UndirectedEdges(exact));
  EXPECT_GT(LargestMiDifference(exact, sampled), 0.0);
  EXPECT_LT(LargestMiDifference(exact, sampled), 4.0 * 1.22 * 0.05);
}

}  // namespace

namespace {

TEST(CliFigures, TopologyAndSkeletonWriteAllSixPicturesAndDot) {
  testing_files::ScratchDir dir;
  const std::string points = dir.File("t.csv");
  ASSERT_EQ(Cli("synth torso5 --seed 3 -o " + points).exit_code, 0);
  const CliRun run = Cli("-q topology " + points + " --figures " + dir.File("fig") + " --dot " + dir.File("t.dot"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  for (const char* f : {"mi.svg", "mi.png", "tree.svg", "tree.png", "frames.svg", "frames.png"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir.File("fig")) / f)) << f;
  }
  EXPECT_NE(testing_files::ReadAll(dir.File("t.dot")).find("digraph"), std::string::npos);
}

}  // namespace
