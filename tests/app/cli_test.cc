// The mocaptopo command line, run as a user would run it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../mocap_io/test_files.h"

namespace {

struct CliRun {
  int exit_code;
  std::string out;  // stdout and stderr together
};

CliRun Cli(const std::string& args) {
  const std::string command = std::string(MOCAPTOPO_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(testing_files::ReadAll(path));
}

TEST(Cli, HelpNamesEverySubcommand) {
  const CliRun run = Cli("--help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* sub : {"synth", "topology", "eval"}) {
    EXPECT_NE(run.out.find(sub), std::string::npos) << sub;
  }
  EXPECT_NE(Cli("topology --help").out.find("--json"), std::string::npos);
  EXPECT_NE(Cli("synth --help").out.find("points2d"), std::string::npos);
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

}  // namespace
