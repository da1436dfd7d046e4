#include "mocap_io/segment_map.h"

#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "mocap_io/io_error.h"

namespace mocap {
namespace {

std::string BareName(const std::string& label) {
  const size_t colon = label.rfind(':');
  return colon == std::string::npos ? label : label.substr(colon + 1);
}

// Left and right versions of one side's segments: "L" marker prefixes on _L segments.
void AddSides(SegmentMap& map, const std::vector<std::pair<std::string, std::vector<std::string>>>& sided) {
  for (const char side : {'L', 'R'}) {
    for (const auto& [segment, markers] : sided) {
      SegmentMap::Segment s{segment + "_" + side, {}};
      for (const auto& m : markers) s.labels.push_back(side + m);
      map.segments.push_back(std::move(s));
    }
  }
}

}  // namespace

SegmentMap ReadSegmentMap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "", "cannot open the file");
  nlohmann::ordered_json json;
  try {
    json = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw IoError(path, "byte " + std::to_string(e.byte), "not valid JSON");
  }
  if (!json.is_object() || !json.contains("segments") || !json["segments"].is_object()) {
    throw IoError(path, "", R"(expected {"segments": {"SEGMENT": ["LABEL", ...], ...}})");
  }
  SegmentMap map;
  for (const auto& [name, labels] : json["segments"].items()) {
    if (!labels.is_array()) throw IoError(path, "segment " + name, "its labels must be a list");
    SegmentMap::Segment s{name, {}};
    for (const auto& label : labels) {
      if (!label.is_string()) throw IoError(path, "segment " + name, "a label is not a string");
      s.labels.push_back(label);
    }
    map.segments.push_back(std::move(s));
  }
  if (map.segments.empty()) throw IoError(path, "", "no segments");
  return map;
}

void WriteSegmentMap(std::ostream& out, const SegmentMap& map) {
  nlohmann::ordered_json segments = nlohmann::ordered_json::object();
  for (const auto& s : map.segments) segments[s.name] = s.labels;
  out << nlohmann::ordered_json{{"segments", segments}}.dump(2) << "\n";
}

std::vector<std::string> SegmentMapPresetNames() { return {"cmu41", "plugin-gait"}; }

SegmentMap SegmentMapPreset(const std::string& name) {
  SegmentMap map;
  if (name == "cmu41") {
    // Markers on joints (shoulder, elbow, wrist, knee, ankle) serve both segments they join.
    map.segments = {{"Head", {"LFHD", "RFHD", "LBHD", "RBHD"}},
                    {"Thorax", {"C7", "T10", "CLAV", "STRN", "RBAC"}},
                    {"Pelvis", {"LFWT", "RFWT", "LBWT", "RBWT"}}};
    AddSides(map, {{"UpperArm", {"SHO", "UPA", "ELB"}},
                   {"Forearm", {"ELB", "FRM", "WRA", "WRB"}},
                   {"Hand", {"WRA", "WRB", "FIN"}},
                   {"Thigh", {"THI", "KNE"}},
                   {"Shank", {"KNE", "SHN", "ANK"}},
                   {"Foot", {"ANK", "HEE", "TOE", "MT5"}}});
  } else if (name == "plugin-gait") {
    map.segments = {{"Head", {"LFHD", "RFHD", "LBHD", "RBHD"}},
                    {"Thorax", {"C7", "T10", "CLAV", "STRN", "RBAK"}},
                    {"Pelvis", {"LASI", "RASI", "LPSI", "RPSI", "SACR"}}};
    AddSides(map, {{"UpperArm", {"SHO", "UPA", "ELB"}},
                   {"Forearm", {"ELB", "FRM", "WRA", "WRB"}},
                   {"Hand", {"WRA", "WRB", "FIN"}},
                   {"Thigh", {"THI", "KNE"}},
                   {"Shank", {"KNE", "TIB", "ANK"}},
                   {"Foot", {"ANK", "HEE", "TOE"}}});
  } else {
    throw std::invalid_argument("unknown marker set '" + name + "' (known: cmu41, plugin-gait)");
  }
  // The order the brief lists them: trunk, then arms, then legs.
  const std::vector<std::string> order{"Head",       "Thorax",    "Pelvis",     "UpperArm_L",
                                       "Forearm_L",  "Hand_L",    "UpperArm_R", "Forearm_R",
                                       "Hand_R",     "Thigh_L",   "Shank_L",    "Foot_L",
                                       "Thigh_R",    "Shank_R",   "Foot_R"};
  SegmentMap ordered;
  for (const std::string& segment : order) {
    for (const auto& s : map.segments) {
      if (s.name == segment) ordered.segments.push_back(s);
    }
  }
  return ordered;
}

ResolvedSegments ResolveSegments(const SegmentMap& map, const MarkerRecording& recording,
                                 size_t min_points) {
  std::map<std::string, size_t> exact, bare;
  for (size_t p = 0; p < recording.labels.size(); ++p) {
    exact.emplace(recording.labels[p], p);
    bare.emplace(BareName(recording.labels[p]), p);
  }
  ResolvedSegments resolved;
  std::set<size_t> used;
  for (const auto& segment : map.segments) {
    ResolvedSegments::Segment s{segment.name, {}, {}};
    for (const auto& label : segment.labels) {
      const auto found = exact.find(label);
      const auto found_bare = bare.find(BareName(label));
      if (found == exact.end() && found_bare == bare.end()) continue;
      const size_t point = found != exact.end() ? found->second : found_bare->second;
      s.points.push_back(point);
      s.labels.push_back(label);
      used.insert(point);
    }
    if (s.points.size() >= min_points) {
      resolved.segments.push_back(std::move(s));
    } else {
      resolved.dropped.push_back(segment.name);
    }
  }
  for (size_t p = 0; p < recording.labels.size(); ++p) {
    if (!used.count(p)) resolved.unknown.push_back(recording.labels[p]);
  }
  return resolved;
}

}  // namespace mocap
