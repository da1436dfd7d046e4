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

// A regular file mapped read-only, anything else (a pipe) read into memory. Throws IoError when
// the file cannot be opened or read.
class FileBytes {
 public:
  // kWhole maps every page at once (MAP_POPULATE). kInWindows maps pages as they are read, and
  // a reader that walks the file asks for each window (Load) and lets it go (Release), so that
  // the file is not resident beside what is read from it: a 43 MB C3D's mapping was as large
  // as its samples held as float (issue #14).
  enum class Use { kWhole, kInWindows };
  explicit FileBytes(const std::string& path, Use use = Use::kWhole);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }
  std::string_view text() const { return {reinterpret_cast<const char*>(data_), size_}; }
  // Maps the bytes [begin, end) in ahead of reading them; only advice, a no-op without a mapping.
  void Load(size_t begin, size_t end) const;
  // Unmaps the whole pages inside [begin, end), read and no longer needed (they stay in the page
  // cache, and a later read maps them again); a no-op without a mapping.
  void Release(size_t begin, size_t end) const;

 private:
  void* map_ = nullptr;  // with a mapping
  std::vector<std::uint8_t> read_;  // without one
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace mocap
