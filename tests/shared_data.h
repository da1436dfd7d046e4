// Where the shared sample data is: $MOCAP_SHARED, or ../shared beside the project.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace testing_files {

inline std::optional<std::filesystem::path> SharedDir() {
  const char* env = std::getenv("MOCAP_SHARED");
  const std::filesystem::path dir = env && *env ? env : MOCAPTOPO_DEFAULT_SHARED;
  if (std::filesystem::is_directory(dir / "samples")) return dir;
  return std::nullopt;
}

// Every file under `folder` whose extension is `extension` (lower case; matched in any case),
// sorted.
inline std::vector<std::filesystem::path> FilesWithExtension(const std::filesystem::path& folder,
                                                             const std::string& extension) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (entry.is_regular_file() && ext == extension) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace testing_files

// Skips the test, with a message, where the shared data is absent; else binds `shared` to it.
#define REQUIRE_SHARED_DATA(shared)                                                      \
  const auto shared##_optional = testing_files::SharedDir();                             \
  if (!shared##_optional) {                                                              \
    GTEST_SKIP() << "shared data not found: set MOCAP_SHARED or put it at ../shared";     \
  }                                                                                      \
  const std::filesystem::path& shared = *shared##_optional
