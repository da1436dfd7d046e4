// The one error type mocap_io throws: which file, where in it, and why.
#pragma once

#include <stdexcept>
#include <string>

namespace mocap {

class IoError : public std::runtime_error {
 public:
  // `where` is a place a reader can find: "line 12", "byte 512", or empty for the whole file.
  IoError(std::string path, std::string where, std::string reason);

  const std::string& path() const { return path_; }
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_, where_, reason_;
};

}  // namespace mocap
