#include "pipeline/segments_from_motion.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mocap_io/recording_file.h"
#include "pipeline/skeleton_solve.h"
#include "pipeline/two_body_test.h"
#include "session_experiment.h"
#include "../shared_data.h"

namespace pipeline {
namespace {

using ::testing::HasSubstr;

// Rigid bodies of `sizes` markers each, jointed in a chain (body b hangs from body b-1 at a joint
// 150 mm along it) and turning about their joints as `turn` says (radians, per body, per frame);
// Gaussian noise on each coordinate, a share of the samples missing. Labels are shuffled, so the
// grouping cannot lean on their order; `truth` gets each label's body.
struct Bodies {
  mocap::MarkerRecording recording;
  std::map<std::string, int> truth;
};

Bodies MakeBodies(const std::vector<int>& sizes, size_t frames, double noise_mm, double missing, std::uint64_t seed,
                  const std::vector<double>& amplitude = {}) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const size_t bodies = sizes.size();
  // Each marker's place in its body's frame: 30-60 mm off the bone, somewhere along it.
  std::vector<std::vector<Eigen::Vector3d>> local(bodies);
  for (size_t b = 0; b < bodies; ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      const double along = 150.0 * uniform(random), angle = 2.0 * M_PI * uniform(random);
      const double off = 30.0 + 30.0 * uniform(random);
      local[b].emplace_back(off * std::cos(angle), along, off * std::sin(angle));
    }
  }
  std::vector<double> phase(bodies * 3), rate(bodies * 3);
  for (size_t i = 0; i < phase.size(); ++i) {
    phase[i] = 2.0 * M_PI * uniform(random);
    rate[i] = 0.02 + 0.05 * uniform(random);
  }
  std::vector<int> order;
  for (size_t b = 0; b < bodies; ++b) {
    for (int k = 0; k < sizes[b]; ++k) order.push_back(static_cast<int>(order.size()));
  }
  std::shuffle(order.begin(), order.end(), random);
  Bodies out;
  mocap::MarkerRecording& rec = out.recording;
  rec.labels.resize(order.size());
  {
    size_t m = 0;
    for (size_t b = 0; b < bodies; ++b) {
      for (int k = 0; k < sizes[b]; ++k, ++m) {
        rec.labels[m] = "M" + std::to_string(order[m] + 1);
        out.truth[rec.labels[m]] = static_cast<int>(b);
      }
    }
  }
  rec.rate = 100.0;
  rec.ResizeMissing(frames);
  for (size_t f = 0; f < frames; ++f) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(100.0 * std::sin(0.01 * static_cast<double>(f)), 0.0, 900.0);
    size_t m = 0;
    for (size_t b = 0; b < bodies; ++b) {
      const double a = amplitude.empty() ? 0.6 : amplitude[b];
      Eigen::Vector3d angles;
      for (int i = 0; i < 3; ++i) angles(i) = a * std::sin(phase[b * 3 + i] + rate[b * 3 + i] * static_cast<double>(f));
      if (b > 0) pose = pose * Eigen::Translation3d(0.0, 150.0, 0.0);
      pose = pose * Eigen::AngleAxisd(angles(0), Eigen::Vector3d::UnitX()) *
             Eigen::AngleAxisd(angles(1), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(angles(2), Eigen::Vector3d::UnitZ());
      for (int k = 0; k < sizes[b]; ++k, ++m) {
        if (uniform(random) < missing) continue;
        const Eigen::Vector3d p = pose * local[b][static_cast<size_t>(k)];
        for (int axis = 0; axis < 3; ++axis) rec.Set(f, m, axis, p(axis) + noise_mm * gauss(random));
      }
    }
  }
  return out;
}

// The found segments as one label per marker (left-out markers each a group of their own), and
// the truth the same way, over every marker.
double Index(const FoundSegments& found, const Bodies& bodies) {
  std::map<std::string, std::string> group;
  for (const auto& s : found.map.segments) {
    for (const auto& label : s.labels) group[label] = s.name;
  }
  std::vector<std::string> a, b;
  for (const auto& [label, body] : bodies.truth) {
    a.push_back(std::to_string(body));
    b.push_back(group.count(label) ? group[label] : "left out " + label);
  }
  return app::AdjustedRandIndex(a, b);
}

