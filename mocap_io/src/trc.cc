#include "mocap_io/trc.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "decimal.h"
#include "file_bytes.h"
#include "mocap_io/io_error.h"
#include "mocap_io/units.h"

namespace mocap {
namespace {

// A line's cells, as views into it: split on tabs, keeping empty cells (blanks trimmed), where it
// has tabs; on runs of blanks otherwise. `cells` is reused: a file's rows are split without an
// allocation a cell (their strings were most of the time and memory of reading a long file).
void SplitCells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  if (line.find('\t') != std::string_view::npos) {
    size_t start = 0;
    while (true) {
      const size_t tab = line.find('\t', start);
      std::string_view cell = line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start);
      while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
      while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
      cells.push_back(cell);
      if (tab == std::string_view::npos) break;
      start = tab + 1;
    }
  } else {
    // The blanks of the C locale's isspace, as a stream's >> splits.
    const auto blank = [](char c) { return c == ' ' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; };
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && blank(line[i])) ++i;
      const size_t start = i;
      while (i < line.size() && !blank(line[i])) ++i;
      if (i > start) cells.push_back(line.substr(start, i - start));
    }
  }
}

std::vector<std::string> Cells(std::string_view line) {
  std::vector<std::string_view> views;
  SplitCells(line, views);
  return {views.begin(), views.end()};
}

std::optional<double> Number(std::string_view cell) { return ReadNumber(cell); }

// Lines 2 and 3 of the header: its keys and their values.
std::map<std::string, std::string> HeaderFields(std::string_view keys_line, std::string_view values_line) {
  const std::vector<std::string> keys = Cells(keys_line), values = Cells(values_line);
  std::map<std::string, std::string> header;
  for (size_t k = 0; k < keys.size() && k < values.size(); ++k) {
    if (!keys[k].empty()) header[keys[k]] = values[k];
  }
  return header;
}

}  // namespace

size_t TrcDeclaredFrames(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "", "cannot open the file");
  std::string lines[3];
  for (auto& line : lines) {
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
  }
  if (lines[0].rfind("PathFileType", 0) != 0) {
    throw IoError(path, "line 1", "not a TRC file: the first line must start with 'PathFileType'");
  }
  const auto header = HeaderFields(lines[1], lines[2]);
  if (const auto it = header.find("NumFrames"); it != header.end()) {
    if (const auto n = Number(it->second); n && *n >= 0 && *n < 1e9) return static_cast<size_t>(*n);
  }
  // No usable count: the rows after the header's two remaining lines, counted.
  size_t rows = 0;
  std::string line;
  for (int skip = 0; skip < 2 && std::getline(in, line); ++skip) {
  }
  while (std::getline(in, line)) rows += line.find_first_not_of(" \t\r") != std::string::npos;
  return rows;
}

