#include "synthetic_humanoid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace app {
namespace {

// One joint: where it sits on its parent, and its motion on the Z, Y and X axes (degrees).
struct JointSpec {
  const char* name;
  const char* parent;  // "" for the root
  Eigen::Vector3d offset;
  std::array<double, 3> rest;       // Z, Y, X
  std::array<double, 3> amplitude;  // Z, Y, X
};

// The left side's limbs; the right side mirrors them in X (offsets and the Z and Y angles).
const std::vector<JointSpec>& LeftSideAndTrunk() {
  static const std::vector<JointSpec> kSpecs = {
      {"Pelvis", "", {0, 950, 0}, {0, 0, 0}, {6, 40, 8}},
      {"Thorax", "Pelvis", {0, 100, 0}, {0, 0, 5}, {10, 20, 15}},
      {"Head", "Thorax", {0, 420, 0}, {0, 0, 0}, {15, 35, 20}},
      // Arms hang along -Y: Z abducts, Y turns about the bone, X swings them fore and aft.
      {"UpperArm", "Thorax", {170, 360, 0}, {20, 0, 0}, {30, 30, 45}},
      {"Forearm", "UpperArm", {0, -290, 0}, {0, 0, -60}, {8, 30, 45}},
      {"Hand", "Forearm", {0, -260, 0}, {0, 0, 0}, {20, 10, 35}},
      {"Thigh", "Pelvis", {95, -70, 0}, {5, 0, -10}, {10, 15, 35}},
      {"Shank", "Thigh", {0, -430, 0}, {0, 0, 35}, {4, 8, 30}},
      {"Foot", "Shank", {0, -420, 0}, {0, 0, 0}, {10, 10, 20}},
  };
  return kSpecs;
}

bool IsLimb(const std::string& name) { return name != "Pelvis" && name != "Thorax" && name != "Head"; }

}  // namespace

mocap::Skeleton SyntheticHumanoid(std::uint64_t seed, const HumanoidOptions& options) {
  using mocap::Channel;
  // Each joint's spec and the side it is on: +1 left (or the trunk), -1 right.
  std::vector<std::pair<JointSpec, double>> specs;
  for (const JointSpec& s : LeftSideAndTrunk()) {
    if (!IsLimb(s.name)) specs.emplace_back(s, 1.0);
  }
  for (const double side : {1.0, -1.0}) {
    for (const JointSpec& s : LeftSideAndTrunk()) {
      if (IsLimb(s.name)) specs.emplace_back(s, side);
    }
  }
  const auto sided = [](const std::string& name, double side) {
    return IsLimb(name) ? name + (side > 0 ? "_L" : "_R") : name;
  };

  mocap::Skeleton clip;
  clip.frame_time = 1.0 / options.rate;
  clip.num_frames = options.frames;
  for (const auto& [spec, side] : specs) {
    mocap::SkeletonJoint joint;
    joint.name = sided(spec.name, side);
    joint.offset = spec.offset;
    joint.offset.x() *= side;
    if (*spec.parent) {
      joint.parent = clip.Find(sided(spec.parent, side));
    } else {
      joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    }
    joint.channels.insert(joint.channels.end(), {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation});
    const std::string bare = spec.name;
    if (bare == "Head") joint.end_site = Eigen::Vector3d(0, 220, 20);
    if (bare == "Hand") joint.end_site = Eigen::Vector3d(0, -180, 0);
    if (bare == "Foot") joint.end_site = Eigen::Vector3d(0, -70, 150);
    clip.joints.push_back(std::move(joint));
  }

  // Every channel: rest + amplitude (0.6 sin(2 pi f1 t + p1) + 0.4 sin(2 pi f2 t + p2)).
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> frequency(0.2, 1.2), phase(0.0, 2.0 * M_PI);
  struct Wave {
    double rest, amplitude, f1, p1, f2, p2;
    double At(double t) const {
      return rest + amplitude * (0.6 * std::sin(2 * M_PI * f1 * t + p1) + 0.4 * std::sin(2 * M_PI * f2 * t + p2));
    }
  };
  const auto wave = [&](double rest, double amplitude) {
    Wave w{rest, amplitude, 0, 0, 0, 0};
    w.f1 = frequency(rng);
    w.p1 = phase(rng);
    w.f2 = frequency(rng);
    w.p2 = phase(rng);
    return w;
  };
  const auto still = [&](const std::string& bare) {
    return std::find(options.still.begin(), options.still.end(), bare) != options.still.end();
  };
  std::vector<Wave> waves;
  // The pelvis wanders up to 400 mm over the floor and bobs 30 mm. Every wave is drawn, still or
  // not, so that the moving joints' motion is the same whichever are held.
  const double roams = still("Pelvis") ? 0.0 : 1.0;
  waves.push_back(wave(0.0, 400.0 * roams));
  waves.push_back(wave(950.0, 30.0 * roams));
  waves.push_back(wave(0.0, 400.0 * roams));
  for (const auto& [spec, side] : specs) {
    // Mirroring in X flips the sense of the Z and Y turns.
    const std::array<double, 3> sense{side, side, 1.0};
    const double moves = still(spec.name) ? 0.0 : 1.0;
    for (int axis = 0; axis < 3; ++axis) {
      waves.push_back(wave(sense[axis] * spec.rest[axis], moves * spec.amplitude[axis]));
    }
  }
  clip.motion.resize(clip.num_frames * clip.NumChannels());
  for (size_t t = 0; t < clip.num_frames; ++t) {
    for (size_t c = 0; c < waves.size(); ++c) {
      clip.motion[t * waves.size() + c] = waves[c].At(static_cast<double>(t) * clip.frame_time);
    }
  }
  return clip;
}

}  // namespace app
