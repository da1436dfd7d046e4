// What real clients make of `skeleton --export`: the Khronos glTF validator and three.js's
// GLTFLoader, run under node from tests/js (its package.json pins them; scripts/test.sh installs
// them with npm ci). Skips, saying why, where node or those packages are absent.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../mocap_io/test_files.h"
#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using testing_cli::Cli;
using testing_cli::CliRun;
using testing_cli::Shell;

const fs::path kJs = fs::path(MOCAPTOPO_SOURCE_DIR) / "tests" / "js";

// The checker's report on one file, or a skip reason.
nlohmann::json Check(const std::string& file) {
  const CliRun run = Shell("node " + (kJs / "check-gltf.mjs").string() + " " + file);
  EXPECT_EQ(run.exit_code, 0) << run.out;
  return nlohmann::json::parse(run.out.substr(run.out.find('{')));
}

TEST(GltfClients, ValidatorAndThreeJsSeeASkinnedSkeletonWithItsClip) {
  if (Shell("command -v node >/dev/null").exit_code != 0) GTEST_SKIP() << "node not found (Debian's nodejs)";
  if (!fs::is_directory(kJs / "node_modules" / "gltf-validator") || !fs::is_directory(kJs / "node_modules" / "three")) {
    GTEST_SKIP() << "npm packages missing: run 'npm ci --prefix tests/js' (scripts/test.sh does)";
  }
  testing_files::ScratchDir dir;
  const std::string trc = dir.File("body.trc"), map = dir.File("map.json");
  ASSERT_EQ(Cli("-q synth humanoid --seed 3 --frames 300 -o " + trc + " --map " + map).exit_code, 0);
  const std::string glb = dir.File("body.glb"), gltf = dir.File("body.gltf");
  ASSERT_EQ(Cli("-q skeleton " + trc + " --segments " + map + " -o " + dir.File("a.bvh") + " --export " + glb).exit_code, 0);
  ASSERT_EQ(Cli("-q skeleton " + trc + " --segments " + map + " -o " + dir.File("b.bvh") + " --gltf " + gltf).exit_code, 0);
  for (const std::string& file : {glb, gltf}) {
    SCOPED_TRACE(file);
    const nlohmann::json report = Check(file);
    EXPECT_EQ(report["validator"]["errors"], 0) << report["validator"]["messages"];
    EXPECT_EQ(report["validator"]["warnings"], 0) << report["validator"]["messages"];
  }
  const nlohmann::json three = Check(glb)["three"];
  EXPECT_EQ(three["bones"], 15) << three;  // one bone a segment of the humanoid
  EXPECT_EQ(three["skinned_meshes"], 1);
  EXPECT_EQ(three["animations"], 1);
  EXPECT_EQ(three["tracks"], 15 * 3);  // position, rotation and scale a bone
  EXPECT_NEAR(three["duration"].get<double>(), 299.0 / 60.0, 1e-3);  // 300 frames at 60 Hz
}

}  // namespace
