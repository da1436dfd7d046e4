#include "mocap_io/io_error.h"

namespace mocap {
namespace {

std::string Describe(const std::string& path, const std::string& where,
                     const std::string& reason) {
  return path + (where.empty() ? "" : ", " + where) + ": " + reason;
}

}  // namespace

IoError::IoError(std::string path, std::string where, std::string reason)
    : std::runtime_error(Describe(path, where, reason)),
      path_(std::move(path)),
      where_(std::move(where)),
      reason_(std::move(reason)) {}

}  // namespace mocap
