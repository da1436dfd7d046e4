// Writing a file so that it is either whole or absent: write beside it, then rename.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace mocap {

// Calls write(stream) on a temporary file in path's directory, then renames it to path.
// On any failure (the callback throws, the disk fills) the temporary file is removed, path is
// left as it was, and IoError is thrown.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Throws the IoError WriteFileAtomically would for a path whose directory cannot take a new file
// (missing, not a directory, read-only) or that names a directory; leaves nothing behind. For a
// run to check all its outputs before it writes the first, so that it fails whole.
void CheckWritable(const std::string& path);

}  // namespace mocap