TrcFile ParseTrc(std::string_view text, const std::string& name) {
  std::vector<std::string_view> lines;
  for (size_t start = 0; start < text.size();) {
    const size_t end = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  const auto fail = [&](size_t line, const std::string& reason) -> IoError {
    return IoError(name, "line " + std::to_string(line), reason);
  };
  if (lines.empty() || (lines.size() == 1 && lines[0].empty())) {
    throw IoError(name, "", "the file is empty");
  }
  if (lines[0].rfind("PathFileType", 0) != 0) {
    throw fail(1, "not a TRC file: the first line must start with 'PathFileType'");
  }
  if (lines.size() < 5) {
    throw fail(lines.size(), "truncated: a TRC header has 5 lines (path, keys, values, labels, "
                             "coordinates), found " + std::to_string(lines.size()));
  }
  TrcFile file;
  // Lines 2 and 3: header keys and their values.
  std::map<std::string, std::string> header = HeaderFields(lines[1], lines[2]);
  MarkerRecording& rec = file.recording;
  const auto header_number = [&](const char* key) -> std::optional<double> {
    const auto it = header.find(key);
    return it == header.end() ? std::nullopt : Number(it->second);
  };
  rec.rate = header_number("DataRate").value_or(0.0);
  if (!(rec.rate > 0)) {
    file.warnings.push_back("no DataRate in the header");
    rec.rate = 0.0;
  }
  rec.file_units = header.count("Units") ? header["Units"] : "mm";
  if (!MillimetresPerUnit(rec.file_units)) throw fail(3, "unknown units '" + rec.file_units + "'");

  // Line 4: Frame#, Time, then a label every three columns.
  const std::vector<std::string> label_cells = Cells(lines[3]);
  if (label_cells.size() < 2 || label_cells[0].rfind("Frame", 0) != 0) {
    throw fail(4, "expected the label line 'Frame#  Time  LABEL ...'");
  }
  std::vector<std::string> labels;
  const bool tabbed = lines[3].find('\t') != std::string_view::npos;
  for (size_t c = 2; c < label_cells.size(); c += tabbed ? 3 : 1) labels.push_back(label_cells[c]);
  while (!labels.empty() && labels.back().empty()) labels.pop_back();
  // Some writers name fewer markers than they store: NumMarkers counts the columns.
  const auto declared = header_number("NumMarkers");
  if (declared && *declared >= 0 && *declared < 100000 && static_cast<size_t>(*declared) != labels.size()) {
    file.warnings.push_back("NumMarkers says " + std::to_string(static_cast<size_t>(*declared)) +
                            ", the label line names " + std::to_string(labels.size()));
    labels.resize(std::max(labels.size(), static_cast<size_t>(*declared)));
  }
  // ...and some rows hold more trajectories than either: keep them all, under made-up names.
  // The rows are split twice, to size the samples first and then to read them; the cells are views.
  std::vector<std::string_view> cells;
  const auto RowCells = [&](size_t l) {
    SplitCells(lines[l], cells);
    while (!cells.empty() && cells.back().empty()) cells.pop_back();
  };
  std::vector<size_t> row_lines;  // each row's index in `lines`
  size_t widest = 0;
  for (size_t l = 5; l < lines.size(); ++l) {
    RowCells(l);
    if (cells.empty()) continue;
    widest = std::max(widest, cells.size());
    row_lines.push_back(l);
  }
  const size_t num_rows = row_lines.size();
  const size_t data_markers = widest > 2 ? (widest - 2 + 2) / 3 : 0;
  // One very wide row among narrow ones would make every row that wide: bound the samples by
  // the text that could hold them.
  if (num_rows * std::max(labels.size(), data_markers) * 3 > 16 * text.size() + 4096) {
    throw fail(6, "rows of wildly unequal width: " + std::to_string(num_rows) + " rows, the widest " +
                      std::to_string(widest) + " cells");
  }
  if (data_markers > labels.size()) {
    file.warnings.push_back("rows hold " + std::to_string(data_markers) + " markers, the header " +
                            std::to_string(labels.size()) + ": the rest are named POINT<n>");
    labels.resize(data_markers);
  }
  for (size_t k = 0; k < labels.size(); ++k) {
    if (labels[k].empty()) labels[k] = "POINT" + std::to_string(k + 1);
  }
  rec.labels = labels;
  rec.dims = 3;

  // Data rows: after the coordinate line (line 5) and any blank lines.
  std::vector<double> samples;
  const size_t num_points = labels.size();
  samples.reserve(num_rows * num_points * 3);
  for (size_t r = 0; r < num_rows; ++r) {
    RowCells(row_lines[r]);
    const size_t line_number = row_lines[r] + 1;
    const auto frame_number = Number(cells[0]);
    if (!frame_number || std::abs(*frame_number) > 1e9) {
      throw fail(line_number, "the frame number '" + std::string(cells[0]) + "' is not a number of a frame");
    }
    if (r == 0) rec.first_frame = static_cast<int>(*frame_number);
    for (size_t k = 0; k < num_points; ++k) {
      double xyz[3];
      bool present = true;
      for (int axis = 0; axis < 3; ++axis) {
        const size_t c = 2 + 3 * k + axis;
        const std::optional<double> v = c < cells.size() ? Number(cells[c]) : std::nullopt;
        if (c < cells.size() && !cells[c].empty() && !v) {
          throw fail(line_number, "cell " + std::to_string(c + 1) + " ('" + std::string(cells[c]) + "') is not a number");
        }
        present &= v.has_value() && std::isfinite(*v);
        xyz[axis] = v.value_or(0.0);
      }
      for (int axis = 0; axis < 3; ++axis) {
        samples.push_back(present ? xyz[axis] : std::numeric_limits<double>::quiet_NaN());
      }
    }
  }
  const size_t frames = num_rows;
  const auto declared_frames = header_number("NumFrames");
  // Fewer rows than the header declares: the file was cut short (a copy or a write that did not
  // finish), and a recording read from what is left would pass for a shorter one.
  // (A count past any file's, like the fuzzer's 1e300, is a damaged header instead: it warns.)
  if (declared_frames && *declared_frames > static_cast<double>(frames) && *declared_frames < 1e9) {
    throw fail(row_lines.empty() ? 6 : row_lines.back() + 2,
               "the file ends after " + std::to_string(frames) + " of the " +
                   std::to_string(static_cast<long long>(*declared_frames)) +
                   " frames NumFrames declares: it is truncated");
  }
  if (declared_frames && *declared_frames != static_cast<double>(frames)) {
    file.warnings.push_back("NumFrames says " + std::to_string(*declared_frames) +
                            ", the file holds " + std::to_string(frames) + " rows");
  }
  rec.AssignDoubles(std::move(samples));
  NormaliseToMillimetres(rec);
  return file;
}

void WriteTrc(std::ostream& out, const MarkerRecording& rec, const std::string& name) {
  if (rec.dims != 3) throw std::invalid_argument("a TRC holds 3-D markers, not " + std::to_string(rec.dims) + "-D");
  const size_t frames = rec.NumFrames();
  out << "PathFileType\t4\t(X/Y/Z)\t" << name << "\n"
      << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out << std::setprecision(10) << rec.rate << '\t' << rec.rate << '\t' << frames << '\t'
      << rec.NumPoints() << '\t' << rec.units << '\t' << rec.rate << '\t' << rec.first_frame << '\t' << frames << "\n";
  out << "Frame#\tTime";
  for (const std::string& label : rec.labels) out << '\t' << label << "\t\t";
  out << "\n\t";
  for (size_t k = 1; k <= rec.NumPoints(); ++k) out << "\tX" << k << "\tY" << k << "\tZ" << k;
  out << "\n\n";
  // Each row formatted into one buffer by std::to_chars, which writes what printf's "%.5f" does
  // (a stream's fixed precision 5 is that too) at several times a stream's speed. The buffer
  // holds the longest: the largest double's 309 digits, its sign, the point and 5 decimals.
  std::string row;
  const auto Append = [&row](auto value, auto... format) {
    char text[320];
    const auto [end, error] = std::to_chars(text, text + sizeof text, value, format...);
    if (error != std::errc()) throw std::logic_error("a TRC value did not fit its buffer");
    row.append(text, end);
  };
  for (size_t t = 0; t < frames; ++t) {
    row.clear();
    Append(rec.first_frame + static_cast<long long>(t));
    row += '\t';
    Append(rec.rate > 0 ? static_cast<double>(t) / rec.rate : 0.0, std::chars_format::fixed, 5);
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      for (int axis = 0; axis < 3; ++axis) {
        row += '\t';
        if (rec.Present(t, p)) Append(rec.At(t, p, axis), std::chars_format::fixed, 5);
      }
    }
    row += '\n';
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
}

TrcFile ReadTrc(const std::string& path) {
  const FileBytes file(path);
  return ParseTrc(file.text(), path);
}

}  // namespace mocap
