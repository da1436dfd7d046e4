// The session solve (pipeline::SolveSkeleton with several trials) on the synthetic session: one
// marker placement, trials that each leave some joint still.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "mocap_io/bvh.h"
#include "pipeline/skeleton_solve.h"
#include "session_experiment.h"
#include "synthetic_session.h"

namespace app {
namespace {

std::vector<pipeline::Trial> Trials(const SyntheticSession& session) {
  std::vector<pipeline::Trial> trials;
  for (const auto& t : session.trials) trials.push_back({t.name, t.markers.recording, {}});
  return trials;
}

const NamedEdgeSet& Truth(const SyntheticSession& session) { return session.trials.front().markers.truth; }

// Seeds 1-10: the standing trials alone join the legs wrongly (their feet and thighs do not move
// against each other) and the arms-hanging one the arms; the session, pooling them, is exact.
// The tree alone: no bootstrap for the flags.
pipeline::SkeletonSolveOptions TreeOnly() {
  pipeline::SkeletonSolveOptions options;
  options.bootstrap.replicas = 0;
  return options;
}

TEST(SessionSolve, TheSessionFindsTheTreeItsTrialsMissAlone) {
  int session_exact = 0, standing_missed = 0, standing_total = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    const std::vector<pipeline::Trial> trials = Trials(session);
    const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, session.map, TreeOnly());
    session_exact += ScoreTree(solution.topology, Truth(session)).Exact();
    for (const auto& trial : trials) {
      if (trial.name != "reach" && trial.name != "wave") continue;
      const auto alone = pipeline::SolveSkeleton({trial}, session.map, TreeOnly());
      standing_missed += !ScoreTree(alone.topology, Truth(session)).Exact();
      ++standing_total;
    }
  }
  EXPECT_EQ(session_exact, 10);
  EXPECT_GE(standing_missed, standing_total * 8 / 10) << "of " << standing_total;
}

// Every trial's BVH has the session's hierarchy, the trial's own frames, and forward kinematics
// that put each joint where the session's skeleton does (within 1 mm in every frame).
TEST(SessionSolve, EachTrialsBvhIsTheSessionsSkeletonWithItsMotion) {
  const SyntheticSession session = MakeSyntheticSession(3);
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(Trials(session), session.map);
  ASSERT_EQ(solution.UsedTrials(), session.trials.size());
  std::vector<Eigen::Vector3d> first_offsets;
  for (size_t k = 0; k < session.trials.size(); ++k) {
    std::ostringstream text;
    mocap::WriteBvh(text, solution.TrialBvh(k));
    const mocap::Skeleton bvh = mocap::ParseBvh(text.str(), session.trials[k].name + ".bvh");
    ASSERT_EQ(bvh.num_frames, session.trials[k].markers.recording.NumFrames());
    const topo::RecoveredSkeleton& skeleton = solution.skeleton;
    ASSERT_EQ(bvh.joints.size(), skeleton.names.size());
    // The writer puts the joints depth first: match them by name.
    std::vector<size_t> in_skeleton(bvh.joints.size());
    for (size_t j = 0; j < bvh.joints.size(); ++j) {
      in_skeleton[j] = static_cast<size_t>(std::find(skeleton.names.begin(), skeleton.names.end(), bvh.joints[j].name) -
                                           skeleton.names.begin());
      ASSERT_LT(in_skeleton[j], skeleton.names.size()) << bvh.joints[j].name;
      const int parent = skeleton.parent[in_skeleton[j]];
      EXPECT_EQ(bvh.joints[j].parent < 0 ? "" : bvh.joints[bvh.joints[j].parent].name,
                parent < 0 ? "" : skeleton.names[parent]);
      if (k == 0) {
        first_offsets.push_back(bvh.joints[j].offset);
      } else {
        EXPECT_LT((bvh.joints[j].offset - first_offsets[j]).norm(), 1e-9) << "bones are shared";
      }
    }
    double worst = 0.0;
    for (size_t t = 0; t < bvh.num_frames; ++t) {
      const std::vector<Eigen::Isometry3d> global = mocap::GlobalPoses(bvh, t);
      const std::vector<Eigen::Vector3d> chain = topo::JointPositions(skeleton, solution.trials[k].begin + t);
      for (size_t j = 0; j < global.size(); ++j) {
        worst = std::max(worst, (global[j].translation() - chain[in_skeleton[j]]).norm());
      }
    }
    EXPECT_LT(worst, 1.0) << session.trials[k].name;
  }
}

