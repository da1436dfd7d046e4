// Readable names for parameterised tests: a GoogleTest name generator gives each case a name
// from its own words, not the bytes of its parameter.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace testing_names {

// Letters and digits kept, every run of anything else one underscore.
inline std::string Sanitized(const std::string& text) {
  std::string name;
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      name += c;
    } else if (!name.empty() && name.back() != '_') {
      name += '_';
    }
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name.empty() ? "case" : name;
}

// "3_unknown_channel": the index keeps names unique where texts repeat.
inline std::string Indexed(size_t index, const std::string& text) { return std::to_string(index) + "_" + Sanitized(text); }

// A file's name without its folders and extension: "dataset_1_run_normal_001".
inline std::string FileStem(const std::string& path) { return Sanitized(std::filesystem::path(path).stem().string()); }

}  // namespace testing_names
