#include "mocap_io/trc.h"

#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "../test_names.h"
#include "test_files.h"
#include "mocap_io/io_error.h"

namespace mocap {
namespace {

constexpr const char* kTabbed =
    "PathFileType\t4\t(X/Y/Z)\tx.trc\r\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\r\n"
    "60.00\t60.00\t3\t2\tcm\t60.00\r\n"
    "Frame#\tTime\tA\t\t\tB\t\t\r\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\r\n"
    "\r\n"
    "7\t0.000\t1.5\t2\t3\t\t\t\r\n"
    "8\t0.017\t1.6\t2.1\t3.2\t10\t20\t30\r\n"
    "9\t0.033\tNaN\tNaN\tNaN\t11\t21\t31\r\n";

TEST(Trc, ReadsTabbedFileWithBlankCellsAndUnits) {
  const TrcFile trc = ParseTrc(kTabbed, "x.trc");
  const MarkerRecording& rec = trc.recording;
  EXPECT_EQ(rec.labels, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(rec.NumFrames(), 3u);
  EXPECT_EQ(rec.rate, 60.0);
  EXPECT_EQ(rec.first_frame, 7);
  EXPECT_EQ(rec.file_units, "cm");
  EXPECT_EQ(rec.units, "mm");
  EXPECT_DOUBLE_EQ(rec.At(0, 0, 0), 15.0);  // cm -> mm
  EXPECT_FALSE(rec.Present(0, 1));          // blank cells
  EXPECT_DOUBLE_EQ(rec.At(1, 1, 2), 300.0);
  EXPECT_FALSE(rec.Present(2, 0));          // NaN
  EXPECT_TRUE(trc.warnings.empty());
}

TEST(Trc, WrittenFileReadsBackTheSameSamples) {
  MarkerRecording rec;
  rec.labels = {"LASI", "Subject:RASI", "C7"};
  rec.rate = 119.88;
  rec.first_frame = 12;
  rec.ResizeMissing(4);
  for (size_t t = 0; t < 4; ++t) {
    for (size_t p = 0; p < 3; ++p) {
      if (t == 2 && p == 1) continue;  // a gap
      for (int axis = 0; axis < 3; ++axis) rec.Set(t, p, axis, 1000.0 * axis - 37.123456 * t + 0.5 * p);
    }
  }
  std::ostringstream out;
  WriteTrc(out, rec, "gap.trc");
  const TrcFile back = ParseTrc(out.str(), "gap.trc");
  EXPECT_TRUE(back.warnings.empty());
  EXPECT_EQ(back.recording.labels, rec.labels);
  EXPECT_EQ(back.recording.rate, rec.rate);
  EXPECT_EQ(back.recording.first_frame, 12);
  ASSERT_EQ(back.recording.NumFrames(), 4u);
  for (size_t t = 0; t < 4; ++t) {
    for (size_t p = 0; p < 3; ++p) {
      ASSERT_EQ(back.recording.Present(t, p), rec.Present(t, p)) << t << " " << p;
      if (!rec.Present(t, p)) continue;
      for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(back.recording.At(t, p, axis), rec.At(t, p, axis), 1e-5);
    }
  }
  // The widest values a double holds are written whole (fixed notation: 309 digits).
  MarkerRecording wide = rec;
  wide.Set(0, 0, 0, -std::numeric_limits<double>::max());
  wide.Set(0, 0, 1, 1e300);
  wide.Set(0, 0, 2, 5e-324);
  std::ostringstream wide_out;
  WriteTrc(wide_out, wide, "wide.trc");
  const TrcFile wide_back = ParseTrc(wide_out.str(), "wide.trc");
  EXPECT_EQ(wide_back.recording.At(0, 0, 0), -std::numeric_limits<double>::max());
  EXPECT_EQ(wide_back.recording.At(0, 0, 1), 1e300);
  EXPECT_EQ(wide_back.recording.At(0, 0, 2), 0.0);  // five decimals
  MarkerRecording flat = rec;
  flat.dims = 2;
  EXPECT_THROW(WriteTrc(out, flat, "flat.trc"), std::invalid_argument);
}

TEST(Trc, ReadsSpaceSeparatedFile) {
  const std::string text =
      "PathFileType 4 (X/Y/Z) y.trc\n"
      "DataRate CameraRate NumFrames NumMarkers Units\n"
      "100 100 2 2 m\n"
      "Frame# Time P Q\n"
      "X1 Y1 Z1 X2 Y2 Z2\n"
      "1 0 0.1 0.2 0.3 1 2 3\n"
      "2 0.01 0.11 0.21 0.31 1.1 2.1 3.1\n";
  const TrcFile trc = ParseTrc(text, "y.trc");
  EXPECT_EQ(trc.recording.labels, (std::vector<std::string>{"P", "Q"}));
  ASSERT_EQ(trc.recording.NumFrames(), 2u);
  EXPECT_NEAR(trc.recording.At(1, 1, 0), 1100.0, 1e-9);
}

struct BadTrc {
  const char* text;
  const char* where;
  const char* reason;
};
void PrintTo(const BadTrc& bad, std::ostream* out) { *out << bad.where << ": " << bad.reason; }
class TrcErrors : public ::testing::TestWithParam<BadTrc> {};

TEST_P(TrcErrors, NameTheLineAndTheReason) {
  try {
    ParseTrc(GetParam().text, "bad.trc");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.where(), GetParam().where);
    EXPECT_NE(e.reason().find(GetParam().reason), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, TrcErrors,
    ::testing::Values(
        BadTrc{"", "", "empty"},
        BadTrc{"hello\n", "line 1", "not a TRC file"},
        BadTrc{"PathFileType\t4\nDataRate\tUnits\n", "line 2", "truncated"},
        BadTrc{"PathFileType\t4\nUnits\nfurlongs\nFrame#\tTime\tA\n\t\tX1\n", "line 3", "units"},
        BadTrc{"PathFileType\t4\nUnits\nmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\tx\t3\n",
               "line 6", "not a number"},
        BadTrc{"PathFileType\t4\nUnits\nmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t+-2\t3\n",
               "line 6", "not a number"},
        BadTrc{"PathFileType\t4\nUnits\nmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\nx\t0\t1\t2\t3\n",
               "line 6", "frame number"},
        // Cut short: 2 of the 3 frames the header declares.
        BadTrc{"PathFileType\t4\nNumFrames\tUnits\n3\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n"
               "1\t0\t1\t2\t3\n2\t0.1\t1\t2\t3\n",
               "line 8", "ends after 2 of the 3 frames"}),
    [](const auto& info) { return testing_names::Indexed(info.index, info.param.reason); });

// The header's NumFrames where it has one (a planner must not read the rows), else the rows
// counted; not a TRC: the reader's error.
TEST(Trc, DeclaredFramesFromTheHeaderOrTheRows) {
  testing_files::ScratchDir dir;
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir.path() / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  };
  const std::string rows = "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n1\t0\t1\t2\t3\n2\t0.1\t1\t2\t3\n3\t0.2\t1\t2\t3\n";
  EXPECT_EQ(TrcDeclaredFrames(write("declared.trc", "PathFileType\t4\r\nNumFrames\tUnits\r\n7\tmm\r\n" + rows)), 7u);
  EXPECT_EQ(TrcDeclaredFrames(write("counted.trc", "PathFileType\t4\nUnits\nmm\n" + rows)), 3u);
  EXPECT_THROW(TrcDeclaredFrames(write("other.trc", "hello\n")), IoError);
  EXPECT_THROW(TrcDeclaredFrames((dir.path() / "absent.trc").string()), IoError);
}

TEST(Trc, AbsurdHeaderCountsOnlyWarn) {
  const TrcFile trc = ParseTrc(
      "PathFileType\t4\nNumFrames\tNumMarkers\tUnits\n1e300\t-7\tmm\nFrame#\tTime\tA\t\t\n"
      "\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n",
      "absurd.trc");
  EXPECT_EQ(trc.recording.NumFrames(), 1u);
  EXPECT_EQ(trc.recording.labels, std::vector<std::string>{"A"});
  EXPECT_FALSE(trc.warnings.empty());
}

TEST(Trc, RowsWiderThanTheHeaderKeepEveryTrajectory) {
  const TrcFile trc = ParseTrc(
      "PathFileType\t4\nNumMarkers\tUnits\n1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n"
      "1\t0\t1\t2\t3\n2\t0.1\t1\t2\t3\t4\t5\t6\n",
      "wide.trc");
  EXPECT_EQ(trc.recording.labels, (std::vector<std::string>{"A", "POINT2"}));
  EXPECT_FALSE(trc.recording.Present(0, 1));
  EXPECT_EQ(trc.recording.At(1, 1, 2), 6.0);
  EXPECT_FALSE(trc.warnings.empty());
}

TEST(TrcSamples, EverySharedTrcLoadsAndBrokenOnesFail) {
  REQUIRE_SHARED_DATA(shared);
  int loaded = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(shared / "samples/trc")) {
    if (entry.path().extension() != ".trc") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    if (name == "Empty.trc" || name == "Truncated.trc") {
      EXPECT_THROW(ReadTrc(entry.path().string()), IoError);
      continue;
    }
    const TrcFile trc = ReadTrc(entry.path().string());
    EXPECT_GT(trc.recording.NumFrames(), 0u);
    EXPECT_EQ(TrcDeclaredFrames(entry.path().string()), trc.recording.NumFrames());
    EXPECT_GT(trc.recording.NumPoints(), 0u);
    ++loaded;
  }
  EXPECT_GE(loaded, 6);
}

TEST(TrcSamples, BalletHasThe41MarkerViconSet) {
  REQUIRE_SHARED_DATA(shared);
  const TrcFile trc = ReadTrc((shared / "samples/trc/MOTEK/ballet_reduced.trc").string());
  EXPECT_EQ(trc.recording.NumPoints(), 41u);
  EXPECT_EQ(trc.recording.NumFrames(), 100u);
  EXPECT_EQ(trc.recording.rate, 30.0);
  EXPECT_EQ(trc.recording.labels.front(), "RFHD");
  EXPECT_NEAR(trc.recording.At(0, 0, 0), 93.08053, 1e-9);
}

}  // namespace
}  // namespace mocap
