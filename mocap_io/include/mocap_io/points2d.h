// The points2d format: labelled 2-D point tracks grouped into segments, as CSV.
//
//   # mocaptopo points2d 1
//   # rate 30
//   # units px
//   frame,segment,point,x,y
//   0,S1,p1,321.52,240.17
//   ...
//
// One row a sample; `frame` counts from 0. A sample that is absent, or whose x and y cells are
// empty, is missing. Points belong to the segment named in their rows and keep the order of
// their first appearance. Lines starting with '#' are comments, except the three header lines
// above, of which only the first is required. Any CSV tool reads it.
#pragma once

#include <ostream>
#include <string>

#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"

namespace mocap {

struct Points2d {
  MarkerRecording recording;  // dims == 2; labels are "segment/point"
  SegmentMap segments;
};

// Throws IoError naming the file, the line and the fault.
Points2d ReadPoints2d(const std::string& path);

// Requires recording.dims == 2 and every label in exactly one segment of `segments`.
void WritePoints2d(std::ostream& out, const Points2d& points);

}  // namespace mocap
