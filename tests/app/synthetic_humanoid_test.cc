// The made-up humanoid that `synth humanoid` and the demo put markers on.
#include "synthetic_humanoid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

}  // namespace
}  // namespace app
