#include "mocap_io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <random>

#include "mocap_io/io_error.h"

namespace mocap {

namespace {

std::filesystem::path TemporaryBeside(const std::filesystem::path& target) {
  return target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(std::random_device{}()));
}

}  // namespace

void CheckWritable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.filename().empty() || fs::is_directory(target, ec)) throw IoError(path, "", "is a directory, not a file");
  const fs::path temporary = TemporaryBeside(target);
  bool created = false;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    created = static_cast<bool>(out);
  }
  fs::remove(temporary, ec);
  if (!created) throw IoError(path, "", "cannot create a file in that directory");
}

void CheckNotAnInput(const std::string& output, const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!output.empty() && std::filesystem::equivalent(output, input, ec)) {
      throw IoError(output, "", "is also an input of this run (" + input +
                                    "): writing it would destroy it; give the output another name");
    }
  }
}

void WriteFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path temporary = TemporaryBeside(target);
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(path, "", "cannot create a file in that directory");
      write(out);
      out.flush();
      if (!out) throw IoError(path, "", "writing failed (disk full?)");
    }
    std::error_code ec;
    fs::rename(temporary, target, ec);
    if (ec) throw IoError(path, "", "cannot replace the file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

}  // namespace mocap