TEST(AdjustedRandIndex, IsOneForTheSameGroupingUnderOtherNamesAndLowForAnUnrelatedOne) {
  EXPECT_DOUBLE_EQ(app::AdjustedRandIndex({"a", "a", "b", "b", "c"}, {"x", "x", "y", "y", "z"}), 1.0);
  // Hubert & Arabie's index of these two groupings of 6, worked by hand: pairs together in both 2
  // (a-x, b-z), in the rows 6, in the columns 3, expected 6 * 3 / 15, most (6 + 3) / 2.
  EXPECT_NEAR(app::AdjustedRandIndex({"a", "a", "a", "b", "b", "b"}, {"x", "x", "y", "y", "z", "z"}),
              (2.0 - 1.2) / (4.5 - 1.2), 1e-12);
  EXPECT_LT(app::AdjustedRandIndex({"a", "b", "a", "b", "a", "b"}, {"x", "x", "x", "y", "y", "y"}), 0.1);
}

// Each body's markers as indices into the recording's points (one recording: marker i is point i).
std::vector<std::vector<size_t>> MarkersOfBodies(const Bodies& bodies) {
  std::vector<std::vector<size_t>> of;
  for (size_t p = 0; p < bodies.recording.labels.size(); ++p) {
    const auto b = static_cast<size_t>(bodies.truth.at(bodies.recording.labels[p]));
    if (of.size() <= b) of.resize(b + 1);
    of[b].push_back(p);
  }
  return of;
}

TEST(TestTwoBodies, ItsZIsCalibratedOnOneBodyAndLargeForTwoThatTurn) {
  int false_parts = 0;
  double sum_z = 0.0;
  const int seeds = 40;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const Bodies bodies = MakeBodies({8, 4}, 300, 1.0, 0.02, seed);
    const std::vector<std::vector<size_t>> point_of{[&] {
      std::vector<size_t> identity(bodies.recording.labels.size());
      std::iota(identity.begin(), identity.end(), 0);
      return identity;
    }()};
    const auto of = MarkersOfBodies(bodies);
    const std::vector<size_t> half(of[0].begin(), of[0].begin() + 4), other(of[0].begin() + 4, of[0].end());
    // One rigid body cut in two: z is about standard normal.
    const auto one = TestTwoBodies({&bodies.recording}, point_of, half, other);
    ASSERT_TRUE(one.has_value());
    sum_z += one->z;
    false_parts += one->z > 3.0;
    EXPECT_GT(one->between_dof, 1000.0);
    // Two jointed bodies turning 0.6 rad against each other: far beyond.
    const auto two = TestTwoBodies({&bodies.recording}, point_of, of[0], of[1]);
    ASSERT_TRUE(two.has_value());
    EXPECT_GT(two->z, 20.0) << "seed " << seed;
  }
  // Under one body, P(z > 3) is 0.13 % for a normal z: at most 2 of 40 allows for the F
  // distribution's skew at these degrees of freedom.
  EXPECT_LE(false_parts, 2);
  EXPECT_LT(std::abs(sum_z / seeds), 0.5);
}

