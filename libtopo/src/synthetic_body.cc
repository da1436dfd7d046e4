#include "libtopo/synthetic_body.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace topo {
namespace {

using Rng = std::mt19937_64;

double Uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution(lo, hi)(rng); }

// A segment 40-120 px long with 3-6 feature points along it, joined to `parent`
// at `along` of the parent's length and `aside` of it to one side.
BodySegment MakeSegment(Rng& rng, const std::string& name, int parent, JointType joint,
                        const ArticulatedBody& body, double along, double rest_angle,
                        double aside = 0.0) {
  BodySegment s;
  s.name = name;
  s.parent = parent;
  s.joint = joint;
  s.length = Uniform(rng, 40.0, 120.0);
  if (parent >= 0) s.attachment = Eigen::Vector2d(along, aside) * body.segments[parent].length;
  s.rest_angle = rest_angle;
  const int num_points = std::uniform_int_distribution(3, 6)(rng);
  // Stratified along the segment, so that the points span it rather than bunch by chance.
  for (int k = 0; k < num_points; ++k) {
    const double along_segment = 0.1 + 0.9 * (k + Uniform(rng, 0.2, 0.8)) / num_points;
    s.points.emplace_back(along_segment * s.length, Uniform(rng, -0.15, 0.15) * s.length);
  }
  return s;
}

// A sum of three sinusoids of random frequency (0.5-2.5 cycles a recording) and phase, each of
// amplitude in [lo, hi]: smooth, and over a recording it sweeps its range in both directions.
struct Trajectory {
  double amplitude[3], frequency[3], phase[3];

  Trajectory(Rng& rng, double lo, double hi) {
    for (int m = 0; m < 3; ++m) {
      amplitude[m] = Uniform(rng, lo, hi);
      frequency[m] = Uniform(rng, 0.5, 2.5);
      phase[m] = Uniform(rng, 0.0, 2.0 * std::numbers::pi);
    }
  }

  double operator()(double s) const {  // s in [0, 1) over the recording
    double q = 0.0;
    for (int m = 0; m < 3; ++m) {
      q += amplitude[m] * std::sin(2.0 * std::numbers::pi * frequency[m] * s + phase[m]);
    }
    return q;
  }
};

}  // namespace

ArticulatedBody Chain3Body(std::uint64_t seed) {
  Rng rng(seed);
  ArticulatedBody body;
  body.segments.push_back(MakeSegment(rng, "S1", -1, JointType::kRotational, body, 0.0, 0.0));
  body.segments.push_back(MakeSegment(rng, "S2", 0, JointType::kRotational, body, 1.0,
                                      Uniform(rng, -0.5, 0.5)));
  body.segments.push_back(MakeSegment(rng, "S3", 1, JointType::kPrismatic, body, 1.0, 0.0));
  return body;
}

ArticulatedBody Torso5Body(std::uint64_t seed) {
  Rng rng(seed);
  const double half_pi = std::numbers::pi / 2.0;
  ArticulatedBody body;
  // The torso points up the image (-y); head on top, arms from the shoulders hanging down.
  body.segments.push_back(MakeSegment(rng, "S1", -1, JointType::kRotational, body, 0.0, 0.0));
  body.segments.push_back(MakeSegment(rng, "S2", 0, JointType::kRotational, body, 1.0, 0.0));
  body.segments.push_back(MakeSegment(rng, "S3", 0, JointType::kRotational, body, 0.85,
                                      0.8 * std::numbers::pi, 0.3));
  body.segments.push_back(MakeSegment(rng, "S4", 2, JointType::kRotational, body, 1.0, 0.0));
  body.segments.push_back(MakeSegment(rng, "S5", 0, JointType::kRotational, body, 0.85,
                                      -0.8 * std::numbers::pi, -0.3));
  body.segments[1].rest_angle = Uniform(rng, -0.2, 0.2);
  body.segments[0].rest_angle = -half_pi;
  return body;
}

