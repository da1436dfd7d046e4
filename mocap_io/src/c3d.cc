#include "mocap_io/c3d.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "mocap_io/io_error.h"
#include "file_bytes.h"
#include "mocap_io/units.h"

namespace mocap {
namespace {

constexpr size_t kBlock = 512;

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string TrimTrailing(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t')) s.pop_back();
  return s;
}

// Bounds-checked access to the file's bytes in the byte order of its processor.
class Bytes {
 public:
  Bytes(std::span<const std::uint8_t> bytes, const std::string& name)
      : bytes_(bytes), name_(name) {}

  size_t size() const { return bytes_.size(); }
  const std::string& name() const { return name_; }
  void SetProcessor(C3dProcessor p) { processor_ = p; }
  C3dProcessor processor() const { return processor_; }

  [[noreturn]] void Fail(size_t offset, const std::string& reason) const {
    throw IoError(name_, "byte " + std::to_string(offset), reason);
  }
  void Need(size_t offset, size_t count, const char* what) const {
    if (offset > bytes_.size() || count > bytes_.size() - offset) {
      Fail(offset, std::string(what) + " runs past the end of the file (" +
                       std::to_string(bytes_.size()) + " bytes)");
    }
  }
  bool Has(size_t offset, size_t count) const {
    return offset <= bytes_.size() && count <= bytes_.size() - offset;
  }
  std::uint8_t U8(size_t offset) const {
    Need(offset, 1, "a byte");
    return bytes_[offset];
  }
  std::int8_t I8(size_t offset) const { return static_cast<std::int8_t>(U8(offset)); }
  std::int16_t I16(size_t offset) const {
    Need(offset, 2, "a 16-bit word");
    return DecodeInt16(&bytes_[offset]);
  }
  std::uint16_t U16(size_t offset) const { return static_cast<std::uint16_t>(I16(offset)); }
  float F32(size_t offset) const {
    Need(offset, 4, "a 32-bit float");
    return DecodeFloat(&bytes_[offset]);
  }
  std::string String(size_t offset, size_t length) const {
    Need(offset, length, "a string");
    return {reinterpret_cast<const char*>(&bytes_[offset]), length};
  }
  const std::uint8_t* Data(size_t offset) const { return &bytes_[offset]; }

  std::int16_t DecodeInt16(const std::uint8_t* p) const {
    const auto v = processor_ == C3dProcessor::kMips
                       ? static_cast<std::uint16_t>(p[0] << 8 | p[1])
                       : static_cast<std::uint16_t>(p[1] << 8 | p[0]);
    return static_cast<std::int16_t>(v);
  }
  float DecodeFloat(const std::uint8_t* p) const { return DecodeFloatAs(processor_, p); }

