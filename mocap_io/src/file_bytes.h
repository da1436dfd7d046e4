// A file's bytes at once: the readers parse from memory. Reading through a stream buffer a
// character at a time (istreambuf_iterator, or << rdbuf() into a growing string) cost a 42 MB C3D
// most of its reading time. Reading into a buffer of our own costs a page fault every 4 KiB of it
// and a copy, where a mapping of the page cache is faulted in 64 KiB at once and copies nothing:
// `info` on the 2.4 MB dance BVH took 2 014 page faults and 54 ms that way, 1 437 and 46 ms mapped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mocap {

// A regular file mapped read-only (MAP_POPULATE), anything else (a pipe) read into memory.
// Throws IoError when the file cannot be opened or read.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }
  std::string_view text() const { return {reinterpret_cast<const char*>(data_), size_}; }

 private:
  void* map_ = nullptr;  // with a mapping
  std::vector<std::uint8_t> read_;  // without one
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace mocap
