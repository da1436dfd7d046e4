// A file's bytes in one read: the readers parse from memory. Reading through a stream buffer a
// character at a time (istreambuf_iterator, or << rdbuf() into a growing string) cost a 42 MB C3D
// most of its reading time.
#pragma once

#include <fstream>
#include <string>

#include "mocap_io/io_error.h"

namespace mocap {

// Bytes is std::string or std::vector<std::uint8_t>. Throws IoError when the file cannot be
// opened or read.
template <class Bytes>
Bytes ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path, "", "cannot open the file");
  Bytes data;
  const std::streamoff size = in.tellg();
  if (size >= 0) {
    data.resize(static_cast<size_t>(size));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(size));
    data.resize(static_cast<size_t>(in.gcount()));
  } else {
    // Not seekable (a pipe): in pieces.
    in.clear();
    char piece[1 << 16];
    while (in.read(piece, sizeof piece) || in.gcount() > 0) {
      data.insert(data.end(), piece, piece + in.gcount());
    }
  }
  if (in.bad()) throw IoError(path, "", "the file could not be read");
  return data;
}

}  // namespace mocap
