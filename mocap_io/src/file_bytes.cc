#include "file_bytes.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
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

FileBytes::FileBytes(const std::string& path) {
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw IoError(path, "", std::string("cannot open the file: ") + std::strerror(errno));
  struct stat status {};
  if (::fstat(file.fd, &status) != 0) throw IoError(path, "", std::string("cannot read the file: ") + std::strerror(errno));
  if (S_ISDIR(status.st_mode)) throw IoError(path, "", "is a directory, not a file");
  if (S_ISREG(status.st_mode) && status.st_size > 0) {
    size_ = static_cast<std::size_t>(status.st_size);
    map_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd, 0);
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

FileBytes::~FileBytes() {
  if (map_ != nullptr) ::munmap(map_, size_);
}

}  // namespace mocap
