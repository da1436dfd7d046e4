// Builds small C3D files in memory for tests: any processor, integer or float, and the
// parameter layouts that the reader must understand.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mocap_io/c3d.h"

namespace testing_files {

struct C3dSpec {
  mocap::C3dProcessor processor = mocap::C3dProcessor::kIntel;
  bool float_data = false;
  double scale = 0.1;  // |POINT:SCALE| for integer data
  int points = 3;
  int frames = 10;
  int first_frame = 1;
  double rate = 100.0;
  int analog_channels = 0;
  int analog_samples_per_frame = 0;
  std::vector<std::string> analog_labels;  // ANALOG:LABELS where given
  std::string units = "mm";
  std::vector<std::string> labels;  // defaults to M1, M2...
  bool frames_in_trial_fields = false;  // header last frame left at 0xFFFF
  bool point_frames_as_float = false;
  // POINT:DESCRIPTIONS as zero-length strings with dimensions [0, 255, 255, 255, 255]: no
  // bytes, an absurd count (a fuzzer's find).
  bool huge_empty_strings = false;
  // An int16 parameter of dimensions [255] x 8, whose element count overflows 64 bits.
  bool overflowing_dimensions = false;
  // More POINT string parameters, by name (ANGLES, TYPE_GROUPS...).
  std::vector<std::pair<std::string, std::vector<std::string>>> point_strings;
  // Sample position; nullopt for a missing sample (negative residual).
  std::function<std::optional<std::array<double, 3>>(int frame, int point)> position =
      [](int t, int k) { return std::array<double, 3>{10.0 * k + t, -5.0 * k, 0.5 * t}; };
};

class C3dBuilder {
 public:
  explicit C3dBuilder(const C3dSpec& spec) : spec_(spec) {}

  std::vector<std::uint8_t> Build() const {
    std::vector<std::uint8_t> parameters = Parameters();
    const size_t parameter_blocks = (parameters.size() + 4 + 511) / 512;
    const size_t data_block = 2 + parameter_blocks + 1;  // 1-based, after the parameters
    std::vector<std::uint8_t> file(512, 0);
    file[0] = 2;
    file[1] = 0x50;
    Put16(file, 2, spec_.points);
    Put16(file, 4, spec_.analog_channels * spec_.analog_samples_per_frame);
    Put16(file, 6, spec_.first_frame);
    Put16(file, 8, spec_.frames_in_trial_fields ? 0xFFFF : spec_.first_frame + spec_.frames - 1);
    PutFloat(file, 12, static_cast<float>(spec_.float_data ? -spec_.scale : spec_.scale));
    Put16(file, 16, static_cast<int>(data_block));
    Put16(file, 18, spec_.analog_samples_per_frame);
    PutFloat(file, 20, static_cast<float>(spec_.rate));
    // Parameter section header: 4 bytes, then the records.
    std::vector<std::uint8_t> section{1, 0x50, static_cast<std::uint8_t>(parameter_blocks),
                                      static_cast<std::uint8_t>(84 + static_cast<int>(spec_.processor))};
    section.insert(section.end(), parameters.begin(), parameters.end());
    section.resize((data_block - 2) * 512, 0);
    file.insert(file.end(), section.begin(), section.end());
    // Data: per frame, x y z residual per point, then analog samples.
    const size_t value = spec_.float_data ? 4 : 2;
    for (int t = 0; t < spec_.frames; ++t) {
      for (int k = 0; k < spec_.points; ++k) {
        const auto p = spec_.position(t, k);
        for (int axis = 0; axis < 4; ++axis) {
          double v = axis < 3 ? (p ? (*p)[axis] : 0.0) : (p ? 1.0 : -1.0);
          if (!spec_.float_data && axis < 3) v = std::round(v / spec_.scale);
          const size_t at = file.size();
          file.resize(at + value);
          if (spec_.float_data) {
            PutFloat(file, at, static_cast<float>(v));
          } else {
            Put16(file, at, static_cast<int>(v));
          }
        }
      }
      file.resize(file.size() + value * spec_.analog_channels * spec_.analog_samples_per_frame, 0);
    }
    file.resize((file.size() + 511) / 512 * 512, 0);
    return file;
  }

 private:
  void Put16(std::vector<std::uint8_t>& b, size_t at, int v) const {
    const auto u = static_cast<std::uint16_t>(v);
    if (spec_.processor == mocap::C3dProcessor::kMips) {
      b[at] = static_cast<std::uint8_t>(u >> 8);
      b[at + 1] = static_cast<std::uint8_t>(u);
    } else {
      b[at] = static_cast<std::uint8_t>(u);
      b[at + 1] = static_cast<std::uint8_t>(u >> 8);
    }
  }
  void PutFloat(std::vector<std::uint8_t>& b, size_t at, float f) const {
    std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
    switch (spec_.processor) {
      case mocap::C3dProcessor::kIntel:
        for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(bits >> (8 * i));
        break;
      case mocap::C3dProcessor::kMips:
        for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(bits >> (24 - 8 * i));
        break;
      case mocap::C3dProcessor::kDec: {
        bits = f == 0.0f ? 0u : std::bit_cast<std::uint32_t>(f * 4.0f);
        b[at] = static_cast<std::uint8_t>(bits >> 16);
        b[at + 1] = static_cast<std::uint8_t>(bits >> 24);
        b[at + 2] = static_cast<std::uint8_t>(bits);
        b[at + 3] = static_cast<std::uint8_t>(bits >> 8);
        break;
      }
    }
  }