// A label swap (a marker of the cut body trading places with one of the other body for 40 of
// 300 frames) is no noise of either model: left out, one body cut in two stays about standard
// normal, and two that turn stay far beyond. Kept in, the swap's residuals made z strongly
// negative, so that the command line warned that two clearly parted segments were barely parted.
TEST(TestTwoBodies, ALabelSwapChangesNeitherVerdict) {
  int false_parts = 0, far_below = 0;
  const int seeds = 20;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    Bodies bodies = MakeBodies({8, 4}, 300, 1.0, 0.02, seed);
    const auto of = MarkersOfBodies(bodies);
    mocap::MarkerRecording& rec = bodies.recording;
    for (size_t f = 100; f < 140; ++f) {
      for (int axis = 0; axis < 3; ++axis) {
        const double x = rec.At(f, of[0][0], axis);
        rec.Set(f, of[0][0], axis, rec.At(f, of[1][0], axis));
        rec.Set(f, of[1][0], axis, x);
      }
    }
    std::vector<size_t> identity(rec.labels.size());
    std::iota(identity.begin(), identity.end(), 0);
    const std::vector<size_t> half(of[0].begin(), of[0].begin() + 4), other(of[0].begin() + 4, of[0].end());
    const auto one = TestTwoBodies({&rec}, {identity}, half, other);
    ASSERT_TRUE(one.has_value());
    false_parts += one->z > 3.0;
    far_below += one->z < -3.0;
    const auto two = TestTwoBodies({&rec}, {identity}, of[0], of[1]);
    ASSERT_TRUE(two.has_value());
    EXPECT_GT(two->z, 20.0) << "seed " << seed;
  }
  EXPECT_LE(false_parts, 1);
  EXPECT_LE(far_below, 1);
}

// Each recording's point of each marker, whatever its order; the first point of a repeated label;
// none where a recording lacks the label.
TEST(TestTwoBodies, PointsOfMarkersFindEachLabelInEachRecording) {
  mocap::MarkerRecording first, second;
  first.labels = {"A", "B", "C", "B"};
  second.labels = {"C", "A", "X"};
  constexpr size_t kNone = std::numeric_limits<size_t>::max();
  const auto point_of = PointsOfMarkers({&first, &second}, {"A", "B", "C"});
  ASSERT_EQ(point_of.size(), 2u);
  EXPECT_EQ(point_of[0], (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(point_of[1], (std::vector<size_t>{1, kNone, 0}));
}

TEST(TestTwoBodies, NeedsThreeMarkersOnEachSide) {
  const Bodies bodies = MakeBodies({4, 4}, 200, 1.0, 0.0, 3);
  std::vector<size_t> identity(bodies.recording.labels.size());
  std::iota(identity.begin(), identity.end(), 0);
  const auto of = MarkersOfBodies(bodies);
  EXPECT_FALSE(TestTwoBodies({&bodies.recording}, {identity}, {of[0][0], of[0][1]}, of[1]).has_value());
  EXPECT_FALSE(TestTwoBodies({&bodies.recording}, {identity}, of[0], {of[1][0], of[1][1]}).has_value());
  const auto test = TestTwoBodies({&bodies.recording}, {identity}, of[0], {of[1][0], of[1][1], of[1][2]});
  ASSERT_TRUE(test.has_value());
  EXPECT_EQ(test->frames, 200u);
}

TEST(FindSegments, GroupsJointedRigidBodiesWithGapsOverManySeeds) {
  int exact = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Bodies bodies = MakeBodies({5, 4, 4, 3, 4}, 1500, 1.0, 0.05, seed);
    const FoundSegments found = FindSegments({&bodies.recording});
    exact += Index(found, bodies) == 1.0;
    ASSERT_FALSE(found.map.segments.empty());
    // Named by size: the 5-marker body is S1, and sizes fall.
    EXPECT_EQ(found.map.segments.front().name, "S1");
    for (size_t s = 1; s < found.map.segments.size(); ++s) {
      EXPECT_GE(found.map.segments[s - 1].labels.size(), found.map.segments[s].labels.size());
    }
  }
  EXPECT_GE(exact, 19) << "of 20 seeds";
}

// Of 10 seeds of jointed bodies with gaps, how many give the same segments as their clean
// markers once `glitch` has been done to the recording (with a random source of the seed).
int SeedsGivingTheCleanSegments(const std::function<void(Bodies&, std::mt19937_64&)>& glitch) {
  int same = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Bodies bodies = MakeBodies({5, 4, 4, 3, 4}, 800, 1.0, 0.05, seed);
    const double clean = Index(FindSegments({&bodies.recording}), bodies);
    std::mt19937_64 random(seed);
    glitch(bodies, random);
    same += Index(FindSegments({&bodies.recording}), bodies) == clean;
  }
  return same;
}