// The trials' files may list their markers in any order: a marker is matched by its label.
TEST(SessionSolve, MarkersAreMatchedByLabelNotColumn) {
  const SyntheticSession session = MakeSyntheticSession(2);
  std::vector<pipeline::Trial> trials = Trials(session);
  const pipeline::SkeletonSolution before = pipeline::SolveSkeleton(trials, session.map);
  // Reverse the columns of one trial.
  mocap::MarkerRecording& rec = trials[1].recording;
  mocap::MarkerRecording reversed = rec;
  std::reverse(reversed.labels.begin(), reversed.labels.end());
  const size_t n = rec.NumPoints();
  for (size_t t = 0; t < rec.NumFrames(); ++t) {
    for (size_t p = 0; p < n; ++p) {
      for (int a = 0; a < 3; ++a) reversed.Set(t, n - 1 - p, a, rec.At(t, p, a));
    }
  }
  rec = std::move(reversed);
  const pipeline::SkeletonSolution after = pipeline::SolveSkeleton(trials, session.map);
  ASSERT_EQ(after.topology.edges.size(), before.topology.edges.size());
  for (size_t e = 0; e < after.topology.edges.size(); ++e) {
    EXPECT_EQ(after.topology.edges[e].parent, before.topology.edges[e].parent);
    EXPECT_EQ(after.topology.edges[e].child, before.topology.edges[e].child);
    EXPECT_NEAR(after.topology.edges[e].weight, before.topology.edges[e].weight, 1e-9);
  }
}

// A static trial shows no joint: it is left out, saying why, and the session is solved from the
// others; a session of static trials alone is too little motion.
TEST(SessionSolve, AStaticTrialIsLeftOutAndTheRestSolved) {
  const SyntheticSession session = MakeSyntheticSession(4);
  std::vector<pipeline::Trial> trials = Trials(session);
  pipeline::Trial still = trials[0];
  still.name = "still";
  for (size_t t = 1; t < still.recording.NumFrames(); ++t) {
    for (size_t p = 0; p < still.recording.NumPoints(); ++p) {
      for (int a = 0; a < 3; ++a) still.recording.Set(t, p, a, still.recording.At(0, p, a));
    }
  }
  trials.push_back(still);
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, session.map);
  ASSERT_EQ(solution.trials.size(), trials.size());
  EXPECT_NE(solution.trials.back().rejected.find("too little motion"), std::string::npos) << solution.trials.back().rejected;
  EXPECT_EQ(solution.UsedTrials(), trials.size() - 1);
  EXPECT_TRUE(ScoreTree(solution.topology, Truth(session)).Exact());
  size_t used_frames = 0;
  for (const auto& t : session.trials) used_frames += t.markers.recording.NumFrames();
  EXPECT_EQ(solution.tracks.front().poses.size(), used_frames) << "the static trial's frames take no part";
  try {
    pipeline::SolveSkeleton({still, still}, session.map);
    FAIL() << "a session of static trials was solved";
  } catch (const pipeline::SolveError& e) {
    EXPECT_EQ(e.kind(), pipeline::SolveError::Kind::kTooLittleMotion);
  }
}

