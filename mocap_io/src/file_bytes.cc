#include "file_bytes.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include "mocap_io/io_error.h"

namespace mocap {
namespace {

// Closes the descriptor however the constructor leaves.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

FileBytes::FileBytes(const std::string& path, Use use) {
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw IoError(path, "", std::string("cannot open the file: ") + std::strerror(errno));
  struct stat status {};
  if (::fstat(file.fd, &status) != 0) throw IoError(path, "", std::string("cannot read the file: ") + std::strerror(errno));
  if (S_ISDIR(status.st_mode)) throw IoError(path, "", "is a directory, not a file");
  if (S_ISREG(status.st_mode) && status.st_size > 0) {
    size_ = static_cast<std::size_t>(status.st_size);
    map_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | (use == Use::kWhole ? MAP_POPULATE : 0), file.fd, 0);
    if (map_ != MAP_FAILED) {
      data_ = static_cast<const std::uint8_t*>(map_);
      return;
    }
    map_ = nullptr;  // a file system that cannot map: read it
  }
  std::uint8_t piece[1 << 16];
  while (true) {
    const ssize_t got = ::read(file.fd, piece, sizeof piece);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      throw IoError(path, "", std::string("the file could not be read: ") + std::strerror(errno));
    }
    read_.insert(read_.end(), piece, piece + got);
  }
  data_ = read_.data();
  size_ = read_.size();
}

void FileBytes::Load(size_t begin, size_t end) const {
  if (map_ == nullptr) return;
  static const auto page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  const size_t from = begin / page * page, to = std::min(size_, end);  // madvise takes in the last page
  if (to <= from) return;
  void* at = static_cast<std::uint8_t*>(map_) + from;
  // One call maps the window in (Linux 5.14); an older kernel takes it as read-ahead advice.
  if (::madvise(at, to - from, MADV_POPULATE_READ) != 0) ::madvise(at, to - from, MADV_WILLNEED);
}

void FileBytes::Release(size_t begin, size_t end) const {
  if (map_ == nullptr) return;
  static const auto page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  const size_t from = (begin + page - 1) / page * page, to = std::min(size_, end) / page * page;
  if (to > from) ::madvise(static_cast<std::uint8_t*>(map_) + from, to - from, MADV_DONTNEED);
}

FileBytes::~FileBytes() {
  if (map_ != nullptr) ::munmap(map_, size_);
}

}  // namespace mocap