// A capture's spikes, samples a kilometre off in one frame (some beside a gap): the segments
// found are the clean markers' (each spike made its marker's spreads 40 m and left it out of its
// segment: 0 of 10 seeds the same; 4 when only spikes between two seen samples were found).
TEST(FindSegments, SpikesLeaveTheSegmentsAsTheCleanMarkersGiveThem) {
  const int same = SeedsGivingTheCleanSegments([](Bodies& bodies, std::mt19937_64& random) {
    mocap::MarkerRecording& rec = bodies.recording;
    for (int spike = 0; spike < 6;) {
      const size_t f = random() % rec.NumFrames(), p = random() % rec.NumPoints();
      if (!rec.Present(f, p) || f == 0 || f + 1 == rec.NumFrames()) continue;
      const int axis = static_cast<int>(random() % 3);
      rec.Set(f, p, axis, rec.At(f, p, axis) + 1e6);
      ++spike;
    }
  });
  EXPECT_EQ(same, 10) << "of 10 seeds";
}

// Label swaps, the commonest fault of a labelled capture: two markers of two bodies trade labels
// for a stretch of 3 to 80 frames, twice a recording. The segments found are the clean markers'
// (a pair's distance jumps away and back: the frames between are left out of its spread).
// Without that, 0 of 10 seeds the same.
TEST(FindSegments, LabelSwapsLeaveTheSegmentsAsTheCleanMarkersGiveThem) {
  const int same = SeedsGivingTheCleanSegments([](Bodies& bodies, std::mt19937_64& random) {
    mocap::MarkerRecording& rec = bodies.recording;
    for (int swap = 0; swap < 2;) {
      const size_t p = random() % rec.NumPoints(), q = random() % rec.NumPoints();
      if (bodies.truth.at(rec.labels[p]) == bodies.truth.at(rec.labels[q])) continue;
      const size_t length = 3 + random() % 78, begin = random() % (rec.NumFrames() - length);
      for (size_t f = begin; f < begin + length; ++f) {
        for (int axis = 0; axis < 3; ++axis) {  // a missing sample (NaN) trades places too
          const double x = rec.At(f, p, axis);
          rec.Set(f, p, axis, rec.At(f, q, axis));
          rec.Set(f, q, axis, x);
        }
      }
      ++swap;
    }
  });
  EXPECT_GE(same, 9) << "of 10 seeds";
}

TEST(FindSegments, SaysHowClearlyRigidFitsPartTheNearestSegments) {
  const Bodies bodies = MakeBodies({4, 4, 4}, 800, 1.0, 0.02, 11);
  const FoundSegments found = FindSegments({&bodies.recording});
  ASSERT_EQ(found.map.segments.size(), 3u);
  const auto& parting = found.weakest_parting;
  ASSERT_FALSE(std::isnan(parting.z));
  // Bodies turning 0.6 rad against each other are parted far beyond the warning's 20.
  EXPECT_GT(parting.z, 20.0);
  // It is the two-body test of the two segments named.
  std::vector<size_t> identity(bodies.recording.labels.size());
  std::iota(identity.begin(), identity.end(), 0);
  std::map<std::string, std::vector<size_t>> markers;
  for (const auto& segment : found.map.segments) {
    for (const auto& label : segment.labels) {
      const auto at = std::find(bodies.recording.labels.begin(), bodies.recording.labels.end(), label);
      markers[segment.name].push_back(static_cast<size_t>(at - bodies.recording.labels.begin()));
    }
  }
  ASSERT_TRUE(markers.count(parting.a) && markers.count(parting.b) && parting.a != parting.b);
  const auto test = TestTwoBodies({&bodies.recording}, {identity}, markers[parting.a], markers[parting.b]);
  ASSERT_TRUE(test.has_value());
  EXPECT_DOUBLE_EQ(test->z, parting.z);
}