// A segment whose markers are never seen together in enough frames is left out, saying why, and
// the skeleton is the rest's: it would otherwise join the tree on no evidence. As the root, it is
// an error that says so.
TEST(SessionSolve, ASegmentSeldomPosedIsLeftOutAndTheRestSolved) {
  const SyntheticSession session = MakeSyntheticSession(6);
  std::vector<pipeline::Trial> trials = Trials(session);
  // The first segment of the map never seen; the second seen in 5 frames of the first trial.
  const auto& never = session.map.segments[0];
  const auto& seldom = session.map.segments[1];
  for (pipeline::Trial& trial : trials) {
    mocap::MarkerRecording& rec = trial.recording;
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      const bool on_never = std::count(never.labels.begin(), never.labels.end(), rec.labels[p]) > 0;
      const bool on_seldom = std::count(seldom.labels.begin(), seldom.labels.end(), rec.labels[p]) > 0;
      for (size_t t = 0; t < rec.NumFrames(); ++t) {
        if (on_never || (on_seldom && (&trial != &trials[0] || t >= 5))) {
          for (int a = 0; a < 3; ++a) rec.Set(t, p, a, std::nan(""));
        }
      }
    }
  }
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, session.map, TreeOnly());
  ASSERT_EQ(solution.dropped_segments.size(), 2u);
  EXPECT_EQ(solution.dropped_segments[0].name, never.name);
  EXPECT_NE(solution.dropped_segments[0].reason.find("posed in 0 of"), std::string::npos) << solution.dropped_segments[0].reason;
  EXPECT_EQ(solution.dropped_segments[1].name, seldom.name);
  EXPECT_NE(solution.dropped_segments[1].reason.find("posed in 5 of"), std::string::npos) << solution.dropped_segments[1].reason;
  const auto& names = solution.topology.segments;
  ASSERT_EQ(names.size(), session.map.segments.size() - 2);
  EXPECT_EQ(std::count(names.begin(), names.end(), never.name), 0);
  EXPECT_EQ(std::count(names.begin(), names.end(), seldom.name), 0);
  EXPECT_EQ(solution.topology.edges.size(), names.size() - 1);
  EXPECT_EQ(solution.skeleton.names.size(), names.size());
  pipeline::SkeletonSolveOptions rooted = TreeOnly();
  rooted.root = never.name;
  try {
    pipeline::SolveSkeleton(trials, session.map, rooted);
    FAIL() << "a root never posed was accepted";
  } catch (const pipeline::SolveError& e) {
    EXPECT_EQ(e.kind(), pipeline::SolveError::Kind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("is left out: posed in 0 of"), std::string::npos) << e.what();
  }
}

// A trial of another marker placement filed with a session is said not to belong, and the
// session's own trials never are (seeds 1-10).
TEST(SessionSolve, ATrialOfAnotherPlacementIsSaidNotToBelong) {
  int flagged_own = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(Trials(session), session.map, TreeOnly());
    for (const auto& t : solution.trials) flagged_own += !t.misfit.empty();
  }
  EXPECT_EQ(flagged_own, 0);
  const SyntheticSession session = MakeSyntheticSession(11), other = MakeSyntheticSession(12);
  std::vector<pipeline::Trial> trials = Trials(session);
  pipeline::Trial stranger = Trials(other)[0];
  stranger.name = "stranger";
  trials.push_back(stranger);
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, session.map, TreeOnly());
  ASSERT_EQ(solution.trials.size(), trials.size());
  for (size_t k = 0; k + 1 < trials.size(); ++k) EXPECT_TRUE(solution.trials[k].misfit.empty()) << solution.trials[k].misfit;
  EXPECT_NE(solution.trials.back().misfit.find("same marker placement"), std::string::npos) << solution.trials.back().misfit;
}

