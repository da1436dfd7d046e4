// A made-up humanoid clip: what `synth humanoid` puts virtual markers on, so that the main job
// has an embedded default that needs no recording.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocap_io/skeleton.h"

namespace app {

struct HumanoidOptions {
  size_t frames = 600;
  double rate = 60.0;  // frames a second
  // Joints held at their rest angles, by bare name ("Pelvis", "Thorax", "Head", "UpperArm",
  // "Forearm", "Hand", "Thigh", "Shank", "Foot": both sides); a still Pelvis also stays in place.
  std::vector<std::string> still;
};

// The 15 segments of the built-in marker sets (Pelvis, Thorax, Head, UpperArm/Forearm/Hand and
// Thigh/Shank/Foot on each side), adult proportions in millimetres, Y up, facing +Z, the subject's
// left on +X. Every joint turns on all three of its BVH axes (Z, Y, X) along a sum of two sines of
// random frequency (0.2-1.2 Hz) and phase about a rest angle, within amplitudes near each
// joint's usual range; the pelvis wanders over the floor and turns. Deterministic for a seed.
mocap::Skeleton SyntheticHumanoid(std::uint64_t seed, const HumanoidOptions& options = {});

}  // namespace app
