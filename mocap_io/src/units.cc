#include "mocap_io/units.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "mocap_io/marker_recording.h"

namespace mocap {

std::optional<double> MillimetresPerUnit(const std::string& units) {
  std::string u;
  for (const char c : units) {
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '\0') {
      u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  const auto is_prefix_of = [&u](const std::string& word, size_t min_length) {
    return u.size() >= min_length && u.size() <= word.size() && word.compare(0, u.size(), u) == 0;
  };
  if (u == "mm" || is_prefix_of("millimeters", 5) || is_prefix_of("millimetres", 5)) return 1.0;
  if (u == "cm" || is_prefix_of("centimeters", 5) || is_prefix_of("centimetres", 5)) return 10.0;
  if (u == "dm") return 100.0;
  if (u == "m" || is_prefix_of("meters", 3) || is_prefix_of("metres", 3)) return 1000.0;
  if (u == "in" || u == "inch" || u == "inches") return 25.4;
  if (u == "ft" || u == "feet" || u == "foot") return 304.8;
  return std::nullopt;
}

bool NormaliseToMillimetres(MarkerRecording& recording) {
  const std::optional<double> scale = MillimetresPerUnit(recording.file_units);
  if (!scale) return false;
  if (*scale != 1.0) recording.Scale(*scale);
  recording.file_unit_scale = *scale;
  recording.units = "mm";
  return true;
}

}  // namespace mocap
