#include <sys/stat.h>
#include <unistd.h>

#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "mocap_io/io_error.h"
#include "test_files.h"
#include "file_bytes.h"

namespace mocap {
namespace {

TEST(FileBytes, AMappedFileHoldsItsBytes) {
  testing_files::ScratchDir dir;
  std::string content(200000, '\0');
  for (size_t k = 0; k < content.size(); ++k) content[k] = static_cast<char>(k * 7 % 251);
  const FileBytes file(dir.Write("a.bin", content));
  EXPECT_EQ(file.text(), content);
  EXPECT_EQ(file.bytes().size(), content.size());
  EXPECT_EQ(file.bytes()[1], 7);
}

// Windows loaded and released in any order and alignment: the bytes read the same after, since a
// released page is mapped again from the page cache when read.
TEST(FileBytes, ReleasedWindowsReadTheSameAgain) {
  testing_files::ScratchDir dir;
  std::string content(1000003, '\0');
  for (size_t k = 0; k < content.size(); ++k) content[k] = static_cast<char>(k * 13 % 251);
  const FileBytes file(dir.Write("w.bin", content), FileBytes::Use::kInWindows);
  for (size_t begin = 0; begin < content.size(); begin += 300001) {
    const size_t end = std::min(content.size(), begin + 300001);
    file.Load(begin, end);
    EXPECT_EQ(file.text().substr(begin, end - begin), std::string_view(content).substr(begin, end - begin));
    file.Release(begin, end);
  }
  file.Release(0, content.size());
  file.Load(content.size() - 5, content.size() + 4096);  // past the end: clamped
  EXPECT_EQ(file.text(), content);
}

TEST(FileBytes, AnEmptyFileHasNoBytes) {
  testing_files::ScratchDir dir;
  const FileBytes file(dir.Write("empty.bvh", ""));
  EXPECT_TRUE(file.text().empty());
}

TEST(FileBytes, APipeIsReadWhole) {
  testing_files::ScratchDir dir;
  const std::string fifo = dir.File("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string content(300000, 'x');  // more than a pipe buffer and than one read
  std::thread writer([&] { dir.Write("pipe", content); });
  const FileBytes file(fifo);
  writer.join();
  EXPECT_EQ(file.text(), content);
}

TEST(FileBytes, AMissingFileOrADirectoryIsAnIoErrorNamingIt) {
  testing_files::ScratchDir dir;
  try {
    const FileBytes file(dir.File("absent.c3d"));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.c3d"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open the file"), std::string::npos) << e.what();
  }
  try {
    const FileBytes file(dir.path().string());
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap
