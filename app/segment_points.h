// From a recording and its segment map to the per-segment point tracks libtopo fits poses to.
#pragma once

#include <vector>

#include "libtopo/spm_fit.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"

namespace app {

// Requires a 2-D recording (the first two coordinates are used). A segment with fewer than 2
// of its markers in the recording is dropped with a warning; labels in no segment are counted
// in the log.
std::vector<topo::SegmentPoints2d> SegmentPoints(const mocap::MarkerRecording& recording,
                                                 const mocap::SegmentMap& map);

}  // namespace app
