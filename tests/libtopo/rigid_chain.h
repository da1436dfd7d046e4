// A 3-D chain of rigid segments jointed by ball joints, turning at random: known motion for the
// joint-centre and 3-D MI tests; and random rigid poses.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "libtopo/rigid_fit.h"

namespace topo_test {

// A rotation uniform over SO(3) (a normalised Gaussian quaternion) and a translation of about
// 500 length units along each axis.
inline Eigen::Isometry3d RandomPose(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 500.0;
  return pose;
}

// Segment s hangs from segment s-1 at a ball joint `length` along its parent's x axis; segment 0
// moves freely. Joint angles are smooth random walks; poses get `noise` radians / length units of
// Gaussian jitter.
inline std::vector<topo::RigidTrack> RigidChain(int segments, int frames, std::uint64_t seed,
                                                double noise = 0.0, double length = 300.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<topo::RigidTrack> tracks(segments);
  std::vector<Eigen::Vector3d> angle(segments, Eigen::Vector3d::Zero());
  for (int s = 0; s < segments; ++s) tracks[s].name = "S" + std::to_string(s);
  Eigen::Vector3d root_place = Eigen::Vector3d::Zero();
  for (int t = 0; t < frames; ++t) {
    Eigen::Isometry3d parent = Eigen::Isometry3d::Identity();
    root_place += Eigen::Vector3d(g(rng), g(rng), g(rng)) * 5.0;
    for (int s = 0; s < segments; ++s) {
      angle[s] += Eigen::Vector3d(g(rng), g(rng), g(rng)) * 0.05;
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.linear() = Eigen::AngleAxisd(angle[s].norm(), angle[s].norm() > 0 ? angle[s].normalized()
                                                                              : Eigen::Vector3d::UnitX())
                           .toRotationMatrix();
      local.translation() = s == 0 ? root_place : Eigen::Vector3d(length, 0, 0);
      const Eigen::Isometry3d pose = parent * local;
      Eigen::Isometry3d seen = pose;
      if (noise > 0) {
        const Eigen::Vector3d w(g(rng), g(rng), g(rng));
        seen.linear() = pose.linear() * Eigen::AngleAxisd(noise * w.norm(), w.normalized()).toRotationMatrix();
        seen.translation() += Eigen::Vector3d(g(rng), g(rng), g(rng)) * noise * length;
      }
      tracks[s].poses.push_back(seen);
      parent = pose;
    }
  }
  for (auto& track : tracks) {
    track.model_points = {Eigen::Vector3d::Zero(), Eigen::Vector3d(length, 0, 0), Eigen::Vector3d(0, 50, 0),
                          Eigen::Vector3d(0, 0, 50)};
  }
  return tracks;
}

}  // namespace topo_test
