// Which labelled markers lie on which rigid segment.
#pragma once

#include <string>
#include <vector>

namespace mocap {

struct SegmentMap {
  struct Segment {
    std::string name;
    std::vector<std::string> labels;
  };
  std::vector<Segment> segments;  // in the order the source gave them
};

}  // namespace mocap
