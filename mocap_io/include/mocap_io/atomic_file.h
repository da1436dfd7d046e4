// Writing a file so that it is either whole or absent: write beside it, then rename.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace mocap {

// Calls write(stream) on a temporary file in path's directory, then renames it to path.
// On any failure (the callback throws, the disk fills) the temporary file is removed, path is
// left as it was, and IoError is thrown.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Throws the IoError WriteFileAtomically would for a path whose directory cannot take a new file
// (missing, not a directory, read-only) or that names a directory; leaves nothing behind. For a
// run to check all its outputs before it writes the first, so that it fails whole.
void CheckWritable(const std::string& path);

// Throws IoError naming `output` when it is one of `inputs` (the same file by any path): a run
// would write over what it reads, and a slip in an output's name (`--json trial.trc`) would
// destroy a recording. Inputs that do not exist, and an output not yet there, never match.
void CheckNotAnInput(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace mocap
