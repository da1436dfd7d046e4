#include "mocap_io/points2d.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string_view>

#include "mocap_io/io_error.h"

namespace mocap {
namespace {

constexpr std::string_view kMagic = "# mocaptopo points2d 1";
constexpr std::string_view kColumns = "frame,segment,point,x,y";

std::vector<std::string_view> SplitCsv(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool ParseDouble(std::string_view text, double& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

struct Sample {
  long frame;
  size_t point;
  double x, y;
};

}  // namespace

Points2d ReadPoints2d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "", "cannot open the file");
  Points2d result;
  result.recording.dims = 2;
  result.recording.units = "px";

  std::map<std::string, size_t, std::less<>> point_index;  // "segment/point" -> index
  std::map<std::string, size_t, std::less<>> segment_index;
  std::vector<Sample> samples;
  long max_frame = -1;
  std::string line;
  size_t line_number = 0;
  bool seen_columns = false;
  const auto fail = [&](const std::string& reason) -> IoError {
    return IoError(path, "line " + std::to_string(line_number), reason);
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line != kMagic) throw fail("not a points2d file: the first line must be '" +
                                     std::string(kMagic) + "'");
      continue;
    }
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::istringstream header(line.substr(1));
      std::string key;
      header >> key;
      if (key == "rate" && !(header >> result.recording.rate && result.recording.rate > 0)) {
        throw fail("the rate must be a positive number");
      }
      if (key == "units" && !(header >> result.recording.units)) throw fail("units missing");
      continue;
    }
    if (!seen_columns) {
      if (line != kColumns) throw fail("expected the column line '" + std::string(kColumns) + "'");
      seen_columns = true;
      continue;
    }
    const std::vector<std::string_view> cells = SplitCsv(line);
    if (cells.size() != 5) {
      throw fail("expected 5 cells (frame,segment,point,x,y), found " +
                 std::to_string(cells.size()));
    }
    double frame_value = 0.0;
    if (!ParseDouble(cells[0], frame_value) || frame_value < 0 || frame_value > 1e8 ||
        frame_value != std::floor(frame_value)) {
      throw fail("the frame '" + std::string(cells[0]) + "' is not a whole number from 0");
    }
    if (cells[1].empty() || cells[2].empty()) throw fail("segment and point names are required");
    const std::string segment(cells[1]);
    const std::string label = segment + "/" + std::string(cells[2]);
    auto [it, added] = point_index.try_emplace(label, point_index.size());
    if (added) {
      result.recording.labels.push_back(label);
      auto [seg, new_segment] = segment_index.try_emplace(segment, result.segments.segments.size());
      if (new_segment) result.segments.segments.push_back({segment, {}});
      result.segments.segments[seg->second].labels.push_back(label);
    }
    if (cells[3].empty() && cells[4].empty()) continue;  // a missing sample
    Sample s{static_cast<long>(frame_value), it->second, 0.0, 0.0};
    if (!ParseDouble(cells[3], s.x) || !ParseDouble(cells[4], s.y)) {
      throw fail("x and y must both be numbers, or both empty for a missing sample");
    }
    max_frame = std::max(max_frame, s.frame);
    samples.push_back(s);
  }
  if (line_number == 0) throw IoError(path, "", "the file is empty");
  if (!seen_columns) throw IoError(path, "", "no column line '" + std::string(kColumns) + "'");
  result.recording.ResizeMissing(static_cast<size_t>(max_frame + 1));
  for (const Sample& s : samples) {
    result.recording.Set(s.frame, s.point, 0, s.x);
    result.recording.Set(s.frame, s.point, 1, s.y);
  }
  return result;
}

void WritePoints2d(std::ostream& out, const Points2d& points) {
  const MarkerRecording& rec = points.recording;
  out << kMagic << "\n";
  if (rec.rate > 0) out << "# rate " << rec.rate << "\n";
  out << "# units " << rec.units << "\n" << kColumns << "\n";
  std::map<std::string, std::string, std::less<>> segment_of;
  for (const auto& segment : points.segments.segments) {
    for (const auto& label : segment.labels) segment_of[label] = segment.name;
  }
  out << std::setprecision(10);
  for (size_t t = 0; t < rec.NumFrames(); ++t) {
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      if (!rec.Present(t, p)) continue;
      const std::string& label = rec.labels[p];
      const std::string& segment = segment_of.at(label);
      // Labels are "segment/point"; the point's own name is what follows the segment.
      const std::string point = label.substr(std::min(label.size(), segment.size() + 1));
      out << t << ',' << segment << ',' << point << ',' << rec.At(t, p, 0) << ','
          << rec.At(t, p, 1) << '\n';
    }
  }
}

}  // namespace mocap
