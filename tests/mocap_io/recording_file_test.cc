#include "mocap_io/recording_file.h"

#include <gtest/gtest.h>

#include "test_files.h"

namespace mocap {
namespace {

constexpr const char* kBvh =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Knee\n\t{\n\t\tOFFSET 0 -10 0\n\t\tCHANNELS 1 Zrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.25\n"
    "1 2 3 0 0 0 0\n4 5 6 90 0 0 0\n7 8 9 0 0 0 45\n";

// A window over a BVH holds those frames' joint positions as the whole file gives them, and
// `frames` still counts the file's.
TEST(LoadRecording, AWindowOverABvhHoldsItsFramesOfTheWholeFile) {
  testing_files::ScratchDir dir;
  const std::string path = dir.Write("w.bvh", kBvh);
  const LoadedRecording whole = LoadRecording(path);
  const LoadedRecording one = LoadRecording(path, {1, 1});
  EXPECT_EQ(one.frames, 3u);
  ASSERT_EQ(one.recording.NumFrames(), 1u);
  ASSERT_EQ(one.skeleton->num_frames, 1u);
  for (size_t p = 0; p < 2; ++p) {
    for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(one.recording.At(0, p, axis), whole.recording.At(1, p, axis));
  }
  EXPECT_EQ(one.recording.At(0, 1, 0), 14.0);  // the hips turned 90 degrees about Z: the knee swings to +X
  const LoadedRecording none = LoadRecording(path, {0, 0});
  EXPECT_EQ(none.frames, 3u);
  EXPECT_EQ(none.recording.NumFrames(), 0u);
  EXPECT_EQ(none.recording.NumPoints(), 2u);
}

TEST(LoadRecording, AWindowOverATrcKeepsItsFrames) {
  testing_files::ScratchDir dir;
  const std::string path = dir.Write(
      "w.trc",
      "PathFileType\t4\t(X/Y/Z)\tw.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "100\t100\t3\t1\tmm\t100\t1\t3\n"
      "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n"
      "1\t0.00\t1\t2\t3\n2\t0.01\t4\t5\t6\n3\t0.02\t7\t8\t9\n");
  const LoadedRecording tail = LoadRecording(path, {1, 10});
  EXPECT_EQ(tail.frames, 3u);
  ASSERT_EQ(tail.recording.NumFrames(), 2u);
  EXPECT_EQ(tail.recording.At(0, 0, 0), 4.0);
  EXPECT_EQ(tail.recording.At(1, 0, 2), 9.0);
}

// A format detected once (here from the first bytes of a file with no extension) reads the same
// as detecting it again.
TEST(LoadRecording, AFormatDetectedOnceReadsAsDetectingItAgain) {
  testing_files::ScratchDir dir;
  const std::string path = dir.Write("clip", kBvh);
  const FileFormat format = DetectFormat(path);
  EXPECT_EQ(format, FileFormat::kBvh);
  const LoadedRecording given = LoadRecording(path, format, {2, 1});
  const LoadedRecording detected = LoadRecording(path, {2, 1});
  EXPECT_EQ(given.format, FileFormat::kBvh);
  EXPECT_EQ(given.frames, 3u);
  ASSERT_EQ(given.recording.NumFrames(), 1u);
  for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(given.recording.At(0, 1, axis), detected.recording.At(0, 1, axis));
  EXPECT_EQ(given.recording.At(0, 0, 0), 7.0);
}

}  // namespace
}  // namespace mocap
