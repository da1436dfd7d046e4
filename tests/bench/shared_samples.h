// Where the benchmarks find ../shared: MOCAP_SHARED, else beside the project.
#pragma once

#include <cstdlib>
#include <filesystem>

inline std::filesystem::path SharedSamples() {
  const char* env = std::getenv("MOCAP_SHARED");
  return std::filesystem::path(env && *env ? env : MOCAPTOPO_DEFAULT_SHARED) / "samples";
}