  static float DecodeFloatAs(C3dProcessor processor, const std::uint8_t* p) {
    std::uint32_t bits = 0;
    switch (processor) {
      case C3dProcessor::kIntel:
        bits = std::uint32_t(p[3]) << 24 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[1]) << 8 | p[0];
        return std::bit_cast<float>(bits);
      case C3dProcessor::kMips:
        bits = std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
        return std::bit_cast<float>(bits);
      case C3dProcessor::kDec: {
        // VAX F-floating: two little-endian 16-bit words, the one holding sign and exponent
        // first, and an exponent bias of 128 on a 0.1m mantissa, i.e. 4 times the IEEE value
        // of the same bits once the words are swapped. Exponent 0 is zero.
        bits = std::uint32_t(p[1]) << 24 | std::uint32_t(p[0]) << 16 | std::uint32_t(p[3]) << 8 | p[2];
        if ((bits & 0x7f800000u) == 0) return 0.0f;
        return std::bit_cast<float>(bits) / 4.0f;
      }
    }
    return 0.0f;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  const std::string& name_;
  C3dProcessor processor_ = C3dProcessor::kIntel;
};

struct Header {
  size_t parameter_block = 0;
  std::uint16_t points = 0;
  std::uint16_t analog_per_frame = 0;  // analog samples of all channels in one 3-D frame
  std::uint16_t first_frame = 0, last_frame = 0;
  float scale = 0.0f;
  std::uint16_t data_block = 0;
  float rate = 0.0f;
};

// The parameter section: records of groups (negative id) and parameters (positive id), each
// with a pointer to the next. It lies between its start and the data section.
std::vector<C3dParameter> ReadParameters(const Bytes& bytes, size_t start, size_t area_end,
                                         std::vector<std::string>& warnings) {
  const size_t declared_blocks = bytes.U8(start + 2);
  const size_t declared_end = start + declared_blocks * kBlock;
  std::map<int, std::string> group_names;
  std::vector<std::pair<C3dParameter, int>> read;  // with their group ids
  bool overflow_noted = false;
  size_t pos = start + 4;
  while (true) {
    if (pos + 2 > area_end) {
      warnings.push_back("the parameter section has no terminator before byte " +
                         std::to_string(area_end));
      break;
    }
    const int name_length_signed = bytes.I8(pos);
    const int id = bytes.I8(pos + 1);
    if (name_length_signed == 0 || id == 0) break;  // the end of the section
    if (pos >= declared_end && !overflow_noted) {
      warnings.push_back("the parameter section overflows its " + std::to_string(declared_blocks) +
                         " declared blocks; read on");
      overflow_noted = true;
    }
    const size_t name_length = static_cast<size_t>(std::abs(name_length_signed));
    const size_t offset_at = pos + 2 + name_length;
    if (offset_at + 2 > area_end) {
      warnings.push_back("a parameter record at byte " + std::to_string(pos) +
                         " runs out of the parameter section; the rest is not read");
      break;
    }
    const std::string name = Upper(bytes.String(pos + 2, name_length));
    std::uint16_t offset = bytes.U16(offset_at);
    // A pointer to the next record that leaves the section: some writers stored this one word
    // in the other byte order; otherwise nothing after this record can be found.
    bool last = offset == 0;
    const auto inside = [&](std::uint16_t o) { return offset_at + o > pos && offset_at + o <= area_end; };
    if (!last && !inside(offset)) {
      const auto swapped = static_cast<std::uint16_t>(offset << 8 | offset >> 8);
      if (inside(swapped)) {
        warnings.push_back("the pointer after parameter " + name + " at byte " +
                           std::to_string(offset_at) + " is byte-swapped; read as " +
                           std::to_string(swapped));
        offset = swapped;
      } else {
        warnings.push_back("the pointer after parameter " + name + " at byte " +
                           std::to_string(offset_at) +
                           " points outside the parameter section; the parameters after it are not read");
        last = true;
      }
    }
    const size_t record_end = last ? area_end : offset_at + offset;
    const size_t body = offset_at + 2;
    // A record whose contents run past its end: where its pointer leads on to the next record,
    // the pointer and the contents disagree and either may be wrong, so nothing after it can be
    // trusted: an error. Where the pointer leads nowhere (the last record we can read), the
    // record alone is damaged: it is skipped with a warning, and what was read before it stands.
    struct Damaged {
      std::string reason;
    };
    const auto overrun = [&](const std::string& what, size_t end) {
      if (end > record_end) {
        throw Damaged{what + " run to byte " + std::to_string(end) + ", past the record's end at byte " +
                      std::to_string(record_end)};
      }
    };
    try {
    if (id < 0) {
      overrun("description length", body + 1);
      group_names[-id] = name;
    } else {
      C3dParameter p;
      p.name = name;
      p.locked = name_length_signed < 0;
      overrun("type and dimensions", body + 2);
      p.type = bytes.I8(body);
      const size_t num_dims = bytes.U8(body + 1);
      overrun("dimensions", body + 2 + num_dims);
      // The dimensions' product, stopped before it can overflow: past the file's size it is
      // a damaged record anyway.
      size_t count = 1;
      for (size_t d = 0; d < num_dims; ++d) {
        p.dimensions.push_back(bytes.U8(body + 2 + d));
        count = std::min(count * static_cast<size_t>(p.dimensions.back()), bytes.size() + 1);
      }
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4) {
        warnings.push_back("parameter " + name + " at byte " + std::to_string(pos) +
                           " has data type " + std::to_string(p.type) +
                           " (none of -1, 1, 2, 4): skipped");
      } else {
        const size_t element = static_cast<size_t>(std::abs(p.type));
        const size_t data_at = body + 2 + num_dims;
        overrun(std::to_string(count * element) + " data bytes", data_at + count * element);
        if (p.type == -1) {
          // Strings run along the first dimension; a zero first dimension (a vendor fault)
          // still holds the other dimensions' count of empty strings.
          const size_t length = num_dims == 0 ? 1 : static_cast<size_t>(p.dimensions[0]);
          size_t num_strings = 1;
          for (size_t d = 1; d < num_dims; ++d) {
            num_strings = std::min(num_strings * static_cast<size_t>(p.dimensions[d]), size_t{1} << 32);
          }
          // Empty strings take no bytes, so their count is bounded by nothing in the file.
          if (length == 0 && num_strings > 65535) {
            warnings.push_back("parameter " + name + " claims " + std::to_string(num_strings) +
                               " empty strings: read as none");
            num_strings = 0;
          }
          for (size_t k = 0; k < num_strings; ++k) {
            p.strings.push_back(TrimTrailing(bytes.String(data_at + k * length, length)));
          }
        } else {
          p.numbers.reserve(count);
          for (size_t k = 0; k < count; ++k) {
            const size_t at = data_at + k * element;
            p.numbers.push_back(p.type == 1   ? static_cast<double>(bytes.U8(at))
                                : p.type == 2 ? static_cast<double>(bytes.I16(at))
                                              : static_cast<double>(bytes.F32(at)));
          }
        }
        const size_t description_at = data_at + count * element;
        if (description_at < record_end) {
          const size_t length = bytes.U8(description_at);
          if (description_at + 1 + length <= record_end) {
            p.description = bytes.String(description_at + 1, length);
          }
        }
        read.emplace_back(std::move(p), id);
      }
    }
    } catch (const Damaged& damaged) {
      if (!last) bytes.Fail(pos, "parameter record " + name + ": " + damaged.reason);
      warnings.push_back("parameter record " + name + " at byte " + std::to_string(pos) + " is damaged (" +
                         damaged.reason + "): skipped");
    }
    if (last) break;
    pos = offset_at + offset;
  }
  std::vector<C3dParameter> parameters;
  for (auto& [p, group_id] : read) {
    const auto it = group_names.find(group_id);
    p.group = it != group_names.end() ? it->second : "GROUP" + std::to_string(group_id);
    parameters.push_back(std::move(p));
  }
  return parameters;
}

// An unsigned count stored in a signed 16-bit parameter (or a float one, for counts > 32767).
// `count` strings of GROUP:NAME, then of NAME2, NAME3... (255 a parameter at most), as stated;
// blank where the file has fewer.
std::vector<std::string> Strings(const C3dFile& file, const std::string& group, const std::string& name,
                                 size_t count) {
  std::vector<std::string> strings;
  if (const C3dParameter* p = file.Find(group, name)) strings = p->strings;
  for (int k = 2; strings.size() < count; ++k) {
    const C3dParameter* more = file.Find(group, name + std::to_string(k));
    if (!more) break;
    strings.insert(strings.end(), more->strings.begin(), more->strings.end());
  }
  strings.resize(count);
  return strings;
}

std::optional<size_t> Count(const C3dParameter* p) {
  if (!p || p->numbers.empty()) return std::nullopt;
  double v = p->numbers[0];
  if (p->type == 2 && v < 0) v += 65536.0;
  if (!(v >= 0) || v > 4e9) return std::nullopt;
  return static_cast<size_t>(v);
}

// The 32-bit frame number stored as two unsigned 16-bit words, low word first.
std::optional<size_t> Field32(const C3dParameter* p) {
  if (!p || p->numbers.size() < 2) return std::nullopt;
  const auto word = [](double v) { return static_cast<size_t>(v < 0 ? v + 65536.0 : v); };
  return word(p->numbers[0]) + 65536 * word(p->numbers[1]);
}

// The labels (unique, as the recording has them) of the points that the file's point-type
// parameters name: a model's computed angles, forces, moments, powers, scalars and reactions.
// POINT:TYPE_GROUPS holds (parameter, type) pairs; a type of MARKER is markers.
std::vector<std::string> ComputedLabels(const C3dFile& file) {
  std::set<std::string> types{"ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS"};
  if (const C3dParameter* groups = file.Find("POINT", "TYPE_GROUPS")) {
    for (size_t k = 0; k + 1 < groups->strings.size(); k += 2) {
      std::string type = groups->strings[k + 1], name = groups->strings[k];
      for (std::string* text : {&type, &name}) {
        std::transform(text->begin(), text->end(), text->begin(), [](unsigned char c) { return std::toupper(c); });
      }
      if (!type.empty() && type != "MARKER" && type != "MARKERS") types.insert(name);
    }
  }
  std::set<std::string> named;
  for (const std::string& type : types) {
    if (type == "LABELS" || type.rfind("DESCRIPTIONS", 0) == 0 || type == "UNITS") continue;
    const C3dParameter* p = file.Find("POINT", type);
    if (!p) continue;
    for (const std::string& label : p->strings) {
      if (!label.empty()) named.insert(label);
    }
  }
  std::vector<std::string> computed;
  for (size_t k = 0; k < file.stated_labels.size(); ++k) {
    if (named.count(file.stated_labels[k])) computed.push_back(file.recording.labels[k]);
  }
  return computed;
}

void MakeLabelsUnique(std::vector<std::string>& labels, std::vector<std::string>& warnings) {
  std::set<std::string> seen(labels.begin(), labels.end());
  std::map<std::string, int> uses;
  for (std::string& label : labels) {
    if (++uses[label] == 1) continue;
    int n = uses[label];
    std::string unique;
    do {
      unique = label + "_" + std::to_string(n++);
    } while (seen.count(unique));
    warnings.push_back("duplicate label '" + label + "' renamed '" + unique + "'");
    seen.insert(unique);
    label = unique;
  }
}

// Straight into the recording's samples (`samples`: its floats or its doubles), a window of frames
// at a time when the file is mapped in windows: 4 MiB of the file resident at most beside them.
template <typename T, typename Decode>
void DecodePoints(const Bytes& bytes, size_t data_at, size_t frames, size_t points,
                  size_t stride, size_t value_size, double scale, std::span<T> samples,
                  const FileBytes* windows, Decode decode) {
  const size_t window = std::max<size_t>(1, (size_t{4} << 20) / std::max<size_t>(stride, 1));
  for (size_t t = 0; t < frames; ++t) {
    if (windows && t % window == 0) {
      if (t > 0) windows->Release(data_at + (t - window) * stride, data_at + t * stride);
      windows->Load(data_at + t * stride, data_at + std::min(frames, t + window) * stride);
    }
    const std::uint8_t* frame = bytes.Data(data_at + t * stride);
    T* out = &samples[t * points * 3];
    for (size_t k = 0; k < points; ++k, frame += 4 * value_size, out += 3) {
      // The fourth word: camera bits over the residual; negative marks an invalid sample.
      if (decode(frame + 3 * value_size) < 0) continue;
      out[0] = static_cast<T>(decode(frame) * scale);
      out[1] = static_cast<T>(decode(frame + value_size) * scale);
      out[2] = static_cast<T>(decode(frame + 2 * value_size) * scale);
    }
  }
}

}  // namespace