// Each trial's fit figures: the rigid fit's residual near the marker noise, and the markers
// within a few centimetres of where the session's skeleton puts them.
TEST(SessionSolve, TrialsReportHowTheSkeletonFitsTheirMarkers) {
  const SyntheticSession session = MakeSyntheticSession(5);
  const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(Trials(session), session.map);
  for (const pipeline::TrialResult& t : solution.trials) {
    ASSERT_EQ(t.fit_rms_mm.size(), solution.tracks.size());
    for (size_t s = 0; s < solution.tracks.size(); ++s) {
      EXPECT_GT(t.fit_rms_mm[s], 0.5) << t.name;  // 1 mm noise on 4 markers, less the pose's share
      EXPECT_LT(t.fit_rms_mm[s], 2.0) << t.name;
      EXPECT_GE(t.marker_rms_mm[s], t.fit_rms_mm[s] * 0.5) << t.name;
      EXPECT_LT(t.marker_rms_mm[s], 30.0) << t.name << " " << solution.tracks[s].name;
      EXPECT_GE(t.marker_max_mm[s], t.marker_rms_mm[s]) << t.name;
    }
  }
}

// A label swap nearer than the segment is large (a thorax marker traded with the head's, 13 cm,
// for 60 frames of one trial): the glitch's samples are left out of the thorax's fit, and the
// trial's figures, which leave out the same samples, stay the clean trial's. Counting them, as
// the figures once did, made the thorax's fit 12.4 mm against a clean 1.2 and its largest
// marker distance 131 mm.
TEST(SessionSolve, ALabelSwapLeavesTheTrialsFiguresAsTheCleanTrialsAre) {
  int as_clean = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    std::vector<pipeline::Trial> trials = Trials(session);
    const pipeline::SkeletonSolution clean = pipeline::SolveSkeleton(trials, session.map, TreeOnly());
    mocap::MarkerRecording& wave = trials[2].recording;
    ASSERT_EQ(trials[2].name, "wave");
    const auto label = [&](const std::string& name) {
      return static_cast<size_t>(std::find(wave.labels.begin(), wave.labels.end(), name) - wave.labels.begin());
    };
    const size_t thorax = label("Thorax_M1"), head = label("Head_M1");
    ASSERT_LT(head, wave.NumPoints());
    for (size_t f = 100; f < 160; ++f) {
      for (int axis = 0; axis < 3; ++axis) {
        const double x = wave.At(f, thorax, axis);
        wave.Set(f, thorax, axis, wave.At(f, head, axis));
        wave.Set(f, head, axis, x);
      }
    }
    const pipeline::SkeletonSolution swapped = pipeline::SolveSkeleton(trials, session.map, TreeOnly());
    bool near = ScoreTree(swapped.topology, Truth(session)).Exact();
    for (size_t s = 0; s < clean.tracks.size(); ++s) {
      const pipeline::TrialResult &a = clean.trials[2], &b = swapped.trials[2];
      near &= std::abs(b.fit_rms_mm[s] - a.fit_rms_mm[s]) < 0.1 * a.fit_rms_mm[s];
      near &= std::abs(b.marker_rms_mm[s] - a.marker_rms_mm[s]) < 0.1 * a.marker_rms_mm[s];
      near &= b.marker_max_mm[s] < 1.5 * a.marker_max_mm[s];
    }
    as_clean += near;
  }
  EXPECT_EQ(as_clean, 4) << "of 4 seeds";
}

// A gap at a trial's start is filled from that trial, never from the one before it.
TEST(SessionSolve, GapsAreFilledWithinTheirTrial) {
  topo::RigidTrack a, b;
  a.name = "A", b.name = "B";
  for (int t = 0; t < 40; ++t) {
    Eigen::Isometry3d pa = Eigen::Isometry3d::Identity(), pb = Eigen::Isometry3d::Identity();
    pa.translation() = Eigen::Vector3d(t, 0, 0);
    pb.linear() = Eigen::AngleAxisd(0.02 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pb.translation() = pa.translation() + Eigen::Vector3d(0, 100, 0) - pb.linear() * Eigen::Vector3d(0, 0, 0);
    a.poses.push_back(pa);
    b.poses.push_back(t == 20 || t == 21 ? std::nullopt : std::optional<Eigen::Isometry3d>(pb));
  }
  const topo::RecoveredSkeleton one = topo::BuildSkeleton({a, b}, {{0, 1}}, 0);
  const topo::RecoveredSkeleton two = topo::BuildSkeleton({a, b}, {{0, 1}}, 0, {}, {0, 20});
  // One trial: frame 20 holds frame 19's pose; two trials (the second from frame 20): frame 22's.
  EXPECT_TRUE(one.poses[1][20].isApprox(*b.poses[19]));
  EXPECT_TRUE(two.poses[1][20].isApprox(*b.poses[22]));
  EXPECT_TRUE(two.poses[1][21].isApprox(*b.poses[22]));
  EXPECT_TRUE(two.poses[1][19].isApprox(*b.poses[19]));
}

}  // namespace
}  // namespace app

namespace app {
namespace {

// The motion fitted to all markers at once puts them nearer where they were seen than each
// segment's own fit chained from the root, and the BVH's joints nearer the clip's own.
TEST(SessionSolve, MotionFittedToAllMarkersBeatsTheChainedFits) {
  int closer_markers = 0, closer_joints = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    std::vector<VirtualMarkerSet> sets;
    std::vector<std::string> names;
    for (const auto& t : session.trials) {
      sets.push_back(t.markers);
      names.push_back(t.name);
    }
    const pipeline::SkeletonSolveOptions fitted = TreeOnly();
    pipeline::SkeletonSolveOptions chained = TreeOnly();
    chained.fit_motion = false;
    const auto marker_rms = [&](const pipeline::SkeletonSolveOptions& options) {
      const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(Trials(session), session.map, options);
      double sum = 0.0;
      for (const auto& t : solution.trials) {
        for (const double rms : t.marker_rms_mm) sum += rms;
      }
      return sum;
    };
    closer_markers += marker_rms(fitted) < 0.5 * marker_rms(chained);
    const auto median_joint_error = [&](const pipeline::SkeletonSolveOptions& options) {
      std::vector<double> all;
      for (const auto& [joint, errors] : ScoreSession(sets, names, options, false).joint_error_mm) {
        all.insert(all.end(), errors.begin(), errors.end());
      }
      std::sort(all.begin(), all.end());
      return all[all.size() / 2];
    };
    closer_joints += median_joint_error(fitted) < median_joint_error(chained);
  }
  EXPECT_EQ(closer_markers, 4);
  EXPECT_EQ(closer_joints, 4);
}

// The scores compare each true joint with the skeleton's: a skeleton rooted elsewhere than the
// clip has the same joints, one edge turned round. Rooted at the thorax, the pelvis-thorax joint
// is the pelvis's joint with its parent, not the root's origin (its markers' middle, 50 mm and
// more off on the Bandai sessions until 2026-12-21).
TEST(SessionScore, ARootThatIsNotTheClipsScoresTheSameJoints) {
  const SyntheticSession session = MakeSyntheticSession(1);
  std::vector<VirtualMarkerSet> sets;
  std::vector<std::string> names;
  for (const auto& t : session.trials) {
    sets.push_back(t.markers);
    names.push_back(t.name);
  }
  pipeline::SkeletonSolveOptions at_thorax = TreeOnly();
  at_thorax.root = "Thorax";
  const auto pelvis_rooted = ScoreSession(sets, names, TreeOnly(), false).joint_error_mm;
  const auto thorax_rooted = ScoreSession(sets, names, at_thorax, false).joint_error_mm;
  ASSERT_TRUE(pelvis_rooted.count("Thorax") && thorax_rooted.count("Thorax"));
  ASSERT_EQ(pelvis_rooted.at("Thorax").size(), thorax_rooted.at("Thorax").size());
  for (size_t k = 0; k < pelvis_rooted.at("Thorax").size(); ++k) {
    EXPECT_LT(thorax_rooted.at("Thorax")[k], 5.0) << names[k];
    EXPECT_NEAR(thorax_rooted.at("Thorax")[k], pelvis_rooted.at("Thorax")[k], 1.0) << names[k];
  }
}

}  // namespace
}  // namespace app

