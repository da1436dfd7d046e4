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
    topo::SegmentPoints3d& segment = chain.markers.emplace_back(track.name, track.model_points.size());
    for (const auto& pose : track.poses) {
      const auto frame = segment.AddFrame();
      for (size_t k = 0; k < frame.size(); ++k) frame[k] = *pose * track.model_points[k] + Eigen::Vector3d(g(rng), g(rng), g(rng));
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
    const topo::SegmentPoints3d& markers = chain.markers[skeleton.track[s]];
    for (size_t t = 0; t < markers.NumFrames(); ++t) {
      for (size_t k = 0; k < markers.NumMarkers(); ++k) {
        // The pose maps the segment's frame (its markers' model) to the world.
        sum += (skeleton.poses[s][t] * track.model_points[k] - *markers.Frame(t)[k]).squaredNorm();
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
      for (size_t t = 0; t < segment.NumFrames(); ++t) {
        for (auto& marker : segment.Frame(t)) *marker += Eigen::Vector3d(8.0 * static_cast<double>(t), 0.0, 0.0);
      }
    }
    // The root unseen, and the segment below it seen by one marker alone (not posed).
    for (size_t t = kUnseenFrom; t < chain.markers[0].NumFrames(); ++t) {
      for (auto& marker : chain.markers[0].Frame(t)) marker.reset();
      for (size_t k = 0; k < chain.markers[1].NumMarkers(); ++k) {
        if (k != 1) chain.markers[1].Frame(t)[k].reset();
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
      const topo::SegmentPoints3d& markers = chain.markers[skeleton.track[s]];
      for (size_t t = kUnseenFrom; t < markers.NumFrames(); ++t) {
        for (size_t k = 0; k < markers.NumMarkers(); ++k) {
          const auto& seen = markers.Frame(t)[k];
          if (!seen) continue;
          sum += (skeleton.poses[s][t] * track.model_points[k] - *seen).squaredNorm();
          ++n;
        }
      }
    }
    // Seen in full, 1.5-1.7 (ConvergesInItsFewSteps); held where last posed, 640-1010.
    EXPECT_LT(std::sqrt(sum / static_cast<double>(n)), 15.0) << seed;
  }
}

// Frame t's cost as the fit sums it: Huber's (scale 10) over every segment's markers.
double FrameCost(const topo::RecoveredSkeleton& skeleton, const ChainMarkers& chain, size_t t) {
  constexpr double kHuber = 10.0;
  const std::vector<Eigen::Vector3d> joints = topo::JointPositions(skeleton, t);
  double cost = 0.0;
  for (size_t s = 0; s < skeleton.names.size(); ++s) {
    const topo::RigidTrack& track = chain.tracks[skeleton.track[s]];
    Eigen::Isometry3d placed = skeleton.poses[s][t];
    placed.translation() = joints[s] - placed.linear() * skeleton.origin[s];
    for (size_t k = 0; k < chain.markers[skeleton.track[s]].NumMarkers(); ++k) {
      const double r = (placed * track.model_points[k] - *chain.markers[skeleton.track[s]].Frame(t)[k]).norm();
      cost += r <= kHuber ? 0.5 * r * r : kHuber * (r - 0.5 * kHuber);
    }
  }
  return cost;
}

// Bones that do not fit the markers (each offset 10 mm off, as a misplaced joint's are), so that
// many markers lie in Huber's linear part, and in every tenth frame the middle segment's own pose
// turned 2.5 rad about a random axis (a start far off). Each frame ends costing no more than it
// started. Whole Gauss-Newton steps ended 2 of the 4 800 frames costlier; on 01_01.c3d they
// raised the cost in a third of the frames.
TEST(FitSkeletonMotion, NoFrameEndsCostlierThanItStarts) {
  int frames_worse = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const ChainMarkers chain = NoisyChain(seed);
    std::vector<topo::DirectedEdge> edges;
    for (int s = 1; s < 5; ++s) edges.push_back({s - 1, s});
    topo::RecoveredSkeleton skeleton = topo::BuildSkeleton(chain.tracks, edges, 0);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    for (size_t i = 1; i < skeleton.names.size(); ++i) {
      skeleton.offset[i] += 10.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    }
    const size_t middle = 2, frames = skeleton.poses[middle].size();
    for (size_t t = 0; t < frames; t += 10) {
      const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      skeleton.poses[middle][t].linear() = Eigen::AngleAxisd(2.5, axis).toRotationMatrix() * skeleton.poses[middle][t].linear();
    }
    std::vector<double> start(frames);
    for (size_t t = 0; t < frames; ++t) start[t] = FrameCost(skeleton, chain, t);
    topo::FitSkeletonMotion(skeleton, chain.tracks, chain.markers);
    for (size_t t = 0; t < frames; ++t) {
      ++total;
      frames_worse += FrameCost(skeleton, chain, t) > start[t] * (1.0 + 1e-6);
    }
  }
  EXPECT_EQ(frames_worse, 0) << "of " << total << " frames";
}

}  // namespace