const char* ToString(C3dProcessor processor) {
  switch (processor) {
    case C3dProcessor::kIntel:
      return "Intel";
    case C3dProcessor::kDec:
      return "DEC";
    case C3dProcessor::kMips:
      return "MIPS";
  }
  return "?";
}

const C3dParameter* C3dFile::Find(const std::string& group, const std::string& name) const {
  const std::string g = Upper(group), n = Upper(name);
  for (const C3dParameter& p : parameters) {
    if (p.group == g && p.name == n) return &p;
  }
  return nullptr;
}

namespace {

// The header, the processor and the parameter section of a file whose first `data.size()`
// bytes `bytes` holds (the whole file, or only its start when planning work).
Header ReadHeaderAndParameters(Bytes& bytes, std::span<const std::uint8_t> data, C3dFile& file) {
  if (data.empty()) throw IoError(bytes.name(), "", "the file is empty");
  if (data.size() < kBlock) bytes.Fail(0, "shorter than the 512-byte C3D header");
  if (bytes.U8(1) != 0x50) bytes.Fail(1, "not a C3D file (the header's second byte is not 0x50)");

  Header header;
  header.parameter_block = bytes.U8(0);
  if (header.parameter_block == 0) bytes.Fail(0, "the parameter section pointer is 0");
  const size_t parameter_start = (header.parameter_block - 1) * kBlock;
  if (!bytes.Has(parameter_start, 4)) {
    bytes.Fail(0, "the parameter section pointer (block " + std::to_string(header.parameter_block) +
                      ") points outside the file");
  }
  const int processor_code = bytes.U8(parameter_start + 3);
  if (processor_code < 84 || processor_code > 86) {
    bytes.Fail(parameter_start + 3, "unknown processor type " + std::to_string(processor_code) +
                                        " (84 Intel, 85 DEC, 86 MIPS)");
  }
  file.processor = static_cast<C3dProcessor>(processor_code - 84);
  bytes.SetProcessor(file.processor);

  header.points = bytes.U16(2);
  header.analog_per_frame = bytes.U16(4);
  header.first_frame = bytes.U16(6);
  header.last_frame = bytes.U16(8);
  header.scale = bytes.F32(12);
  header.data_block = bytes.U16(16);
  header.rate = bytes.F32(20);

  // The parameters end where the data begin, when the header says where that is.
  const size_t header_data_at = header.data_block > 0 ? (size_t{header.data_block} - 1) * kBlock : 0;
  const size_t parameter_end =
      header_data_at > parameter_start ? std::min(header_data_at, data.size()) : data.size();
  file.parameters = ReadParameters(bytes, parameter_start, parameter_end, file.warnings);
  return header;
}

// The first frame's number and the count of frames: 32-bit TRIAL fields where present, then the
// header, then POINT:FRAMES beyond 65535.
std::pair<size_t, size_t> FirstFrameAndCount(const Header& header, const C3dFile& file) {
  size_t first_frame = header.first_frame;
  size_t frames = header.last_frame >= header.first_frame
                      ? size_t{header.last_frame} - header.first_frame + 1
                      : 0;
  const auto start_field = Field32(file.Find("TRIAL", "ACTUAL_START_FIELD"));
  const auto end_field = Field32(file.Find("TRIAL", "ACTUAL_END_FIELD"));
  if (start_field && end_field && *end_field >= *start_field && *end_field - *start_field + 1 > frames) {
    first_frame = *start_field;
    frames = *end_field - *start_field + 1;
  } else if (const auto point_frames = Count(file.Find("POINT", "FRAMES"));
             point_frames && *point_frames > frames &&
             *point_frames > size_t{65535} - header.first_frame + 1) {
    frames = *point_frames;  // more frames than the header's 16-bit last frame can number
  }
  return {first_frame, frames};
}

// ParseC3d, and with `windows` (the mapping `data` lies in) the points read a window at a time.
C3dFile ParseC3dFrom(std::span<const std::uint8_t> data, const std::string& name, const FileBytes* windows) {
  Bytes bytes(data, name);
  C3dFile file;
  const Header header = ReadHeaderAndParameters(bytes, data, file);
  std::vector<std::string>& warnings = file.warnings;
  // Points and their format: the parameters where present, the header otherwise.
  const size_t points = Count(file.Find("POINT", "USED")).value_or(header.points);
  const C3dParameter* scale_parameter = file.Find("POINT", "SCALE");
  double scale = header.scale;
  if (scale_parameter && !scale_parameter->numbers.empty()) {
    scale = scale_parameter->numbers[0];
  } else {
    warnings.push_back("no POINT:SCALE; the header's scale is used");
  }
  if (!std::isfinite(scale)) bytes.Fail(12, "the point scale is not a number");
  file.point_scale = scale;
  file.float_data = scale < 0;
  const double int_scale = scale == 0 ? 1.0 : std::abs(scale);

  double rate = header.rate;
  if (const C3dParameter* p = file.Find("POINT", "RATE"); p && !p->numbers.empty() && p->numbers[0] > 0) {
    rate = p->numbers[0];
  }
  if (!(rate > 0 && rate < 1e7)) {
    warnings.push_back("no usable frame rate in the header or POINT:RATE");
    rate = 0.0;
  }

  // Data start: the header's pointer; POINT:DATA_START where the header has none.
  size_t data_block = header.data_block;
  if (data_block == 0) {
    data_block = Count(file.Find("POINT", "DATA_START")).value_or(0);
    if (data_block == 0) bytes.Fail(16, "no data section pointer in the header or POINT:DATA_START");
  }
  const size_t data_at = (data_block - 1) * kBlock;
  if (data_at > data.size()) {
    bytes.Fail(16, "the data section pointer (block " + std::to_string(data_block) +
                       ") points outside the file");
  }

  const auto [first_frame, frames] = FirstFrameAndCount(header, file);

  // Analog samples follow each frame's points. Writers disagree on the header's count (some
  // store channels, not channels x samples a frame), so the parameters' count is a second
  // candidate; the larger layout that the file holds is the one written.
  const size_t value_size = file.float_data ? 4 : 2;
  std::vector<size_t> analog_candidates{header.analog_per_frame};
  const auto analog_used = Count(file.Find("ANALOG", "USED"));
  const C3dParameter* analog_rate = file.Find("ANALOG", "RATE");
  if (analog_used && analog_rate && !analog_rate->numbers.empty() && rate > 0) {
    const double per_frame = std::round(analog_rate->numbers[0] / rate);
    if (per_frame >= 0 && per_frame < 1e6) {
      analog_candidates.push_back(*analog_used * static_cast<size_t>(per_frame));
    }
  }
  std::sort(analog_candidates.begin(), analog_candidates.end(), std::greater<>());
  const size_t data_bytes = data.size() - data_at;
  size_t stride = 0;
  for (const size_t analog : analog_candidates) {
    stride = (4 * points + analog) * value_size;
    if (stride == 0 || frames <= data_bytes / stride) break;
  }
  if (points > 0 && stride > 0 && frames > data_bytes / stride) {
    bytes.Fail(data.size(), "truncated: the data section holds " + std::to_string(data_bytes / stride) +
                                " whole frames of the " + std::to_string(frames) + " declared");
  }

  file.frames = frames;
  file.analog.channels = std::min<size_t>(analog_used.value_or(0), 65535);  // ANALOG:USED is 16-bit
  if (analog_rate && !analog_rate->numbers.empty() && analog_rate->numbers[0] > 0) {
    file.analog.rate = analog_rate->numbers[0];
  }
  file.analog.labels = Strings(file, "ANALOG", "LABELS", file.analog.channels);
  file.analog.units = Strings(file, "ANALOG", "UNITS", file.analog.channels);

  MarkerRecording& rec = file.recording;
  rec.dims = 3;
  rec.rate = rate;
  rec.first_frame = static_cast<int>(first_frame);

  std::vector<std::string> labels = Strings(file, "POINT", "LABELS", points);
  file.stated_labels = labels;
  for (size_t k = 0; k < points; ++k) {
    if (labels[k].empty()) labels[k] = "POINT" + std::to_string(k + 1);
  }
  MakeLabelsUnique(labels, warnings);
  rec.labels = std::move(labels);
  file.computed_labels = ComputedLabels(file);

  const C3dParameter* units = file.Find("POINT", "UNITS");
  rec.file_units = units && !units->strings.empty() ? units->strings[0] : "mm";
  rec.units = rec.file_units;

  // Single precision loses nothing of float points in millimetres (or in units kept as stored):
  // they are the file's own values, bit for bit. A 16-bit integer times the scale would round
  // (below the scale's step, but a TRC written from it would show it), and so would converting
  // other units to millimetres: those are held as double.
  const bool single = file.float_data && MillimetresPerUnit(rec.file_units).value_or(1.0) == 1.0;
  rec.ResizeMissing(frames, single ? MarkerRecording::Precision::kSingle : MarkerRecording::Precision::kDouble);
  const auto decode = [&](auto samples) {
    if (file.float_data) {
      const C3dProcessor processor = file.processor;
      DecodePoints(bytes, data_at, frames, points, stride, 4, 1.0, samples, windows,
                   [processor](const std::uint8_t* p) { return Bytes::DecodeFloatAs(processor, p); });
    } else {
      DecodePoints(bytes, data_at, frames, points, stride, 2, int_scale, samples, windows,
                   [&bytes](const std::uint8_t* p) { return bytes.DecodeInt16(p); });
    }
  };
  if (points > 0 && frames > 0) {
    if (single) {
      decode(rec.floats());
    } else {
      decode(rec.doubles());
    }
  }
  if (!NormaliseToMillimetres(rec)) {
    warnings.push_back("unknown POINT:UNITS '" + rec.file_units + "'; coordinates kept as stored");
  }
  return file;
}

}  // namespace

C3dFile ParseC3d(std::span<const std::uint8_t> data, const std::string& name) {
  return ParseC3dFrom(data, name, nullptr);
}

C3dFile ReadC3d(const std::string& path) {
  const FileBytes file(path, FileBytes::Use::kInWindows);
  return ParseC3dFrom(file.bytes(), path, &file);
}

size_t C3dDeclaredFrames(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "", "cannot open the file");
  // The header and the parameter section only: the section starts at the block the header's
  // first byte names and spans at most 255 blocks.
  std::vector<std::uint8_t> start(kBlock);
  in.read(reinterpret_cast<char*>(start.data()), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<size_t>(in.gcount()));
  if (start.size() == kBlock) {
    start.resize((size_t{start[0]} + 255) * kBlock);
    in.read(reinterpret_cast<char*>(start.data()) + kBlock, static_cast<std::streamsize>(start.size() - kBlock));
    start.resize(kBlock + static_cast<size_t>(in.gcount()));
  }
  Bytes bytes(start, path);
  C3dFile file;
  const Header header = ReadHeaderAndParameters(bytes, start, file);
  return FirstFrameAndCount(header, file).second;
}

}  // namespace mocap
