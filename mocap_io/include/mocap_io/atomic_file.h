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

}  // namespace mocap
