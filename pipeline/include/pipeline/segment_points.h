// From a recording and its segments to the per-segment point tracks libtopo fits poses to.
#pragma once

#include <utility>
#include <vector>

#include "libtopo/rigid_fit.h"
#include "libtopo/spm_fit.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"

namespace pipeline {

// Each segment's markers seen in the plane of coordinates axes.first and axes.second.
std::vector<topo::SegmentPoints2d> SegmentPointsInPlane(const mocap::MarkerRecording& recording,
                                                        const mocap::ResolvedSegments& segments,
                                                        std::pair<int, int> axes);

// Each segment's markers in 3-D. Requires a 3-D recording.
std::vector<topo::SegmentPoints3d> SegmentMarkers(const mocap::MarkerRecording& recording,
                                                  const mocap::ResolvedSegments& segments);

}  // namespace pipeline
