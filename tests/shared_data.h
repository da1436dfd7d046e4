// Where the shared sample data is: $MOCAP_SHARED, or ../shared beside the project.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace testing_files {

inline std::optional<std::filesystem::path> SharedDir() {
  const char* env = std::getenv("MOCAP_SHARED");
  const std::filesystem::path dir = env && *env ? env : MOCAPTOPO_DEFAULT_SHARED;
  if (std::filesystem::is_directory(dir / "samples")) return dir;
  return std::nullopt;
}

}  // namespace testing_files

// Skips the test, with a message, where the shared data is absent; else binds `shared` to it.
#define REQUIRE_SHARED_DATA(shared)                                                      \
  const auto shared##_optional = testing_files::SharedDir();                             \
  if (!shared##_optional) {                                                              \
    GTEST_SKIP() << "shared data not found: set MOCAP_SHARED or put it at ../shared";     \
  }                                                                                      \
  const std::filesystem::path& shared = *shared##_optional
