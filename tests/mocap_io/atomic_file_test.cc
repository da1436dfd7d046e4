#include "mocap_io/atomic_file.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "mocap_io/io_error.h"
#include "test_files.h"

namespace mocap {
namespace {

TEST(AtomicFile, WritesTheWholeFile) {
  testing_files::ScratchDir dir;
  WriteFileAtomically(dir.File("out.txt"), [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(testing_files::ReadAll(dir.File("out.txt")), "hello\n");
}

TEST(AtomicFile, FailureLeavesTheOldFileAndNoTemporary) {
  testing_files::ScratchDir dir;
  const std::string path = dir.Write("out.txt", "old contents\n");
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("interrupted");
                                   }),
               std::runtime_error);
  EXPECT_EQ(testing_files::ReadAll(path), "old contents\n");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, UnwritableDirectoryIsAnIoErrorNamingThePath) {
  try {
    WriteFileAtomically("/nonexistent-dir/out.txt", [](std::ostream& out) { out << "x"; });
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), "/nonexistent-dir/out.txt");
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/out.txt"), std::string::npos);
  }
}

TEST(AtomicFile, CheckWritableRefusesWhatWritingWouldAndLeavesNothing) {
  testing_files::ScratchDir dir;
  EXPECT_THROW(CheckWritable("/nonexistent-dir/out.txt"), IoError);
  EXPECT_THROW(CheckWritable(dir.path().string()), IoError);  // a directory
  EXPECT_THROW(CheckWritable(dir.Write("file", "x") + "/out.txt"), IoError);  // not a directory
  EXPECT_NO_THROW(CheckWritable(dir.File("out.txt")));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);  // only "file"
}

}  // namespace
}  // namespace mocap