ArticulatedBody RandomBody(int num_segments, std::uint64_t seed) {
  Rng rng(seed);
  ArticulatedBody body;
  body.segments.push_back(MakeSegment(rng, "S1", -1, JointType::kRotational, body, 0.0, 0.0));
  for (int s = 1; s < num_segments; ++s) {
    const int parent = std::uniform_int_distribution(0, s - 1)(rng);
    const JointType joint =
        Uniform(rng, 0.0, 1.0) < 0.2 ? JointType::kPrismatic : JointType::kRotational;
    // Joints on one segment keep a fifth of its length apart (and from its own joint at the
    // origin): two segments hinged at one point rotate about that point against each other
    // too, and no method can then tell which of the three is the hub.
    const double parent_length = body.segments[parent].length;
    Eigen::Vector2d place;
    for (int attempt = 0; attempt < 100; ++attempt) {
      place = {Uniform(rng, 0.3, 1.0), Uniform(rng, -0.3, 0.3)};
      bool apart = place.norm() >= 0.2;
      for (const BodySegment& other : body.segments) {
        if (other.parent == parent) apart &= (other.attachment / parent_length - place).norm() >= 0.2;
      }
      if (apart) break;
    }
    body.segments.push_back(MakeSegment(rng, "S" + std::to_string(s + 1), parent, joint, body,
                                        place.x(),
                                        Uniform(rng, -std::numbers::pi, std::numbers::pi),
                                        place.y()));
  }
  return body;
}

SyntheticRecording Simulate(const ArticulatedBody& body, const SyntheticOptions& options,
                            std::uint64_t seed) {
  Rng rng(seed);
  const size_t n = body.segments.size();
  // The root wanders about the image centre; each joint follows its own trajectory.
  const Trajectory root_x(rng, 10.0, 30.0), root_y(rng, 10.0, 25.0), root_angle(rng, 0.1, 0.3);
  std::vector<Trajectory> joint;
  for (const BodySegment& s : body.segments) {
    if (s.joint == JointType::kRotational) {
      joint.emplace_back(rng, 0.15, 0.45);
    } else {
      joint.emplace_back(rng, 0.05 * s.length, 0.12 * s.length);
    }
  }

  SyntheticRecording rec;
  rec.body = body;
  rec.true_poses.assign(n, std::vector<Spm>(options.frames));
  rec.points.resize(n);
  std::normal_distribution<double> noise(0.0, options.noise_sigma);
  for (size_t s = 0; s < n; ++s) {
    rec.points[s].name = body.segments[s].name;
    rec.points[s].frames.resize(options.frames);
  }
  for (int t = 0; t < options.frames; ++t) {
    const double time = static_cast<double>(t) / options.frames;
    for (size_t s = 0; s < n; ++s) {
      const BodySegment& seg = body.segments[s];
      Spm pose;
      if (seg.parent < 0) {
        pose = Spm::FromRotationScaleTranslation(seg.rest_angle + root_angle(time), 1.0,
                                                 {320.0 + root_x(time), 240.0 + root_y(time)});
      } else {
        // Parent pose, then the joint: a rotation about the attachment, or a slide along the
        // child's own axis (its rest length offset keeps it clear of the parent).
        const Spm& parent = rec.true_poses[seg.parent][t];
        const double q = joint[s](time);
        const bool rotational = seg.joint == JointType::kRotational;
        const Spm joint_frame = Spm::FromRotationScaleTranslation(
            seg.rest_angle + (rotational ? q : 0.0), 1.0, seg.attachment);
        const Spm slide = Spm::FromRotationScaleTranslation(
            0.0, 1.0, {rotational ? 0.0 : 0.3 * seg.length + q, 0.0});
        pose = parent * joint_frame * slide;
      }
      rec.true_poses[s][t] = pose;
      auto& observed = rec.points[s].frames[t];
      for (const Eigen::Vector2d& p : seg.points) {
        observed.emplace_back(pose * p + Eigen::Vector2d(noise(rng), noise(rng)));
      }
    }
  }
  return rec;
}

SyntheticRecording SimulatePreset(const SyntheticPreset& preset, std::uint64_t seed) {
  if (preset.frames < 0 || preset.frames > 1000000) {
    throw std::invalid_argument("frames must be from 1 to 1000000");
  }
  ArticulatedBody body;
  int default_frames = 0;
  if (preset.name == "chain3") {
    body = Chain3Body(seed);
    default_frames = 100;
  } else if (preset.name == "torso5") {
    body = Torso5Body(seed);
    default_frames = 150;
  } else if (preset.name == "random") {
    if (preset.num_segments < 2 || preset.num_segments > 200) {
      throw std::invalid_argument("a random body has from 2 to 200 segments");
    }
    body = RandomBody(preset.num_segments, seed);
    default_frames = 300;
  } else {
    throw std::invalid_argument("unknown preset '" + preset.name +
                                "' (known: chain3, torso5, random)");
  }
  const SyntheticOptions options{preset.frames > 0 ? preset.frames : default_frames,
                                 preset.noise_sigma};
  // The motion draws from its own stream, so that a body and its motion vary independently.
  return Simulate(body, options, seed ^ 0x9e3779b97f4a7c15ULL);
}

}  // namespace topo