namespace app {
namespace {

// Calls f(seed, session, trial name, solution) for each standing trial ("reach", "wave": legs
// still, arms moving) of synth session seeds 1..seeds, solved alone with `options`.
template <typename F>
void ForEachStandingTrial(std::uint64_t seeds, const pipeline::SkeletonSolveOptions& options, F&& f) {
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    for (const auto& trial : Trials(session)) {
      if (trial.name != "reach" && trial.name != "wave") continue;
      f(seed, session, trial.name, pipeline::SolveSkeleton({trial}, session.map, options));
    }
  }
}

// What a recording cannot decide is said: in a standing trial the still legs' wrong edges carry
// alternatives or are undetermined; the tree of a body that moves every joint carries no flag.
TEST(TreeEvidence, StillFeetAreNeverJoinedWithoutAFlag) {
  const auto still = [](const std::string& name) {
    return name == "Pelvis" || name.rfind("Thigh", 0) == 0 || name.rfind("Shank", 0) == 0 || name.rfind("Foot", 0) == 0;
  };
  size_t wrong = 0, silent = 0;
  std::string unflagged;
  ForEachStandingTrial(10, {}, [&](std::uint64_t, const SyntheticSession& session, const std::string&,
                                   const pipeline::SkeletonSolution& solution) {
    const topo::Topology& t = solution.topology;
    for (size_t e = 0; e < t.edges.size(); ++e) {
      const std::string a = t.segments[t.edges[e].parent], b = t.segments[t.edges[e].child];
      if (!still(a) || !still(b) || Truth(session).count({a, b})) continue;
      ++wrong;
      if (solution.alternatives[e].empty() && !solution.undetermined[e]) {
        ++silent;
        unflagged += " " + a + "-" + b;
      }
    }
  });
  EXPECT_GT(wrong, 20u);  // the standing trials do join the still legs wrongly
  EXPECT_EQ(silent, 0u) << unflagged;
}

// Beside a pair still within the noise, the data cannot say which of the two a third segment
// joins: in a standing trial the thorax's edge to the still pelvis may as well be to a still
// thigh. Such an edge lists the other member (`still_with`), a replacement of it through an
// undetermined or rigid tree edge, weighing within the gap of the edge (7 of the 10 standing
// trials of seeds 1-5 list one for the thorax).
TEST(TreeEvidence, AnEdgeBesideAStillPairListsTheOtherMember) {
  const double gap = pipeline::SkeletonSolveOptions{}.still_neighbour_gap;
  int trials = 0, thorax_listed = 0, listed = 0;
  ForEachStandingTrial(5, TreeOnly(), [&](std::uint64_t, const SyntheticSession&, const std::string&,
                                           const pipeline::SkeletonSolution& solution) {
    ++trials;
    const topo::Topology& t = solution.topology;
    const auto tree_edge = [&](int a, int b) {
      for (size_t o = 0; o < t.edges.size(); ++o) {
        if (std::minmax(t.edges[o].parent, t.edges[o].child) == std::minmax(a, b)) return static_cast<int>(o);
      }
      return -1;
    };
    bool thorax = false;
    for (size_t e = 0; e < t.edges.size(); ++e) {
      for (const topo::EdgeAlternative& alt : solution.alternatives[e]) {
        if (alt.still_with < 0) continue;
        ++listed;
        ASSERT_TRUE(alt.a == alt.still_with || alt.b == alt.still_with);
        const int far = alt.a == alt.still_with ? alt.b : alt.a;
        ASSERT_TRUE(far == t.edges[e].parent || far == t.edges[e].child);
        const int own = far == t.edges[e].parent ? t.edges[e].child : t.edges[e].parent;
        const int still = tree_edge(own, alt.still_with);
        ASSERT_GE(still, 0) << "no tree edge between the member and the edge's end";
        EXPECT_TRUE(solution.undetermined[still] || solution.rigid[still]);
        EXPECT_LE(t.mi(t.edges[e].parent, t.edges[e].child) - alt.weight, gap + 1e-12);
        thorax = thorax || t.segments[far] == "Thorax";
      }
    }
    thorax_listed += thorax;
  });
  EXPECT_EQ(trials, 10);
  EXPECT_GE(thorax_listed, 6) << "of " << trials << " standing trials; " << listed << " listed in all";
}

// A standing trial's still pelvis and legs are one rigid body: reported as a group, its edges
// rigid (and held still in the BVH) and no other edge among them; the session, whose other
// trials move the legs, has none.
TEST(TreeEvidence, AStandingTrialReportsItsStillLegsAsOneRigidGroup) {
  const std::set<std::string> still = {"Pelvis", "Thigh_L", "Shank_L", "Foot_L", "Thigh_R", "Shank_R", "Foot_R"};
  int found = 0, trials = 0;
  ForEachStandingTrial(5, TreeOnly(), [&](std::uint64_t seed, const SyntheticSession&, const std::string& trial,
                                           const pipeline::SkeletonSolution& solution) {
    ++trials;
    std::set<std::string> grouped;
    for (const auto& group : solution.rigid_groups) {
      for (const int s : group) grouped.insert(solution.tracks[s].name);
    }
    // Every still segment in one group, and no moving one with them.
    found += solution.rigid_groups.size() == 1 && grouped == still;
    const topo::Topology& t = solution.topology;
    for (size_t e = 0; e < t.edges.size(); ++e) {
      const bool inside = grouped.count(t.segments[t.edges[e].parent]) && grouped.count(t.segments[t.edges[e].child]);
      EXPECT_EQ(solution.rigid[e], inside) << trial << " seed " << seed << " edge " << e;
      // The BVH holds a rigid edge's joint at one rotation; the others move (their noise at least).
      const auto& sk = solution.skeleton;
      size_t child = 0, parent = 0;
      while (sk.track[child] != t.edges[e].child) ++child;
      while (sk.track[parent] != t.edges[e].parent) ++parent;
      double most = 0.0;
      const Eigen::Matrix3d first = sk.poses[parent][0].linear().transpose() * sk.poses[child][0].linear();
      for (size_t f = 1; f < sk.poses[child].size(); ++f) {
        const Eigen::Matrix3d q = sk.poses[parent][f].linear().transpose() * sk.poses[child][f].linear();
        most = std::max(most, Eigen::AngleAxisd(first.transpose() * q).angle());
      }
      if (inside) {
        EXPECT_LT(most, 1e-9) << trial << " seed " << seed << " edge " << e;
      } else {
        EXPECT_GT(most, 1e-3) << trial << " seed " << seed << " edge " << e;
      }
    }
  });
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    const pipeline::SkeletonSolution pooled = pipeline::SolveSkeleton(Trials(session), session.map, TreeOnly());
    std::string groups;
    for (const auto& group : pooled.rigid_groups) {
      for (const int s : group) groups += " " + pooled.tracks[s].name;
      groups += ";";
    }
    EXPECT_TRUE(pooled.rigid_groups.empty()) << "seed " << seed << ":" << groups;
  }
  EXPECT_GE(found, trials - 1) << "of " << trials;
}

