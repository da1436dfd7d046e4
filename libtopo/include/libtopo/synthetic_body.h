// Synthetic articulated 2-D bodies like those of Taycher et al. 2002, Section 6: trees of rigid
// segments joined by rotational and prismatic joints, moving along random trajectories, seen as
// noisy feature points in a 640 x 480 image.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "libtopo/spm.h"
#include "libtopo/spm_fit.h"

namespace topo {

enum class JointType { kRotational, kPrismatic };

struct BodySegment {
  std::string name;
  int parent = -1;  // -1 for the root
  JointType joint = JointType::kRotational;
  double length = 0.0;                                   // pixels, along the segment's x axis
  Eigen::Vector2d attachment = Eigen::Vector2d::Zero();  // the joint, in the parent's frame
  double rest_angle = 0.0;                               // against the parent, radians
  std::vector<Eigen::Vector2d> points;                   // feature points, in its own frame
};

struct ArticulatedBody {
  std::vector<BodySegment> segments;  // parents before children
};

struct SyntheticRecording {
  ArticulatedBody body;
  std::vector<std::vector<Spm>> true_poses;  // [segment][frame]
  std::vector<SegmentPoints2d> points;       // the noisy feature points, [segment]
};

struct SyntheticOptions {
  int frames = 100;
  double noise_sigma = 1.0;  // pixels, Gaussian, on each coordinate
};

// `chain3`: S1-S2 rotational, S2-S3 prismatic (the paper's Figure 6.1).
ArticulatedBody Chain3Body(std::uint64_t seed);
// `torso5`: a humanoid torso S1 with head S2, upper arms S3 and S5 and a forearm S4 on S3.
ArticulatedBody Torso5Body(std::uint64_t seed);
// `random`: a random tree of num_segments segments, each joint rotational or (one in five)
// prismatic.
ArticulatedBody RandomBody(int num_segments, std::uint64_t seed);

// Moves the body along random smooth trajectories that sweep each joint through its range and
// samples its feature points with noise. Deterministic for a given seed.
SyntheticRecording Simulate(const ArticulatedBody& body, const SyntheticOptions& options,
                            std::uint64_t seed);

// The presets of `mocaptopo synth`: "chain3" (100 frames), "torso5" (150 frames), and "random"
// (num_segments segments, 300 frames unless frames says otherwise). frames = 0 takes the
// preset's own count. Throws std::invalid_argument for an unknown name or a size out of range.
struct SyntheticPreset {
  std::string name;
  int num_segments = 10;
  int frames = 0;
  double noise_sigma = 1.0;
};
SyntheticRecording SimulatePreset(const SyntheticPreset& preset, std::uint64_t seed);

}  // namespace topo