TEST(FindSegments, APairSeenTogetherOnlyInPartUsesTheFramesBothHave) {
  Bodies bodies = MakeBodies({4, 4, 4}, 1200, 0.5, 0.0, 3);
  // Two markers of one body never seen at once: one in the first half, one in the second.
  const std::string& first = bodies.recording.labels[0];
  const std::string* second = nullptr;
  for (const auto& label : bodies.recording.labels) {
    if (&label != &first && bodies.truth[label] == bodies.truth[first]) second = &label;
  }
  ASSERT_NE(second, nullptr);
  const size_t a = 0, b = static_cast<size_t>(second - bodies.recording.labels.data());
  for (size_t f = 0; f < 1200; ++f) {
    for (int axis = 0; axis < 3; ++axis) bodies.recording.Set(f, f < 600 ? b : a, axis, NAN);
  }
  const FoundSegments found = FindSegments({&bodies.recording});
  EXPECT_EQ(Index(found, bodies), 1.0);
}

TEST(FindSegments, LeavesOutAMarkerThatKeepsItsDistanceToNoneAndGroupsTooSmall) {
  Bodies bodies = MakeBodies({4, 4, 4, 2}, 1000, 0.5, 0.0, 5);
  // A marker that wanders on its own.
  const size_t loose = bodies.recording.labels.size();
  mocap::MarkerRecording& rec = bodies.recording;
  mocap::MarkerRecording grown = rec;
  grown.labels.push_back("LOOSE");
  grown.ResizeMissing(rec.NumFrames());
  for (size_t f = 0; f < rec.NumFrames(); ++f) {
    for (size_t p = 0; p < loose; ++p) {
      for (int axis = 0; axis < 3; ++axis) grown.Set(f, p, axis, rec.At(f, p, axis));
    }
    const double t = 0.013 * static_cast<double>(f);
    grown.Set(f, loose, 0, 400.0 * std::sin(t));
    grown.Set(f, loose, 1, 300.0 * std::cos(1.7 * t));
    grown.Set(f, loose, 2, 700.0 + 200.0 * std::sin(2.3 * t));
  }
  const FoundSegments found = FindSegments({&grown});
  EXPECT_EQ(found.map.segments.size(), 3u);
  std::map<std::string, std::string> reasons;
  for (const auto& m : found.left_out) reasons[m.label] = m.reason;
  ASSERT_EQ(reasons.size(), 3u);  // the loose marker and the 2-marker body's two
  EXPECT_THAT(reasons["LOOSE"], HasSubstr("keeps its distance to no other marker"));
  for (const auto& [label, body] : bodies.truth) {
    if (body == 3) {
      EXPECT_THAT(reasons[label], HasSubstr("fewer than 3"));
    }
  }
}

TEST(FindSegments, NothingMovingIsAnErrorThatSaysSo) {
  // Every body still: one rigid group of all the markers.
  const Bodies bodies = MakeBodies({4, 4, 4}, 600, 0.5, 0.0, 7, {0.0, 0.0, 0.0});
  try {
    FindSegments({&bodies.recording});
    FAIL() << "no error";
  } catch (const SolveError& e) {
    EXPECT_EQ(e.kind(), SolveError::Kind::kTooLittleMotion);
    EXPECT_THAT(e.what(), HasSubstr("no two segments move against each other"));
  }
  // Bodies that move, but only one with 3 markers: the error names the groups too small to pose.
  const Bodies small = MakeBodies({4, 2, 2}, 600, 0.5, 0.0, 7);
  try {
    FindSegments({&small.recording});
    FAIL() << "no error";
  } catch (const SolveError& e) {
    EXPECT_EQ(e.kind(), SolveError::Kind::kTooLittleMotion);
    EXPECT_THAT(e.what(), HasSubstr("make 1 rigid group of 3 or more markers"));
    EXPECT_THAT(e.what(), HasSubstr("the other markers are in groups of fewer than 3"));
    for (const auto& [label, body] : small.truth) {
      if (body > 0) {
        EXPECT_THAT(e.what(), HasSubstr(label));
      }
    }
  }
  mocap::MarkerRecording flat = bodies.recording;
  flat.dims = 2;
  flat.ResizeMissing(bodies.recording.NumFrames());
  try {
    FindSegments({&flat});
    FAIL() << "no error";
  } catch (const SolveError& e) {
    EXPECT_EQ(e.kind(), SolveError::Kind::kBadInput);
  }
}