TEST(TreeEvidence, AClearTreeHasNoAlternatives) {
  size_t flagged = 0, edges = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SyntheticSession session = MakeSyntheticSession(seed);
    const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(Trials(session), session.map);
    const TreeScore score = ScoreSolution(solution, Truth(session));
    ASSERT_TRUE(score.Exact()) << "seed " << seed;
    flagged += score.flagged_right;
    edges += score.right;
  }
  EXPECT_LE(flagged, edges / 20) << "of " << edges;
}

}  // namespace
}  // namespace app

namespace app {
namespace {

// A solution of the given tree over segments A-D, no edge flagged but those named.
pipeline::SkeletonSolution TreeOf(const std::vector<std::pair<int, int>>& edges, const std::set<size_t>& undetermined = {}) {
  pipeline::SkeletonSolution solution;
  solution.topology.segments = {"A", "B", "C", "D"};
  for (const auto& [parent, child] : edges) solution.topology.edges.push_back({parent, child, 1.0});
  const size_t n = edges.size();
  solution.alternatives.assign(n, {});
  solution.turning.assign(n, 1.0);
  solution.noise_turning.assign(n, 1.0);
  solution.rigid.assign(n, false);
  solution.undetermined.assign(n, false);
  for (const size_t e : undetermined) solution.undetermined[e] = true;
  return solution;
}

// Issue #12's count: a locked joint's two segments are one body, an edge inside it counts for
// nothing, an edge to the body from its true neighbour is right whichever member it reaches.
TEST(TreeScoring, LockedJointsFoldIntoOneBody) {
  const NamedEdgeSet truth{{"A", "B"}, {"B", "C"}, {"C", "D"}};
  // B-D for B-C: wrong as it stands, right with C-D locked (and the flagged C-D inside the body
  // counts neither as a right edge flagged nor as an edge).
  const pipeline::SkeletonSolution reached = TreeOf({{0, 1}, {1, 3}, {3, 2}}, {2});
  const TreeScore plain = ScoreSolution(reached, truth);
  EXPECT_EQ(plain.right, 2u);
  EXPECT_EQ(plain.silent, 1u);
  EXPECT_FALSE(plain.Exact());
  const TreeScore folded = ScoreSolution(reached, truth, {{"C", "D"}});
  EXPECT_EQ(folded.total, 2u);
  EXPECT_EQ(folded.right, 2u);
  EXPECT_EQ(folded.silent, 0u);
  EXPECT_EQ(folded.flagged_right, 0u);
  EXPECT_EQ(std::count_if(folded.evidence.begin(), folded.evidence.end(), [](const auto& e) { return !e.inside; }), 2);
  EXPECT_TRUE(folded.Exact());
  // Two edges from B into the body: one stands for the true joint, the other is wrong.
  const TreeScore twice = ScoreSolution(TreeOf({{0, 1}, {1, 2}, {1, 3}}), truth, {{"C", "D"}});
  EXPECT_EQ(twice.right, 2u);
  EXPECT_EQ(twice.took.size(), 1u);
  EXPECT_EQ(twice.silent, 1u);
  EXPECT_FALSE(twice.Exact());
  // A truth edge never found is missed under its own name.
  const TreeScore missing = ScoreSolution(TreeOf({{0, 2}, {2, 3}, {2, 1}}), truth, {{"C", "D"}});
  EXPECT_EQ(missing.right, 1u);
  ASSERT_EQ(missing.missed.size(), 1u);
  EXPECT_EQ(missing.missed.front(), "A-B");
}

// The synthetic session's standing trials hold the legs: their joints are the trial's locked
// ones, and the trial that moves every joint has none.
TEST(TreeScoring, EachTrialKnowsItsLockedJoints) {
  const SyntheticSession session = MakeSyntheticSession(1);
  for (const auto& t : session.trials) {
    size_t legs = 0;
    for (const auto& edge : t.markers.locked) {
      ASSERT_TRUE(t.markers.truth.count(edge));
      legs += std::any_of(edge.begin(), edge.end(), [](const std::string& s) { return s.find("Shank") != std::string::npos; });
    }
    if (t.name == "rom") {
      EXPECT_TRUE(t.markers.locked.empty()) << t.name;
    }
    if (t.name == "reach" || t.name == "wave") {
      EXPECT_GE(legs, 2u) << t.name;
    }
  }
}

}  // namespace
}  // namespace app
