// WriteC3d read back by ReadC3d: labels, rate, first frame, missing samples and coordinates;
// past 255 points (LABELS2) and past 65535 frames (TRIAL's 32-bit range); every shared sample.
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "mocap_io/c3d.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"
#include "test_files.h"

namespace mocap {
namespace {

MarkerRecording Made(size_t points, size_t frames, unsigned seed) {
  MarkerRecording rec;
  for (size_t p = 0; p < points; ++p) rec.labels.push_back("M" + std::to_string(p + 1));
  rec.rate = 120.0;
  rec.first_frame = 7;
  rec.ResizeMissing(frames);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> coordinate(-3000.0, 3000.0), chance(0.0, 1.0);
  for (size_t f = 0; f < frames; ++f) {
    for (size_t p = 0; p < points; ++p) {
      if (chance(random) < 0.05) continue;  // missing
      for (int axis = 0; axis < 3; ++axis) rec.Set(f, p, axis, coordinate(random));
    }
  }
  return rec;
}

C3dFile RoundTrip(const MarkerRecording& rec) {
  std::ostringstream out;
  WriteC3d(out, rec);
  const std::string bytes = out.str();
  EXPECT_EQ(bytes.size() % 512, 0u);
  return ParseC3d(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), "written.c3d");
}

// Same labels, rate, first frame, missing samples, and coordinates within 0.001 mm.
void ExpectSame(const MarkerRecording& a, const MarkerRecording& b) {
  ASSERT_EQ(b.labels, a.labels);
  ASSERT_EQ(b.NumFrames(), a.NumFrames());
  EXPECT_DOUBLE_EQ(b.rate, a.rate);
  EXPECT_EQ(b.first_frame, a.first_frame);
  double worst = 0.0;
  size_t mismatched_presence = 0;
  for (size_t f = 0; f < a.NumFrames(); ++f) {
    for (size_t p = 0; p < a.NumPoints(); ++p) {
      if (a.Present(f, p) != b.Present(f, p)) {
        ++mismatched_presence;
        continue;
      }
      if (!a.Present(f, p)) continue;
      for (int axis = 0; axis < 3; ++axis) worst = std::max(worst, std::abs(a.At(f, p, axis) - b.At(f, p, axis)));
    }
  }
  EXPECT_EQ(mismatched_presence, 0u);
  EXPECT_LT(worst, 1e-3);
}

TEST(C3dWriter, ReadsBackTheSameRecording) {
  const MarkerRecording rec = Made(12, 200, 1);
  const C3dFile back = RoundTrip(rec);
  EXPECT_TRUE(back.float_data);
  EXPECT_EQ(back.processor, C3dProcessor::kIntel);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  ExpectSame(rec, back.recording);
  // The POINT group a reader looks for, whole.
  for (const char* name : {"USED", "SCALE", "RATE", "DATA_START", "FRAMES", "UNITS", "LABELS", "DESCRIPTIONS"}) {
    EXPECT_NE(back.Find("POINT", name), nullptr) << name;
  }
  EXPECT_EQ(back.Find("POINT", "UNITS")->strings.at(0), "mm");
}

TEST(C3dWriter, PastTwoHundredFiftyFivePointsLabelsGoOnInLabels2) {
  const MarkerRecording rec = Made(300, 5, 2);
  const C3dFile back = RoundTrip(rec);
  ASSERT_NE(back.Find("POINT", "LABELS2"), nullptr);
  EXPECT_EQ(back.Find("POINT", "LABELS")->strings.size(), 255u);
  EXPECT_EQ(back.Find("POINT", "LABELS2")->strings.size(), 45u);
  ExpectSame(rec, back.recording);
}

TEST(C3dWriter, PastSixtyFiveThousandFramesTheTrialRangeCountsThem) {
  const MarkerRecording rec = Made(2, 70000, 3);
  const C3dFile back = RoundTrip(rec);
  ExpectSame(rec, back.recording);
}

TEST(C3dWriter, TwoDimensionalRecordingIsRefused) {
  MarkerRecording rec;
  rec.dims = 2;
  rec.labels = {"A"};
  rec.ResizeMissing(1);
  std::ostringstream out;
  EXPECT_THROW(WriteC3d(out, rec), std::invalid_argument);
  testing_files::ScratchDir dir;
  EXPECT_THROW(WriteMarkerFile(dir.File("x.c3d"), rec), IoError);
  EXPECT_THROW(WriteMarkerFile(dir.File("x.csv"), Made(1, 1, 4)), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// Every shared C3D our reader takes, written and read again: the same recording within 0.001 mm.
TEST(C3dWriter, EverySharedSampleReadsBackTheSame) {
  REQUIRE_SHARED_DATA(shared);
  int checked = 0;
  for (const auto& path : testing_files::FilesWithExtension(shared / "samples" / "c3d", ".c3d")) {
    C3dFile original;
    try {
      original = ReadC3d(path.string());
    } catch (const IoError&) {
      continue;
    }
    SCOPED_TRACE(path.string());
    const C3dFile back = RoundTrip(original.recording);
    // Our reader gives unique labels; the file keeps them as given.
    ExpectSame(original.recording, back.recording);
    ++checked;
  }
  EXPECT_GE(checked, 35);
}

}  // namespace
}  // namespace mocap
