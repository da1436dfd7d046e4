// Writing C3D (c3d.org's specification): Intel byte order, float point data, a complete POINT
// group, TRIAL's 32-bit frame range for recordings past 65535 frames, and LABELS2, LABELS3...
// past 255 points.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mocap_io/c3d.h"

namespace mocap {
namespace {

constexpr size_t kBlock = 512;
constexpr std::uint8_t kIntel = 84;
constexpr size_t kMaxPerParameter = 255;  // a dimension is one byte

class Buffer {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(v); }
  void I8(std::int8_t v) { U8(static_cast<std::uint8_t>(v)); }
  void U16(std::uint16_t v) {
    U8(static_cast<std::uint8_t>(v & 0xff));
    U8(static_cast<std::uint8_t>(v >> 8));
  }
  void I16(std::int16_t v) { U16(static_cast<std::uint16_t>(v)); }
  void F32(float v) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    U16(static_cast<std::uint16_t>(bits & 0xffff));
    U16(static_cast<std::uint16_t>(bits >> 16));
  }
  void Text(const std::string& s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }
  void PadTo(size_t multiple) { bytes_.resize((bytes_.size() + multiple - 1) / multiple * multiple, 0); }
  void SetU16(size_t at, std::uint16_t v) {
    bytes_[at] = static_cast<std::uint8_t>(v & 0xff);
    bytes_[at + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  size_t size() const { return bytes_.size(); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

// One parameter's value: type -1 char (rows of fixed width), 2 int16, 4 float.
struct Value {
  int type = 2;
  std::vector<int> dimensions;
  std::vector<double> numbers;
  std::vector<std::string> strings;
};

Value Int16(std::vector<double> numbers, std::vector<int> dimensions = {}) {
  return {2, std::move(dimensions), std::move(numbers), {}};
}
Value Float(std::vector<double> numbers, std::vector<int> dimensions = {}) {
  return {4, std::move(dimensions), std::move(numbers), {}};
}
// Strings as a char array: one string a column of `width` characters, blank-padded; one string
// alone is a one-dimensional array.
Value Chars(std::vector<std::string> strings, bool array) {
  size_t width = 1;
  for (const auto& s : strings) width = std::max(width, s.size());
  Value v{-1, {static_cast<int>(width)}, {}, std::move(strings)};
  if (array) v.dimensions.push_back(static_cast<int>(v.strings.size()));
  return v;
}

class ParameterSection {
 public:
  void Group(const std::string& name, const std::string& description) {
    groups_.push_back({name, description, {}});
  }
  void Add(const std::string& name, Value value, const std::string& description = "") {
    groups_.back().parameters.push_back({name, std::move(value), description});
  }

  // The section from its 4-byte header, padded to whole blocks.
  void Write(Buffer& out) const {
    const size_t start = out.size();
    out.U8(1);  // first parameter block, as writers store it; readers take the header's pointer
    out.U8(0x50);
    out.U8(0);  // the section's blocks: filled in at the end
    out.U8(kIntel);
    for (size_t g = 0; g < groups_.size(); ++g) {
      const auto id = static_cast<std::int8_t>(g + 1);
      Record(out, groups_[g].name, static_cast<std::int8_t>(-id), [&](Buffer&) {}, groups_[g].description, false);
      for (const auto& p : groups_[g].parameters) {
        Record(out, p.name, id, [&](Buffer& b) { Data(b, p.value); }, p.description, false);
      }
    }
    // The last record points to nothing: a zero offset ends the section.
    out.SetU16(last_offset_, 0);
    out.PadTo(kBlock);
    const size_t blocks = (out.size() - start) / kBlock;
    if (blocks > 255) throw std::invalid_argument("C3D: the parameters need more than 255 blocks");
    out.bytes()[start + 2] = static_cast<std::uint8_t>(blocks);
  }

 private:
  struct Parameter {
    std::string name;
    Value value;
    std::string description;
  };
  struct GroupRecord {
    std::string name, description;
    std::vector<Parameter> parameters;
  };

  template <typename Body>
  void Record(Buffer& out, const std::string& name, std::int8_t id, Body body, const std::string& description,
              bool locked) const {
    out.I8(static_cast<std::int8_t>(locked ? -static_cast<int>(name.size()) : static_cast<int>(name.size())));
    out.I8(id);
    out.Text(name);
    const size_t offset_at = out.size();
    out.U16(0);
    body(out);
    out.U8(static_cast<std::uint8_t>(std::min<size_t>(description.size(), 127)));
    out.Text(description.substr(0, 127));
    // The offset counts from its own first byte to the next record.
    out.SetU16(offset_at, static_cast<std::uint16_t>(out.size() - offset_at));
    last_offset_ = offset_at;
  }

  static void Data(Buffer& out, const Value& v) {
    out.I8(static_cast<std::int8_t>(v.type));
    out.U8(static_cast<std::uint8_t>(v.dimensions.size()));
    for (const int d : v.dimensions) out.U8(static_cast<std::uint8_t>(d));
    if (v.type == -1) {
      const size_t width = static_cast<size_t>(v.dimensions[0]);
      for (const auto& s : v.strings) {
        std::string cell = s.substr(0, width);
        cell.resize(width, ' ');
        out.Text(cell);
      }
    } else {
      for (const double n : v.numbers) {
        if (v.type == 2) {
          out.U16(static_cast<std::uint16_t>(static_cast<std::int64_t>(n) & 0xffff));
        } else {
          out.F32(static_cast<float>(n));
        }
      }
    }
  }

  std::vector<GroupRecord> groups_;
  mutable size_t last_offset_ = 0;
};

// A 32-bit frame number as TRIAL stores it: two unsigned 16-bit words, low first.
std::vector<double> Words(size_t v) { return {static_cast<double>(v & 0xffff), static_cast<double>(v >> 16)}; }

// The parameter section of `recording`, its data starting at block `data_block`.
ParameterSection Parameters(const MarkerRecording& recording, size_t data_block) {
  const size_t points = recording.NumPoints(), frames = recording.NumFrames();
  const size_t first = static_cast<size_t>(std::max(recording.first_frame, 0));
  const size_t last = frames > 0 ? first + frames - 1 : first;
  const double rate = recording.rate > 0 ? recording.rate : 0.0;
  ParameterSection parameters;
  parameters.Group("POINT", "3-D point parameters");
  parameters.Add("USED", Int16({static_cast<double>(points)}), "Number of points");
  parameters.Add("SCALE", Float({-1.0}), "Negative: float data");
  parameters.Add("RATE", Float({rate}), "Frames a second");
  parameters.Add("DATA_START", Int16({static_cast<double>(data_block)}), "First block of the point data");
  parameters.Add("FRAMES", frames <= 65535 ? Int16({static_cast<double>(frames)}) : Float({static_cast<double>(frames)}),
                 "Number of frames");
  parameters.Add("UNITS", Chars({recording.units}, false), "Units of the coordinates");
  // 255 labels a parameter at most (a dimension is a byte): LABELS, then LABELS2, LABELS3...
  for (size_t start = 0, k = 1; start == 0 || start < points; start += kMaxPerParameter, ++k) {
    const size_t end = std::min(points, start + kMaxPerParameter);
    const std::vector<std::string> labels(recording.labels.begin() + static_cast<std::ptrdiff_t>(start),
                                          recording.labels.begin() + static_cast<std::ptrdiff_t>(end));
    const std::string suffix = k == 1 ? "" : std::to_string(k);
    parameters.Add("LABELS" + suffix, Chars(labels, true), "Point labels");
    parameters.Add("DESCRIPTIONS" + suffix, Chars(std::vector<std::string>(labels.size(), ""), true),
                   "Point descriptions");
  }
  parameters.Group("ANALOG", "Analog parameters");
  parameters.Add("USED", Int16({0}), "Number of analog channels");
  parameters.Add("RATE", Float({rate}), "Samples a second");
  parameters.Group("TRIAL", "Trial parameters");
  parameters.Add("ACTUAL_START_FIELD", Int16(Words(first), {2}), "First frame (32 bits, low word first)");
  parameters.Add("ACTUAL_END_FIELD", Int16(Words(last), {2}), "Last frame (32 bits, low word first)");
  return parameters;
}

}  // namespace

void WriteC3d(std::ostream& out, const MarkerRecording& recording) {
  if (recording.dims != 3) throw std::invalid_argument("C3D holds 3-D points; this recording is 2-D");
  const size_t points = recording.NumPoints(), frames = recording.NumFrames();
  if (points > 65535) throw std::invalid_argument("C3D holds at most 65535 points");
  const size_t first = static_cast<size_t>(std::max(recording.first_frame, 0));
  const size_t last = frames > 0 ? first + frames - 1 : first;

  // The parameters' size does not depend on where the data start: measure it, then write.
  Buffer probe;
  Parameters(recording, 0).Write(probe);
  const size_t data_block = 2 + probe.size() / kBlock;
  if (data_block > 65535) throw std::invalid_argument("C3D: the data section would start past block 65535");

  Buffer file;
  file.U8(2);  // the parameters start at block 2
  file.U8(0x50);
  file.U16(static_cast<std::uint16_t>(points));
  file.U16(0);  // analog samples a frame
  file.U16(static_cast<std::uint16_t>(std::min<size_t>(first, 65535)));
  file.U16(static_cast<std::uint16_t>(std::min<size_t>(last, 65535)));  // TRIAL has it whole
  file.U16(10);  // the largest gap to interpolate, which readers may use
  file.F32(-1.0f);
  file.U16(static_cast<std::uint16_t>(data_block));
  file.U16(0);  // analog samples a channel and frame
  file.F32(static_cast<float>(recording.rate > 0 ? recording.rate : 0.0));
  file.PadTo(kBlock);
  Parameters(recording, data_block).Write(file);
  // A frame's points as x, y, z and the residual word (-1: missing), all float, in the
  // recording's units (POINT:UNITS).
  for (size_t f = 0; f < frames; ++f) {
    for (size_t p = 0; p < points; ++p) {
      const bool present = recording.Present(f, p);
      for (int axis = 0; axis < 3; ++axis) file.F32(present ? static_cast<float>(recording.At(f, p, axis)) : 0.0f);
      file.F32(present ? 0.0f : -1.0f);
    }
  }
  file.PadTo(kBlock);
  out.write(reinterpret_cast<const char*>(file.bytes().data()), static_cast<std::streamsize>(file.size()));
}

}  // namespace mocap
