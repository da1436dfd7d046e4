#include "mocap_io/points2d.h"

#include <sstream>

#include <gtest/gtest.h>

#include "../test_names.h"
#include "mocap_io/io_error.h"
#include "test_files.h"

namespace mocap {
namespace {

constexpr const char* kSample =
    "# mocaptopo points2d 1\n"
    "# rate 60\n"
    "# units px\n"
    "frame,segment,point,x,y\n"
    "0,S1,a,1.5,2.5\n"
    "0,S1,b,3,4\n"
    "0,S2,c,5,6\n"
    "1,S1,a,,\n"
    "1,S1,b,7,8\n"
    "2,S2,c,9.25,-1e3\n";

TEST(Points2d, ReadsSegmentsPointsAndMissingSamples) {
  testing_files::ScratchDir dir;
  const Points2d p = ReadPoints2d(dir.Write("a.csv", kSample));
  EXPECT_EQ(p.recording.dims, 2);
  EXPECT_EQ(p.recording.rate, 60.0);
  EXPECT_EQ(p.recording.units, "px");
  EXPECT_EQ(p.recording.labels, (std::vector<std::string>{"S1/a", "S1/b", "S2/c"}));
  ASSERT_EQ(p.recording.NumFrames(), 3u);
  ASSERT_EQ(p.segments.segments.size(), 2u);
  EXPECT_EQ(p.segments.segments[0].name, "S1");
  EXPECT_EQ(p.segments.segments[0].labels, (std::vector<std::string>{"S1/a", "S1/b"}));
  EXPECT_EQ(p.recording.At(0, 0, 0), 1.5);
  EXPECT_EQ(p.recording.At(2, 2, 1), -1000.0);
  EXPECT_FALSE(p.recording.Present(1, 0));  // empty cells
  EXPECT_FALSE(p.recording.Present(1, 2));  // absent row
  EXPECT_TRUE(p.recording.Present(1, 1));
}

TEST(Points2d, WriteThenReadRoundTrips) {
  testing_files::ScratchDir dir;
  const Points2d original = ReadPoints2d(dir.Write("a.csv", kSample));
  std::ostringstream out;
  WritePoints2d(out, original);
  const Points2d back = ReadPoints2d(dir.Write("b.csv", out.str()));
  EXPECT_EQ(back.recording.labels, original.recording.labels);
  EXPECT_EQ(back.recording.rate, original.recording.rate);
  ASSERT_EQ(back.recording.NumSamples(), original.recording.NumSamples());
  for (size_t k = 0; k < back.recording.NumSamples(); ++k) {
    const double a = original.recording.doubles()[k], b = back.recording.doubles()[k];
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << k;
  }
}

struct BadFile {
  const char* content;
  const char* where;
  const char* reason;
};

void PrintTo(const BadFile& bad, std::ostream* out) { *out << bad.where << ": " << bad.reason; }
class Points2dErrors : public ::testing::TestWithParam<BadFile> {};

TEST_P(Points2dErrors, NameTheLineAndTheFault) {
  testing_files::ScratchDir dir;
  const std::string path = dir.Write("bad.csv", GetParam().content);
  try {
    ReadPoints2d(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.where(), GetParam().where);
    EXPECT_NE(e.reason().find(GetParam().reason), std::string::npos) << e.reason();
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, Points2dErrors,
    ::testing::Values(
        BadFile{"", "", "empty"},
        BadFile{"frame,segment,point,x,y\n", "line 1", "not a points2d file"},
        BadFile{"# mocaptopo points2d 1\nframe,x,y\n", "line 2", "column line"},
        BadFile{"# mocaptopo points2d 1\nframe,segment,point,x,y\n0,S1,a,1\n", "line 3",
                "expected 5 cells"},
        BadFile{"# mocaptopo points2d 1\nframe,segment,point,x,y\n-1,S1,a,1,2\n", "line 3",
                "whole number"},
        BadFile{"# mocaptopo points2d 1\nframe,segment,point,x,y\n0,S1,a,1,zz\n", "line 3",
                "numbers"},
        BadFile{"# mocaptopo points2d 1\nframe,segment,point,x,y\n0,S1,a,1,\n", "line 3",
                "both empty"},
        BadFile{"# mocaptopo points2d 1\n# rate -5\n", "line 2", "rate"},
        BadFile{"# mocaptopo points2d 1\nframe,segment,point,x,y\n0,,a,1,2\n", "line 3",
                "names are required"}),
    [](const auto& info) { return testing_names::Indexed(info.index, info.param.reason); });

TEST(Points2d, MissingFileIsAnIoError) {
  EXPECT_THROW(ReadPoints2d("/nonexistent/points.csv"), IoError);
}

}  // namespace
}  // namespace mocap
