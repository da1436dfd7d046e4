// Which labelled markers lie on which rigid segment.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "mocap_io/marker_recording.h"

namespace mocap {

struct SegmentMap {
  struct Segment {
    std::string name;
    std::vector<std::string> labels;
  };
  std::vector<Segment> segments;  // in the order the source gave them
};

// A JSON segment map: {"segments": {"SEGMENT": ["LABEL", ...], ...}}, segments in file order.
// A marker may be on two segments (a marker set puts some on joints). Throws IoError.
SegmentMap ReadSegmentMap(const std::string& path);
// Writes the map in that form, which ReadSegmentMap reads back the same.
void WriteSegmentMap(std::ostream& out, const SegmentMap& map);

// Built-in marker sets: "cmu41" (the CMU / Vicon 41-marker full body) and "plugin-gait" (Vicon
// Plug-in Gait, full or lower body). Segment names: Head, Thorax, Pelvis, UpperArm_L,
// Forearm_L, Hand_L, UpperArm_R, Forearm_R, Hand_R, Thigh_L, Shank_L, Foot_L, Thigh_R, Shank_R,
// Foot_R. Throws std::invalid_argument for another name.
SegmentMap SegmentMapPreset(const std::string& name);
std::vector<std::string> SegmentMapPresetNames();

// A segment map applied to a recording.
struct ResolvedSegments {
  struct Segment {
    std::string name;
    std::vector<size_t> points;  // indices into the recording's labels
    std::vector<std::string> labels;  // the map's label each point matched, in the same order
  };
  std::vector<Segment> segments;  // those with at least min_points markers present
  std::vector<std::string> dropped;     // segments with too few of their markers in the file
  std::vector<std::string> unknown;     // recording labels that no segment names
};

// Matches map labels to recording labels exactly or, failing that, by the bare name after a
// subject prefix ("Subject:LFHD" matches "LFHD").
ResolvedSegments ResolveSegments(const SegmentMap& map, const MarkerRecording& recording,
                                 size_t min_points = 2);

}  // namespace mocap
