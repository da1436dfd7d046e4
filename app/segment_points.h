// From a recording and its segment map to the per-segment point tracks libtopo fits poses to.
#pragma once

#include <vector>

#include "libtopo/spm_fit.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"

namespace app {

// Requires a 2-D recording. Labels of the map that the recording lacks are skipped with a
// warning; a segment left with fewer than 2 labels is dropped with a warning.
std::vector<topo::SegmentPoints2d> SegmentPoints(const mocap::MarkerRecording& recording,
                                                 const mocap::SegmentMap& map);

}  // namespace app
