// The skeleton's motion fitted to the markers (FitSkeletonMotion).
#include "libtopo/skeleton_motion.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "libtopo/recovered_skeleton.h"
#include "rigid_chain.h"

namespace {

struct ChainMarkers {
  std::vector<topo::RigidTrack> tracks;          // fitted from the markers
  std::vector<topo::SegmentPoints3d> markers;    // 1 mm noise
};

// A chain of 5 ball-jointed segments, each seen by its 4 points with 1 mm of noise.
ChainMarkers NoisyChain(std::uint64_t seed) {
  const auto truth = topo_test::RigidChain(5, 120, seed);
  std::mt19937_64 rng(seed + 1000);
  std::normal_distribution<double> g(0.0, 1.0);
  ChainMarkers chain;
  for (const auto& track : truth) {
    topo::SegmentPoints3d& segment = chain.markers.emplace_back();
    segment.name = track.name;
    for (const auto& pose : track.poses) {
      auto& frame = segment.frames.emplace_back();
      for (const auto& p : track.model_points) frame.emplace_back(*pose * p + Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
    chain.tracks.push_back(topo::FitRigidTrack(segment));
  }
  return chain;
}

double MarkerRms(const topo::RecoveredSkeleton& skeleton, const ChainMarkers& chain) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t s = 0; s < skeleton.names.size(); ++s) {
    const topo::RigidTrack& track = chain.tracks[skeleton.track[s]];
    const auto& frames = chain.markers[skeleton.track[s]].frames;
    for (size_t t = 0; t < frames.size(); ++t) {
      for (size_t k = 0; k < frames[t].size(); ++k) {
        // The pose maps the segment's frame (its markers' model) to the world.
        sum += (skeleton.poses[s][t] * track.model_points[k] - *frames[t][k]).squaredNorm();
        ++n;
      }
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}

// Gauss-Newton from the segments' own fits: its 4 steps reach what 40 do (within 1 %).
TEST(FitSkeletonMotion, ConvergesInItsFewSteps) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const ChainMarkers chain = NoisyChain(seed);
    std::vector<topo::DirectedEdge> edges;
    for (int s = 1; s < 5; ++s) edges.push_back({s - 1, s});
    const topo::RecoveredSkeleton start = topo::BuildSkeleton(chain.tracks, edges, 0);
    topo::RecoveredSkeleton few = start, many = start;
    topo::SkeletonMotionOptions options;
    topo::FitSkeletonMotion(few, chain.tracks, chain.markers, options);
    options.iterations = 40;
    topo::FitSkeletonMotion(many, chain.tracks, chain.markers, options);
    const double converged = MarkerRms(many, chain);
    EXPECT_LT(MarkerRms(few, chain), 1.01 * converged) << seed;
    EXPECT_LT(converged, 1.5) << seed;  // 1 mm a coordinate is 1.7 mm a marker, less what the fit absorbs
  }
}

// The root's markers unseen for the second half of the recording, and its child's but one, while
// the chain walks on: the skeleton still carries the markers below where they were seen (the
// root placed by the first segment posed below it and the child turned to reach it, not held
// where they were last posed).
TEST(FitSkeletonMotion, ARootUnseenForAStretchFollowsTheMarkersBelowIt) {
  constexpr size_t kUnseenFrom = 60;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    ChainMarkers chain = NoisyChain(seed);
    // Walking: the whole chain carried on by 8 length units a frame (1 m/s at 120 Hz in mm).
    for (auto& segment : chain.markers) {
      for (size_t t = 0; t < segment.frames.size(); ++t) {
        for (auto& marker : segment.frames[t]) *marker += Eigen::Vector3d(8.0 * static_cast<double>(t), 0.0, 0.0);
      }
    }
    // The root unseen, and the segment below it seen by one marker alone (not posed).
    for (size_t t = kUnseenFrom; t < chain.markers[0].frames.size(); ++t) {
      for (auto& marker : chain.markers[0].frames[t]) marker.reset();
      for (size_t k = 0; k < chain.markers[1].frames[t].size(); ++k) {
        if (k != 1) chain.markers[1].frames[t][k].reset();
      }
    }
    for (size_t s = 0; s < chain.tracks.size(); ++s) chain.tracks[s] = topo::FitRigidTrack(chain.markers[s]);
    std::vector<topo::DirectedEdge> edges;
    for (int s = 1; s < 5; ++s) edges.push_back({s - 1, s});
    topo::RecoveredSkeleton skeleton = topo::BuildSkeleton(chain.tracks, edges, 0);
    topo::FitSkeletonMotion(skeleton, chain.tracks, chain.markers);
    double sum = 0.0;
    size_t n = 0;
    for (size_t s = 1; s < skeleton.names.size(); ++s) {
      const topo::RigidTrack& track = chain.tracks[skeleton.track[s]];
      const auto& frames = chain.markers[skeleton.track[s]].frames;
      for (size_t t = kUnseenFrom; t < frames.size(); ++t) {
        for (size_t k = 0; k < frames[t].size(); ++k) {
          if (!frames[t][k]) continue;
          sum += (skeleton.poses[s][t] * track.model_points[k] - *frames[t][k]).squaredNorm();
          ++n;
        }
      }
    }
    // Seen in full, 1.5-1.7 (ConvergesInItsFewSteps); held where last posed, 640-1010.
    EXPECT_LT(std::sqrt(sum / static_cast<double>(n)), 15.0) << seed;
  }
}

}  // namespace