  // One record: name, group id, next-pointer, body.
  void Record(std::vector<std::uint8_t>& out, const std::string& name, int id, bool locked,
              const std::vector<std::uint8_t>& body) const {
    const int n = static_cast<int>(name.size());
    out.push_back(static_cast<std::uint8_t>(locked ? -n : n));
    out.push_back(static_cast<std::uint8_t>(id));
    out.insert(out.end(), name.begin(), name.end());
    const size_t at = out.size();
    out.resize(at + 2);
    Put16(out, at, static_cast<int>(body.size() + 2));
    out.insert(out.end(), body.begin(), body.end());
  }
  void Group(std::vector<std::uint8_t>& out, const std::string& name, int id) const {
    Record(out, name, -id, false, {0});
  }
  void Int16(std::vector<std::uint8_t>& out, int group, const std::string& name,
             const std::vector<int>& values, bool locked = false) const {
    std::vector<std::uint8_t> body{2, static_cast<std::uint8_t>(values.size() == 1 ? 0 : 1)};
    if (values.size() != 1) body.push_back(static_cast<std::uint8_t>(values.size()));
    for (const int v : values) {
      const size_t at = body.size();
      body.resize(at + 2);
      Put16(body, at, v);
    }
    body.push_back(0);
    Record(out, name, group, locked, body);
  }
  void Float(std::vector<std::uint8_t>& out, int group, const std::string& name, double v) const {
    std::vector<std::uint8_t> body{4, 0, 0, 0, 0, 0};
    PutFloat(body, 2, static_cast<float>(v));
    body.push_back(0);
    Record(out, name, group, false, body);
  }
  void Strings(std::vector<std::uint8_t>& out, int group, const std::string& name,
               const std::vector<std::string>& strings, int length) const {
    std::vector<std::uint8_t> body{0xFF, 2, static_cast<std::uint8_t>(length),
                                   static_cast<std::uint8_t>(strings.size())};
    for (std::string s : strings) {
      s.resize(static_cast<size_t>(length), ' ');
      body.insert(body.end(), s.begin(), s.end());
    }
    body.push_back(0);
    Record(out, name, group, false, body);
  }

  std::vector<std::uint8_t> Parameters() const {
    std::vector<std::uint8_t> out;
    Group(out, "POINT", 1);
    Int16(out, 1, "USED", {spec_.points}, true);
    Float(out, 1, "SCALE", spec_.float_data ? -spec_.scale : spec_.scale);
    Float(out, 1, "RATE", spec_.rate);
    if (spec_.point_frames_as_float) {
      Float(out, 1, "FRAMES", spec_.frames);
    } else {
      Int16(out, 1, "FRAMES", {spec_.frames});
    }
    Strings(out, 1, "UNITS", {spec_.units}, static_cast<int>(spec_.units.size()));
    std::vector<std::string> labels = spec_.labels;
    for (int k = static_cast<int>(labels.size()); k < spec_.points; ++k) {
      labels.push_back("M" + std::to_string(k + 1));
    }
    // 255 labels a parameter: LABELS, LABELS2, ...
    for (size_t first = 0, n = 1; first < labels.size(); first += 255, ++n) {
      const std::vector<std::string> part(labels.begin() + first,
                                          labels.begin() + std::min(labels.size(), first + 255));
      Strings(out, 1, n == 1 ? "LABELS" : "LABELS" + std::to_string(n), part, 8);
    }
    for (const auto& [name, strings] : spec_.point_strings) {
      size_t length = 1;
      for (const auto& text : strings) length = std::max(length, text.size());
      Strings(out, 1, name, strings, static_cast<int>(length));
    }
    if (spec_.huge_empty_strings) {
      Record(out, "DESCRIPTIONS", 1, false, {0xFF, 5, 0, 255, 255, 255, 255, 0});
    }
    if (spec_.overflowing_dimensions) {
      Record(out, "HUGE", 1, false, {2, 8, 255, 255, 255, 255, 255, 255, 255, 255, 0});
    }
    Group(out, "ANALOG", 2);
    Int16(out, 2, "USED", {spec_.analog_channels});
    Float(out, 2, "RATE", spec_.rate * spec_.analog_samples_per_frame);
    if (!spec_.analog_labels.empty()) Strings(out, 2, "LABELS", spec_.analog_labels, 8);
    if (spec_.frames_in_trial_fields) {
      Group(out, "TRIAL", 3);
      const int start = spec_.first_frame, end = spec_.first_frame + spec_.frames - 1;
      Int16(out, 3, "ACTUAL_START_FIELD", {start & 0xFFFF, start >> 16});
      Int16(out, 3, "ACTUAL_END_FIELD", {end & 0xFFFF, end >> 16});
    }
    out.push_back(0);  // terminator
    out.push_back(0);
    return out;
  }

  C3dSpec spec_;
};

}  // namespace testing_files
