// A made-up subject's capture session: one marker placement on the synthetic humanoid, several
// trials that each move only some of its joints, as a lab records them. What `synth session`
// writes and `batch` runs on as the embedded default.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"
#include "mocap_io/skeleton.h"
#include "virtual_markers.h"

namespace app {

struct SessionOptions {
  size_t frames = 300;  // each trial's, at 60 Hz
  VirtualMarkerOptions markers;
};

struct SyntheticTrial {
  std::string name;
  mocap::Skeleton clip;          // the humanoid's motion in this trial (millimetres)
  VirtualMarkerSet markers;      // its markers, the session's placement
};

struct SyntheticSession {
  mocap::SegmentMap map;
  std::vector<std::pair<std::string, std::string>> truth;  // (parent, child)
  std::vector<SyntheticTrial> trials;
};

// The trials: "rom" (every joint turns, a short range-of-motion trial), "reach" and "wave" (the
// subject stands: pelvis and legs still, trunk, head and arms moving) and "steps" (the arms hang
// still while the trunk and legs move). Every trial alone leaves some joint unshown but "rom",
// which is short. Deterministic for a seed: one placement, each trial's noise drawn apart.
SyntheticSession MakeSyntheticSession(std::uint64_t seed, const SessionOptions& options = {});

}  // namespace app