TEST(FindSegments, ASessionPartsSegmentsThatOneOfItsTrialsHoldsLocked) {
  int alone_merged = 0, session_exact = 0;
  for (std::uint64_t seed = 11; seed <= 20; ++seed) {
    // Trial 1: the second body held still against the first; trial 2: every joint moving.
    const Bodies locked = MakeBodies({4, 4, 4}, 800, 0.5, 0.02, seed, {0.6, 0.0, 0.6});
    Bodies moving = MakeBodies({4, 4, 4}, 800, 0.5, 0.02, seed);
    const FoundSegments alone = FindSegments({&locked.recording});
    alone_merged += alone.map.segments.size() == 2;
    session_exact += Index(FindSegments({&locked.recording, &moving.recording}), moving) == 1.0;
  }
  EXPECT_EQ(alone_merged, 10);
  EXPECT_EQ(session_exact, 10);
}

TEST(FindSegments, AGivenCountSplitsIntoThatMany) {
  const Bodies bodies = MakeBodies({4, 4, 4, 4}, 800, 0.5, 0.0, 9);
  SegmentFindingOptions options;
  options.segments_count = 3;
  EXPECT_EQ(FindSegments({&bodies.recording}, options).map.segments.size(), 3u);
  options.segments_count = 1;
  EXPECT_THROW(FindSegments({&bodies.recording}, options), SolveError);
}

// The CMU trial's markers with their labels ignored, against the cmu41 marker set's segments
// (the markers on one segment only: the set puts its joint markers on two).
TEST(FindSegmentsOnSharedData, Cmu0101AgainstTheCmu41Segments) {
  REQUIRE_SHARED_DATA(shared);
  const mocap::LoadedRecording loaded = mocap::LoadRecording((shared / "samples/cmu/01_01.c3d").string());
  const mocap::ResolvedSegments truth = mocap::ResolveSegments(mocap::SegmentMapPreset("cmu41"), loaded.recording);
  std::map<size_t, std::vector<std::string>> owners;
  for (const auto& s : truth.segments) {
    for (size_t p : s.points) owners[p].push_back(s.name);
  }
  const auto index = [&](const FoundSegments& found) {
    std::map<std::string, std::string> group;
    for (const auto& s : found.map.segments) {
      for (const auto& label : s.labels) group[label] = s.name;
    }
    std::vector<std::string> a, b;
    for (const auto& [point, names] : owners) {
      if (names.size() != 1) continue;
      const std::string& label = loaded.recording.labels[point];
      a.push_back(names.front());
      b.push_back(group.count(label) ? group[label] : "left out " + label);
    }
    return app::AdjustedRandIndex(a, b);
  };
  SegmentFindingOptions slack;
  slack.rigidity = 2.0;
  const FoundSegments tight = FindSegments({&loaded.recording}), loose = FindSegments({&loaded.recording}, slack);
  for (const auto* found : {&tight, &loose}) {
    std::cout << "01_01.c3d at rigidity " << found->rigidity << ": " << found->map.segments.size() << " segments, "
              << found->left_out.size() << " markers left out; adjusted Rand index against cmu41's one-segment "
              << "markers " << index(*found) << "\n";
  }
  // Skin markers slide: the default threshold, chosen on virtual markers, leaves many out, and the
  // log says to raise it; at 2 most are placed. Measured (docs/method.md): 6 segments, 21 markers
  // left out, index 0.65; and 10 segments, 4 left out, 0.77.
  EXPECT_GT(tight.left_out.size(), 3 * loose.left_out.size());
  EXPECT_GE(loose.map.segments.size(), 8u);
  EXPECT_GE(index(loose), 0.7);
}

}  // namespace
}  // namespace pipeline
