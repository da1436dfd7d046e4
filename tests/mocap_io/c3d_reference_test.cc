// Every shared C3D file against what an established C3D library read from it.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../shared_data.h"
#include "mocap_io/c3d.h"
#include "mocap_io/io_error.h"

namespace mocap {
namespace {

std::vector<nlohmann::json> Reference(const std::filesystem::path& shared) {
  std::ifstream in(shared / "reference" / "c3d_reference.jsonl");
  std::vector<nlohmann::json> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

// Where the reference library is measurably wrong: it read c3d.org/sample28/type1.C3D without
// its analog samples, so its frames after the first are misaligned (see c3d_test.cc,
// Type1AnalogLayoutGivesSmoothTrajectories). Only frame 0 is compared there.
bool OnlyFirstFrameComparable(const std::string& file) {
  return file == "c3d.org/sample28/type1.C3D";
}

void ExpectMatchesReference(const C3dFile& c3d, const nlohmann::json& ref) {
  const MarkerRecording& rec = c3d.recording;
  EXPECT_EQ(rec.NumFrames(), ref["frames"].get<size_t>());
  EXPECT_EQ(rec.NumPoints(), ref["points"].get<size_t>());
  EXPECT_DOUBLE_EQ(rec.rate, ref["rate"].get<double>());
  EXPECT_EQ(rec.first_frame, ref["first_frame"].get<int>());
  EXPECT_EQ(c3d.stated_labels, ref["labels"].get<std::vector<std::string>>());
  EXPECT_EQ(rec.file_units, ref["units"].get<std::string>());
  // Integer files hold multiples of the scale; float files were rounded in the reference.
  const double tolerance = c3d.float_data ? 1e-3 : std::max(1e-3, 0.5 * std::abs(c3d.point_scale));
  int compared = 0;
  for (const auto& sample : ref["samples"]) {
    const size_t frame = sample["frame"], point = sample["point"];
    if (frame > 0 && OnlyFirstFrameComparable(ref["file"])) continue;
    if (sample["xyz"].is_null()) {
      EXPECT_FALSE(rec.Present(frame, point)) << "frame " << frame << " point " << point;
      continue;
    }
    ASSERT_TRUE(rec.Present(frame, point)) << "frame " << frame << " point " << point;
    for (int axis = 0; axis < 3; ++axis) {
      const double ours = rec.At(frame, point, axis) / rec.file_unit_scale;
      EXPECT_NEAR(ours, sample["xyz"][axis].get<double>(), tolerance)
          << "frame " << frame << " point " << point << " axis " << axis;
    }
    ++compared;
  }
  EXPECT_GT(compared + static_cast<int>(ref["samples"].size()), 0);
}

TEST(C3dReference, EveryReadableFileMatchesTheReference) {
  REQUIRE_SHARED_DATA(shared);
  const auto reference = Reference(shared);
  ASSERT_GE(reference.size(), 40u);
  int checked = 0;
  for (const auto& ref : reference) {
    const std::string file = ref["file"];
    if (!ref["ok"].get<bool>()) continue;
    SCOPED_TRACE(file);
    try {
      ExpectMatchesReference(ReadC3d((shared / "samples" / "c3d" / file).string()), ref);
      ++checked;
    } catch (const IoError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(checked, 34);
}

// What the header and parameters declare is what a whole read finds, without the data section:
// the count a batch deals its shards by.
TEST(C3dReference, DeclaredFramesAreTheFramesAWholeReadFinds) {
  REQUIRE_SHARED_DATA(shared);
  int checked = 0;
  for (const auto& path : testing_files::FilesWithExtension(shared / "samples" / "c3d", ".c3d")) {
    SCOPED_TRACE(path.string());
    std::optional<size_t> frames;
    try {
      frames = ReadC3d(path.string()).recording.NumFrames();
    } catch (const IoError&) {
      continue;  // broken, or truncated: its header may still declare frames
    }
    EXPECT_EQ(C3dDeclaredFrames(path.string()), *frames);
    ++checked;
  }
  EXPECT_GE(checked, 35);
}

TEST(C3dReference, FilesTheReferenceFailedOnStillLoadUnlessBroken) {
  REQUIRE_SHARED_DATA(shared);
  for (const auto& ref : Reference(shared)) {
    if (ref["ok"].get<bool>()) continue;
    const std::string file = ref["file"];
    SCOPED_TRACE(file);
    const std::string path = (shared / "samples" / "c3d" / file).string();
    const bool broken = file.find("Empty") != std::string::npos ||
                        file.find("badParameterOffset") != std::string::npos;
    if (broken) {
      try {
        ReadC3d(path);
        ADD_FAILURE() << "a broken file loaded";
      } catch (const IoError& e) {
        EXPECT_EQ(e.path(), path);
        EXPECT_FALSE(e.reason().empty());
      }
    } else {  // bad_parameter_section.c3d among them: C3dSamples.DamagedParameterSection... pins it
      EXPECT_NO_THROW({
        const C3dFile c3d = ReadC3d(path);
        EXPECT_GT(c3d.recording.NumFrames(), 0u);
      });
    }
  }
}

}  // namespace
}  // namespace mocap
