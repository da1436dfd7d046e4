// The made-up humanoid that `synth humanoid` and the demo put markers on.
#include "synthetic_humanoid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "libtopo/joint_centre.h"
#include "libtopo/known_motion.h"
#include "pipeline/marker_topology.h"
#include "mocap_io/segment_map.h"
#include "pipeline/rigid_bodies.h"
#include "virtual_markers.h"

namespace app {
namespace {

TEST(SyntheticHumanoid, HasTheMarkerSetsSegmentsAndIsDeterministic) {
  const mocap::Skeleton clip = SyntheticHumanoid(7);
  std::set<std::string> names, expected;
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    names.insert(clip.joints[j].name);
    EXPECT_LT(clip.joints[j].parent, static_cast<int>(j)) << clip.joints[j].name;
  }
  for (const auto& s : mocap::SegmentMapPreset("cmu41").segments) expected.insert(s.name);
  EXPECT_EQ(names, expected);
  EXPECT_EQ(clip.num_frames, 600u);
  ASSERT_EQ(clip.motion.size(), clip.num_frames * clip.NumChannels());
  EXPECT_EQ(SyntheticHumanoid(7).motion, clip.motion);
  EXPECT_NE(SyntheticHumanoid(8).motion, clip.motion);
}

// In its exact motion every joint is a joint (a point fixed in both segments to within a micrometre)
// and turns, and no other pair of segments is one: the clip's motion tells its own tree.
TEST(SyntheticHumanoid, ItsMotionTellsItsTree) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const mocap::Skeleton clip = SyntheticHumanoid(seed);
    const topo::PreparedBodies bodies = topo::PrepareKnownMotion(pipeline::KnownBodies(clip));
    const auto& tracks = bodies.tracks;
    ASSERT_EQ(tracks.size(), 15u);
    double least_false = INFINITY;
    for (size_t a = 0; a < tracks.size(); ++a) {
      for (size_t b = a + 1; b < tracks.size(); ++b) {
        const auto joint = topo::FitJointCentre(tracks[a], tracks[b]);
        ASSERT_TRUE(joint);
        if (bodies.file_parent[b] == static_cast<int>(a) || bodies.file_parent[a] == static_cast<int>(b)) {
          EXPECT_LT(joint->rms, 1e-3) << tracks[a].name << "-" << tracks[b].name;
          EXPECT_GT(joint->rotation_rms, 0.1) << tracks[a].name << "-" << tracks[b].name;
        } else {
          least_false = std::min(least_false, joint->rms);
        }
      }
    }
    EXPECT_GT(least_false, 10.0) << "seed " << seed;  // mm; measured 19-21 on these seeds
  }
}

// Markers on it (4 a segment, 3 % missing) give its tree: the rate over placements and noise.
TEST(SyntheticHumanoid, MarkersGiveItsTree) {
  for (const double noise : {1.0, 3.0}) {
    int exact = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      HumanoidOptions half;  // 5 s: as telling as the default 10 s, at half the cost
      half.frames = 300;
      const mocap::Skeleton clip = SyntheticHumanoid(seed, half);
      VirtualMarkerOptions options;
      options.noise_mm = noise;
      const VirtualMarkerSet set = MakeVirtualMarkers(clip, options, seed);
      const pipeline::MarkerTopology recovered = pipeline::RecoverMarkerTopology(set.recording, mocap::ResolveSegments(set.map, set.recording));
      std::set<std::set<std::string>> found;
      const topo::Topology& t = recovered.topology;
      for (const auto& e : t.edges) found.insert({t.segments[e.parent], t.segments[e.child]});
      exact += found == set.truth;
    }
    // Measured (20 seeds, 300 or 600 frames): 20 exact at 1 mm, 19 at 3 mm.
    EXPECT_GE(exact, noise < 2 ? 9 : 8) << noise << " mm";
  }
}

// A capture's spikes: samples a kilometre off (a few a recording, some in frames where their
// segment has only three markers, where no pose can tell the spike from the others). The tree
// is what the clean markers give; before the poses' noise left such samples out, one spike put
// its segment 13 m from its joints and into a rigid group with a leg.
TEST(SyntheticHumanoid, MarkersGiveItsTreeThroughSpikes) {
  int exact = 0, exact_clean = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    HumanoidOptions half;
    half.frames = 300;
    const mocap::Skeleton clip = SyntheticHumanoid(seed, half);
    VirtualMarkerSet set = MakeVirtualMarkers(clip, {}, seed);
    const auto TreeIsExact = [&](const mocap::MarkerRecording& recording) {
      const pipeline::MarkerTopology recovered =
          pipeline::RecoverMarkerTopology(recording, mocap::ResolveSegments(set.map, recording));
      std::set<std::set<std::string>> found;
      const topo::Topology& t = recovered.topology;
      for (const auto& e : t.edges) found.insert({t.segments[e.parent], t.segments[e.child]});
      return found == set.truth;
    };
    exact_clean += TreeIsExact(set.recording);
    mocap::MarkerRecording spiked = set.recording;
    std::mt19937_64 rng(seed);
    const auto index = [&](const std::string& label) {
      return static_cast<size_t>(std::find(spiked.labels.begin(), spiked.labels.end(), label) - spiked.labels.begin());
    };
    for (int spike = 0; spike < 6; ++spike) {
      const auto& segment = set.map.segments[rng() % set.map.segments.size()];
      const size_t frame = rng() % spiked.NumFrames();
      const size_t hit = index(segment.labels[0]), gone = index(segment.labels[1]);
      if (!spiked.Present(frame, hit)) continue;
      spiked.Set(frame, hit, static_cast<int>(rng() % 3), spiked.At(frame, hit, 0) + 1e6);
      if (spike % 2 == 1) {  // the segment keeps three markers there
        for (int axis = 0; axis < 3; ++axis) spiked.Set(frame, gone, axis, std::numeric_limits<double>::quiet_NaN());
      }
    }
    exact += TreeIsExact(spiked);
  }
  EXPECT_GE(exact_clean, 9);
  EXPECT_EQ(exact, exact_clean);
}

}  // namespace
}  // namespace app
