// Joint centres from 3-D rigid motion, and the joint-centre edge weight.
#include "libtopo/joint_centre.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "libtopo/edge_alternatives.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/topology.h"
#include "rigid_chain.h"

namespace {

// The rotation by angle |v| about v (a rotation vector).
Eigen::Matrix3d RotationOf(const Eigen::Vector3d& v) {
  return v.norm() > 0 ? Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

TEST(FitJointCentre, FindsThePointFixedInBothFrames) {
  const auto tracks = topo_test::RigidChain(2, 200, 1);
  const auto joint = topo::FitJointCentre(tracks[0], tracks[1]);
  ASSERT_TRUE(joint);
  // Segment 1 hangs 300 along segment 0's x axis, at its own origin.
  // The solver's tiny ridge moves the centre by a few parts in 10^8 of the segment length.
  EXPECT_LT((joint->in_a - Eigen::Vector3d(300, 0, 0)).norm(), 1e-4);
  EXPECT_LT(joint->in_b.norm(), 1e-4);
  EXPECT_LT(joint->rms, 1e-4);
  EXPECT_GT(joint->rotation_rms, 0.1);
  EXPECT_EQ(joint->frames, 200u);
}

// A standing trial: exact poses, and most frames hold the pair still against each other. Their
// residuals are then rounding error at any centre, and the Huber scale must not follow them down,
// or the frames that do turn weigh as outliers and the solver's ridge places the centre.
TEST(FitJointCentre, ExactMotionThatMostlyHoldsStillStaysExact) {
  auto tracks = topo_test::RigidChain(2, 200, 4);
  const Eigen::Isometry3d held = tracks[0].poses[199]->inverse() * *tracks[1].poses[199];
  for (size_t t = 0; t < 800; ++t) {
    const Eigen::Isometry3d a = *tracks[0].poses[t % 200];
    tracks[0].poses.push_back(a);
    tracks[1].poses.push_back(a * held);
  }
  const auto joint = topo::FitJointCentre(tracks[0], tracks[1]);
  ASSERT_TRUE(joint);
  // The ridge grows with all 1 000 frames, the information with the 200 that turn: 4e-4 here
  // (108 mm before the scale's floor).
  EXPECT_LT((joint->in_a - Eigen::Vector3d(300, 0, 0)).norm(), 1e-3);
  EXPECT_LT(joint->in_b.norm(), 1e-3);
}

TEST(FitJointCentre, APairWithoutAJointLeavesAResidual) {
  const auto tracks = topo_test::RigidChain(3, 200, 2);
  const auto skipped = topo::FitJointCentre(tracks[0], tracks[2]);
  ASSERT_TRUE(skipped);
  EXPECT_GT(skipped->rms, 10.0);  // two joints 300 apart cannot act as one
}

TEST(FitJointCentre, NeedsEnoughCommonFrames) {
  auto tracks = topo_test::RigidChain(2, 40, 3);
  for (size_t t = 0; t < 40; ++t) (t % 2 == 0 ? tracks[0] : tracks[1]).poses[t].reset();
  EXPECT_FALSE(topo::FitJointCentre(tracks[0], tracks[1]));
}

// Two segments measured by 4 markers each, 1 mm noise: a trunk-like pair that turns only ~0.1 rad
// against each other about a joint 150 mm from either's markers. Returns their rigid tracks and
// the joint's true place in each frame.
struct MarkedPair {
  std::vector<topo::RigidTrack> tracks;
  std::vector<Eigen::Vector3d> joint;
};
MarkedPair MarkedTrunkPair(std::uint64_t seed, double noise_mm, int frames = 200) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<Eigen::Vector3d> markers_a = {{40, 0, 0}, {-40, 10, 0}, {0, -30, 40}, {0, 20, -40}};
  const std::vector<Eigen::Vector3d> markers_b = {{30, 150, 0}, {-30, 160, 10}, {0, 140, 35}, {5, 170, -30}};
  const Eigen::Vector3d joint_in_a(0, 150, 0);  // b's frame: at the joint, aligned with a's at rest
  std::vector<topo::SegmentPoints3d> segments = {{"a", markers_a.size()}, {"b", markers_b.size()}};
  MarkedPair pair;
  Eigen::Vector3d turn_a(0.3, -0.2, 0.1), turn_b = Eigen::Vector3d::Zero(), place(0, 0, 1000);
  for (int t = 0; t < frames; ++t) {
    turn_a += 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    turn_b = 0.9 * turn_b + 0.03 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    place += 5.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
    a.linear() = RotationOf(turn_a);
    a.translation() = place;
    Eigen::Isometry3d b = a;
    b.translation() = a * joint_in_a;
    b.linear() = a.linear() * RotationOf(turn_b);
    pair.joint.push_back(b.translation());
    for (int s = 0; s < 2; ++s) {
      std::vector<std::optional<Eigen::Vector3d>> seen;
      for (const Eigen::Vector3d& m : s == 0 ? markers_a : markers_b) {
        const Eigen::Vector3d at = s == 0 ? a * m : b * (m - joint_in_a);
        seen.emplace_back(at + noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng)));
      }
      segments[s].AddFrame(seen);
    }
  }
  for (const auto& segment : segments) pair.tracks.push_back(topo::FitRigidTrack(segment));
  return pair;
}

// rms distance of a fitted centre (as placed by segment a) from the true joint.
double CentreError(const MarkedPair& pair, const topo::JointCentre& centre) {
  double sum_sq = 0.0;
  for (size_t t = 0; t < pair.joint.size(); ++t) {
    sum_sq += (*pair.tracks[0].poses[t] * centre.in_a - pair.joint[t]).squaredNorm();
  }
  return std::sqrt(sum_sq / static_cast<double>(pair.joint.size()));
}

TEST(RefineJointCentre, WeighingByPoseNoiseComesCloserToTheJoint) {
  int closer = 0;
  double least_squares_sum = 0.0, refined_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const MarkedPair pair = MarkedTrunkPair(seed, 1.0);
    ASSERT_FALSE(pair.tracks[0].pose_covariance.empty());
    const auto least_squares = topo::FitJointCentre(pair.tracks[0], pair.tracks[1]);
    ASSERT_TRUE(least_squares);
    const topo::JointCentre refined = topo::RefineJointCentre(pair.tracks[0], pair.tracks[1], *least_squares);
    least_squares_sum += CentreError(pair, *least_squares);
    refined_sum += CentreError(pair, refined);
    closer += CentreError(pair, refined) < CentreError(pair, *least_squares);
  }
  EXPECT_GE(closer, 15);
  EXPECT_LT(refined_sum, 0.75 * least_squares_sum);
}

// The refined centre is the minimum of the objective as JointRefineOptions states it: no small
// shift of either centre lowers sum_t rho(r_tᵀ C_t(c)⁻¹ r_t) + |c - c_0|² / tie², C_t moving with c.
TEST(RefineJointCentre, StopsAtItsObjectivesMinimum) {
  const topo::JointRefineOptions options;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const MarkedPair pair = MarkedTrunkPair(seed, 1.0);
    const auto start = topo::FitJointCentre(pair.tracks[0], pair.tracks[1]);
    ASSERT_TRUE(start);
    const topo::JointCentre refined = topo::RefineJointCentre(pair.tracks[0], pair.tracks[1], *start, options);
    const topo::RigidTrack &a = pair.tracks[0], &b = pair.tracks[1];
    const auto objective = [&](const Eigen::Vector3d& ca, const Eigen::Vector3d& cb) {
      double f = ((ca - start->in_a).squaredNorm() + (cb - start->in_b).squaredNorm()) / (options.tie * options.tie);
      for (size_t t = 0; t < a.poses.size(); ++t) {
        if (!a.poses[t] || !b.poses[t] || !a.pose_covariance[t] || !b.pose_covariance[t]) continue;
        const Eigen::Matrix3d ra = a.poses[t]->linear(), rb = b.poses[t]->linear();
        const Eigen::Matrix3d c = ra * a.pose_covariance[t]->AtPoint(ca) * ra.transpose() +
                                  rb * b.pose_covariance[t]->AtPoint(cb) * rb.transpose();
        const Eigen::Vector3d r = *a.poses[t] * ca - *b.poses[t] * cb;
        const double s = r.dot(c.llt().solve(r));
        f += std::sqrt(s) <= options.huber ? s : 2.0 * options.huber * std::sqrt(s) - options.huber * options.huber;
      }
      return f;
    };
    const double at = objective(refined.in_a, refined.in_b);
    for (int axis = 0; axis < 6; ++axis) {
      for (const double step : {-0.01, 0.01}) {
        Eigen::Vector3d ca = refined.in_a, cb = refined.in_b;
        (axis < 3 ? ca : cb)[axis % 3] += step;
        EXPECT_GE(objective(ca, cb), at - 1e-12 * at) << "seed " << seed << " axis " << axis << " step " << step;
      }
    }
    // And it is not the start: the refinement moved.
    EXPECT_GT((refined.in_a - start->in_a).norm() + (refined.in_b - start->in_b).norm(), 0.05) << seed;
  }
}

TEST(RefineJointCentre, LeavesNoiselessOrKnownMotionAlone) {
  const MarkedPair exact = MarkedTrunkPair(1, 0.0);
  const auto joint = topo::FitJointCentre(exact.tracks[0], exact.tracks[1]);
  ASSERT_TRUE(joint);
  EXPECT_LT(CentreError(exact, *joint), 1e-3);
  const topo::JointCentre refined = topo::RefineJointCentre(exact.tracks[0], exact.tracks[1], *joint);
  EXPECT_EQ(refined.in_a, joint->in_a);
  // Known motion has no pose covariance: nothing to weigh by.
  const auto chain = topo_test::RigidChain(2, 200, 1, 0.01);
  const auto chain_joint = topo::FitJointCentre(chain[0], chain[1]);
  ASSERT_TRUE(chain_joint);
  EXPECT_EQ(topo::RefineJointCentre(chain[0], chain[1], *chain_joint).in_a, chain_joint->in_a);
}

// A knee: thigh a, hanging from a hip 400 mm above the knee, turns freely; shank b, 400 mm long
// to its ankle, turns against it about one axis (flexion 0.1-1.3 rad) across both bones. Four
// markers a segment, 20-80 % down its bone and 30-60 mm off it, as virtual-markers places them.
// Returns the tracks, the knee's true place in each frame, the axis (world, each frame), and the
// hip and ankle in the tracks' frames (as the skeleton's other joints would give them).
struct MarkedHinge {
  std::vector<topo::RigidTrack> tracks;
  std::vector<Eigen::Vector3d> joint, axis;
  topo::NeighbourJoints neighbours;
};
MarkedHinge MarkedKnee(std::uint64_t seed, double noise_mm, int frames = 300) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d down(0, -1, 0), across(1, 0, 0);  // in both bodies' own frames
  const auto place_markers = [&] {
    std::vector<Eigen::Vector3d> markers;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3d side(g(rng), 0.0, g(rng));
      markers.push_back((0.2 + 0.6 * unit(rng)) * 400.0 * down + (30.0 + 30.0 * unit(rng)) * side.normalized());
    }
    return markers;
  };
  const std::vector<Eigen::Vector3d> thigh = place_markers(), shank = place_markers();  // from the hip, the knee
  MarkedHinge knee;
  std::vector<topo::SegmentPoints3d> segments = {{"thigh", thigh.size()}, {"shank", shank.size()}};
  std::vector<Eigen::Isometry3d> hips, knees;
  Eigen::Vector3d turn(0.2, 0.1, -0.1), place(0, 900, 0);
  for (int t = 0; t < frames; ++t) {
    turn += 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    place += 5.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const double flexion = 0.7 + 0.6 * std::sin(0.07 * t + 0.3 * g(rng));
    Eigen::Isometry3d hip = Eigen::Isometry3d::Identity();
    hip.linear() = RotationOf(turn);
    hip.translation() = place;
    Eigen::Isometry3d shank_pose = hip;
    shank_pose.translation() = hip * (400.0 * down);
    shank_pose.linear() = hip.linear() * Eigen::AngleAxisd(flexion, across).toRotationMatrix();
    hips.push_back(hip);
    knees.push_back(shank_pose);
    knee.joint.push_back(shank_pose.translation());
    knee.axis.push_back(hip.linear() * across);
    for (int s = 0; s < 2; ++s) {
      std::vector<std::optional<Eigen::Vector3d>> seen;
      for (const Eigen::Vector3d& m : s == 0 ? thigh : shank) {
        seen.emplace_back((s == 0 ? hip : shank_pose) * m + noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng)));
      }
      segments[s].AddFrame(seen);
    }
  }
  for (const auto& segment : segments) knee.tracks.push_back(topo::FitRigidTrack(segment));
  // The hip and the ankle in the tracks' frames, averaged over the fitted poses.
  Eigen::Vector3d hip_in_a = Eigen::Vector3d::Zero(), ankle_in_b = Eigen::Vector3d::Zero();
  for (int t = 0; t < frames; ++t) {
    hip_in_a += knee.tracks[0].poses[t]->inverse() * hips[t].translation() / frames;
    ankle_in_b += knee.tracks[1].poses[t]->inverse() * (knees[t] * (400.0 * down)) / frames;
  }
  knee.neighbours.in_a.push_back(hip_in_a);
  knee.neighbours.in_b.push_back(ankle_in_b);
  return knee;
}

// How far along the axis, rms over the frames, a centre (as placed by the thigh) is from the knee.
double AlongAxisError(const MarkedHinge& knee, const topo::JointCentre& centre) {
  double sum_sq = 0.0;
  for (size_t t = 0; t < knee.joint.size(); ++t) {
    const double along = (*knee.tracks[0].poses[t] * centre.in_a - knee.joint[t]).dot(knee.axis[t]);
    sum_sq += along * along;
  }
  return std::sqrt(sum_sq / static_cast<double>(knee.joint.size()));
}

TEST(LocateHingeJoint, PutsAHingeLevelWithItsNeighbours) {
  // Noise-free: least squares leaves the axis free and its ridge picks a point 10-30 mm along
  // it; the neighbours put the knee where it is.
  int exact = 0, level = 0;
  double alone_sum = 0.0, level_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const MarkedHinge clean = MarkedKnee(seed, 0.0);
    const auto with = topo::LocateHingeJoint(clean.tracks[0], clean.tracks[1], clean.neighbours);
    ASSERT_TRUE(with);
    exact += AlongAxisError(clean, *with) < 0.01;
    // At 1 mm, the noise alone puts the knee wherever along the axis.
    const MarkedHinge knee = MarkedKnee(seed, 1.0);
    const auto alone = topo::LocateJoint(knee.tracks[0], knee.tracks[1]);
    const auto beside = topo::LocateHingeJoint(knee.tracks[0], knee.tracks[1], knee.neighbours);
    ASSERT_TRUE(alone && beside);
    alone_sum += AlongAxisError(knee, *alone);
    level_sum += AlongAxisError(knee, *beside);
    level += AlongAxisError(knee, *beside) < 5.0;
    // The centre says it was levelled, and along which axis: the knee's, within 3 degrees.
    EXPECT_FALSE(alone->levelled_axis_in_a);
    ASSERT_TRUE(beside->levelled_axis_in_a);
    const Eigen::Vector3d axis = knee.tracks[0].poses[0]->linear() * *beside->levelled_axis_in_a;
    EXPECT_GT(std::abs(axis.dot(knee.axis[0])), std::cos(3.0 * M_PI / 180.0)) << axis.transpose();
  }
  // Seeds 1-20: 20 exact, 19 within 5 mm, 2.3 mm on average against 33 alone; held out (21-80):
  // 60, 59, 2.1 against 29.6.
  EXPECT_EQ(exact, 20);
  EXPECT_GE(level, 18);
  EXPECT_LT(level_sum, 0.25 * alone_sum) << level_sum / 20 << " mm against " << alone_sum / 20;
}

TEST(LocateHingeJoint, LeavesAJointTheMotionPlacesAlone) {
  // The trunk pair hardly turns: three weak directions, no axis to be level along; a random
  // chain's joints turn every way.
  topo::NeighbourJoints neighbours;
  neighbours.in_a.emplace_back(0, -100, 0);
  neighbours.in_b.emplace_back(0, 300, 0);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const MarkedPair pair = MarkedTrunkPair(seed, 1.0);
    EXPECT_FALSE(topo::LocateHingeJoint(pair.tracks[0], pair.tracks[1], neighbours)) << seed;
    const auto chain = topo_test::RigidChain(2, 200, seed, 0.01);
    EXPECT_FALSE(topo::LocateHingeJoint(chain[0], chain[1], neighbours)) << seed;
  }
  // The hinge itself: a neighbour along its axis is not used; one alone, or two that disagree
  // on its level (a bone askew of the axis), leave it.
  const MarkedHinge knee = MarkedKnee(1, 1.0);
  const auto level = topo::LocateHingeJoint(knee.tracks[0], knee.tracks[1], knee.neighbours);
  ASSERT_TRUE(level);
  const Eigen::Isometry3d shank_at_start = knee.tracks[1].poses[0]->inverse();
  topo::NeighbourJoints along = knee.neighbours;  // and a point 250 mm along the axis from the knee
  along.in_b.push_back(shank_at_start * (knee.joint[0] + 250.0 * knee.axis[0]));
  const auto beside_along = topo::LocateHingeJoint(knee.tracks[0], knee.tracks[1], along);
  ASSERT_TRUE(beside_along);
  EXPECT_EQ(beside_along->in_a, level->in_a);
  topo::NeighbourJoints one = knee.neighbours;
  one.in_b.clear();
  EXPECT_FALSE(topo::LocateHingeJoint(knee.tracks[0], knee.tracks[1], one));
  topo::NeighbourJoints askew = knee.neighbours;  // the ankle 120 mm along the axis: 17 degrees
  askew.in_b[0] += shank_at_start.linear() * (120.0 * knee.axis[0]);
  EXPECT_FALSE(topo::LocateHingeJoint(knee.tracks[0], knee.tracks[1], askew));
}

// A leg of five segments (pelvis, thigh, shank, foot, toes: 4 markers each at 1 mm, 300 frames),
// its hip and toes ball joints, its knee a hinge about x and its ankle either a hinge about the
// same axis or a ball joint. Returns the tracks, the tree's edges and the knee as in MarkedKnee.
// The foot and toes are long (300 and 150 mm) so that the hinged ankle's two neighbours agree
// within a quarter of the shorter bone and the ankle is levelled at all: with a 200 mm foot and
// 80 mm toes, the knee's place alone (some 30 mm along its axis) is too far from the toes' level.
struct MarkedLeg {
  std::vector<topo::RigidTrack> tracks;
  std::vector<topo::DirectedEdge> edges = {{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  std::vector<Eigen::Vector3d> knee, axis;
};
MarkedLeg MarkedLegOf(std::uint64_t seed, bool hinged_ankle, int frames = 300) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d down(0, -1, 0), across(1, 0, 0);
  const std::vector<double> bone = {100.0, 400.0, 400.0, 300.0, 150.0};  // each segment's, down from its joint
  std::vector<std::vector<Eigen::Vector3d>> markers(bone.size());
  for (size_t s = 0; s < bone.size(); ++s) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d side(g(rng), 0.0, g(rng));
      markers[s].push_back((0.2 + 0.6 * unit(rng)) * bone[s] * down + (30.0 + 30.0 * unit(rng)) * side.normalized());
    }
  }
  MarkedLeg leg;
  std::vector<topo::SegmentPoints3d> segments;
  for (const auto& on : markers) segments.emplace_back("", on.size());
  Eigen::Vector3d turn(0.2, 0.1, -0.1), hip(0.1, 0, 0.2), ankle(0, 0.1, 0), toes(0, 0, 0.1), place(0, 1000, 0);
  for (int t = 0; t < frames; ++t) {
    turn += 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    place += 5.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    hip += 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    ankle += 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    toes += 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const double flexion = 0.7 + 0.6 * std::sin(0.07 * t + 0.3 * g(rng));
    const double ankle_flexion = 0.3 * std::sin(0.05 * t + 1.0 + 0.3 * g(rng));
    std::vector<Eigen::Isometry3d> pose(bone.size(), Eigen::Isometry3d::Identity());
    pose[0].linear() = RotationOf(turn);
    pose[0].translation() = place;
    const std::vector<Eigen::Matrix3d> joint_turn = {
        RotationOf(hip), Eigen::AngleAxisd(flexion, across).toRotationMatrix(),
        hinged_ankle ? Eigen::AngleAxisd(ankle_flexion, across).toRotationMatrix() : RotationOf(ankle), RotationOf(toes)};
    for (size_t s = 1; s < bone.size(); ++s) {
      pose[s].translation() = pose[s - 1] * (bone[s - 1] * down);
      pose[s].linear() = pose[s - 1].linear() * joint_turn[s - 1];
    }
    leg.knee.push_back(pose[2].translation());
    leg.axis.push_back(pose[1].linear() * across);
    for (size_t s = 0; s < bone.size(); ++s) {
      std::vector<std::optional<Eigen::Vector3d>> seen;
      for (const Eigen::Vector3d& m : markers[s]) seen.emplace_back(pose[s] * m + Eigen::Vector3d(g(rng), g(rng), g(rng)));
      segments[s].AddFrame(seen);
    }
  }
  for (const auto& segment : segments) leg.tracks.push_back(topo::FitRigidTrack(segment));
  return leg;
}

// A hinge is levelled with its neighbours, but not with a neighbour that is a free hinge itself:
// two hinges on parallel axes (knee and ankle) would each take the other's error along the axis,
// so both keep the places least squares gives them alone. With a ball ankle the knee is levelled
// (seeds 1-5: 2.7 mm along its axis on average, 38.4 alone).
TEST(LocateJoints, LevelsAHingeWithItsNeighboursButNotWithAnotherFreeHinge) {
  int levelled = 0;
  double level_sum = 0.0, alone_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const MarkedLeg parallel = MarkedLegOf(seed, true);
    const auto joints = topo::LocateJoints(parallel.tracks, parallel.edges);
    ASSERT_EQ(joints.size(), 4u);
    std::vector<topo::JointCentre> alone;
    for (const auto& e : parallel.edges) {
      const auto joint = topo::LocateJoint(parallel.tracks[e.parent], parallel.tracks[e.child]);
      ASSERT_TRUE(joint && joints[alone.size()]);
      alone.push_back(*joint);
    }
    // Each of the two hinges would be levelled with all its neighbours as placed alone...
    for (const size_t h : {size_t{1}, size_t{2}}) {
      topo::NeighbourJoints all;
      all.in_a.push_back(alone[h - 1].in_b);
      all.in_b.push_back(alone[h + 1].in_a);
      EXPECT_TRUE(topo::LocateHingeJoint(parallel.tracks[h], parallel.tracks[h + 1], all)) << "edge " << h;
      // ... but each leaves the other out, has one neighbour left, and stays where it was alone.
      EXPECT_EQ(joints[h]->in_a, alone[h].in_a) << "edge " << h;
      EXPECT_EQ(joints[h]->in_b, alone[h].in_b) << "edge " << h;
      EXPECT_FALSE(joints[h]->levelled_axis_in_a) << "edge " << h;
    }
    const MarkedLeg ball = MarkedLegOf(seed, false);
    const auto with_ball = topo::LocateJoints(ball.tracks, ball.edges);
    const auto knee_alone = topo::LocateJoint(ball.tracks[1], ball.tracks[2]);
    ASSERT_TRUE(with_ball[1] && knee_alone);
    EXPECT_TRUE(with_ball[1]->levelled_axis_in_a);
    EXPECT_FALSE(with_ball[0]->levelled_axis_in_a);  // the hip, a ball joint
    MarkedHinge knee;
    knee.tracks = {ball.tracks[1], ball.tracks[2]};
    knee.joint = ball.knee;
    knee.axis = ball.axis;
    level_sum += AlongAxisError(knee, *with_ball[1]);
    alone_sum += AlongAxisError(knee, *knee_alone);
    levelled += AlongAxisError(knee, *with_ball[1]) < 5.0;
  }
  EXPECT_GE(levelled, 4) << "of 5";
  EXPECT_LT(level_sum, 0.5 * alone_sum) << level_sum / 5 << " against " << alone_sum / 5 << " mm";
}

TEST(PoseCovariance, PredictsTheScatterOfFittedPoints) {
  // A point 150 mm from the markers: its fitted place scatters as AtPoint says, within 15 %.
  const MarkedPair pair = MarkedTrunkPair(3, 1.0, 2000);
  const topo::RigidTrack& a = pair.tracks[0];
  const MarkedPair exact = MarkedTrunkPair(3, 0.0, 2000);
  const Eigen::Vector3d q = exact.tracks[0].poses[0]->inverse() * exact.joint[0];
  // The noisy fit's frame differs from the exact one's by a fixed offset (the reference frame's
  // noise), which the mean error in the segment's frame takes out.
  std::vector<Eigen::Vector3d> error;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double predicted = 0.0;
  for (size_t t = 0; t < a.poses.size(); ++t) {
    error.push_back(exact.tracks[0].poses[t]->inverse() * (*a.poses[t] * q) - q);
    mean += error.back() / static_cast<double>(a.poses.size());
    predicted += a.pose_covariance[t]->AtPoint(q).trace();
  }
  double scatter = 0.0;
  for (const Eigen::Vector3d& e : error) scatter += (e - mean).squaredNorm();
  EXPECT_NEAR(scatter / predicted, 1.0, 0.15);
}

// The joint weight ranks jointed pairs above the rest: the chain's tree, over many seeds, with
// pose noise.
TEST(JointWeights, RecoverRandomChains) {
  int exact = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto tracks = topo_test::RigidChain(6, 150, seed, 0.002);
    const topo::PairwiseJoints joints = topo::JointWeights(tracks);
    std::vector<std::string> names;
    for (const auto& t : tracks) names.push_back(t.name);
    const topo::Topology tree = topo::TreeFromWeights(names, joints.weight);
    bool all = true;
    for (const auto& e : tree.edges) all &= std::abs(e.parent - e.child) == 1;
    exact += all;
    EXPECT_NEAR(joints.weight(0, 1), joints.weight(1, 0), 1e-12);
  }
  EXPECT_GE(exact, 19);
}

TEST(JointWeights, PairsWithoutCommonFramesRankLowest) {
  auto tracks = topo_test::RigidChain(3, 60, 4);
  for (size_t t = 0; t < 60; ++t) (t < 30 ? tracks[0] : tracks[2]).poses[t].reset();
  const topo::PairwiseJoints joints = topo::JointWeights(tracks);
  EXPECT_LT(joints.weight(0, 2), joints.weight(0, 1));
  EXPECT_LT(joints.weight(0, 2), joints.weight(1, 2));
  EXPECT_EQ(joints.weight(0, 2), joints.weight.minCoeff());
}

// A replica drawing every frame once is the recording: its weights are JointWeights' (to 0.01: it
// takes the robust fit's reweighting two steps further). Drawing each twice changes nothing
// (every sum doubles, and the median stays). A replica of half the frames differs from a
// refit of that half only by holding the whole recording's robust weights and first frame.
TEST(ResampledJointWeights, AreTheJointWeightsOfTheFramesDrawn) {
  auto tracks = topo_test::RigidChain(5, 120, 6, 0.002);
  for (size_t t = 40; t < 50; ++t) tracks[2].poses[t].reset();  // a gap: ranges count posed frames only
  const Eigen::MatrixXd whole = topo::JointWeights(tracks).weight;
  const std::vector<std::vector<topo::FrameRange>> replicas = {{{0, 120}}, {{0, 60}, {60, 120}, {0, 120}}, {{0, 60}}};
  // Progress counts the 10 pairs, told on the calling thread, rising, and last all of them.
  std::vector<int> told;
  const std::thread::id caller = std::this_thread::get_id();
  const auto weights = topo::ResampledJointWeights(tracks, replicas, {}, [&](int done, int total) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(total, 10);
    told.push_back(done);
  });
  ASSERT_EQ(weights.size(), 3u);
  ASSERT_FALSE(told.empty());
  EXPECT_TRUE(std::is_sorted(told.begin(), told.end()));
  EXPECT_EQ(std::adjacent_find(told.begin(), told.end()), told.end());  // each count once
  EXPECT_GE(told.front(), 1);
  EXPECT_EQ(told.back(), 10);
  std::vector<topo::RigidTrack> half = tracks;
  for (auto& track : half) track.poses.resize(60);
  const Eigen::MatrixXd refit = topo::JointWeights(half).weight;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_NEAR(weights[0](i, j), whole(i, j), 0.01) << i << " " << j;
      EXPECT_NEAR(weights[1](i, j), weights[0](i, j), 1e-9) << i << " " << j;
      EXPECT_NEAR(weights[2](i, j), refit(i, j), 0.1 * std::abs(refit(i, j)) + 0.05) << i << " " << j;
    }
  }
  EXPECT_GT((weights[2] - whole).cwiseAbs().maxCoeff(), 1e-3);  // the half is not the whole
}

// The whole recording's weights that come with the replicas are JointWeights' to the bit, a pair
// without common frames ranked lowest as there, and asking for them changes no replica.
TEST(ResampledJointWeights, GiveTheJointWeightsOfTheirFits) {
  auto tracks = topo_test::RigidChain(5, 120, 7, 0.002);
  for (size_t t = 0; t < 120; ++t) (t < 60 ? tracks[0] : tracks[4]).poses[t].reset();  // 0 and 4 share none
  const std::vector<std::vector<topo::FrameRange>> replicas = {{{0, 120}}, {{30, 90}, {0, 60}}};
  topo::PairwiseJoints whole;
  const auto with = topo::ResampledJointWeights(tracks, replicas, {}, {}, &whole);
  const auto without = topo::ResampledJointWeights(tracks, replicas);
  const topo::PairwiseJoints joints = topo::JointWeights(tracks);
  ASSERT_EQ(whole.weight.rows(), 5);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_EQ(whole.weight(i, j), joints.weight(i, j)) << i << " " << j;
      EXPECT_EQ(whole.rotation_rms(i, j), joints.rotation_rms(i, j)) << i << " " << j;
      for (size_t r = 0; r < replicas.size(); ++r) EXPECT_EQ(with[r](i, j), without[r](i, j)) << r << ": " << i << " " << j;
    }
  }
  EXPECT_EQ(whole.weight(0, 4), whole.weight.minCoeff());
  EXPECT_GT(whole.weight(1, 2), whole.weight(0, 4));
  topo::PairwiseJoints bootstrapped;
  topo::BootstrapJointWeights(tracks, {}, {}, {}, &bootstrapped);
  EXPECT_EQ(bootstrapped.weight, joints.weight);
  // No segments: no replica, and the weights of none, whatever the result held before.
  EXPECT_TRUE(topo::BootstrapJointWeights({}, {}, {}, {}, &bootstrapped).empty());
  EXPECT_EQ(bootstrapped.weight.size(), 0);
  EXPECT_EQ(bootstrapped.rotation_rms.size(), 0);
}

// The turning figure without the fit: the same numbers JointWeights gets from its fits, and 0
// where a pair shares too few frames.
TEST(RelativeRotationRms, IsTheJointFitsFigure) {
  auto tracks = topo_test::RigidChain(4, 80, 5);
  for (size_t t = 0; t < 75; ++t) tracks[3].poses[t].reset();  // 5 frames left
  const Eigen::MatrixXd rotation = topo::RelativeRotationRms(tracks, 10);
  const topo::PairwiseJoints joints = topo::JointWeights(tracks);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(rotation(i, j), joints.rotation_rms(i, j), 1e-12) << i << " " << j;
      if (i != j && i != 3 && j != 3) {
        EXPECT_GT(rotation(i, j), 0.05) << i << " " << j;
      }
    }
  }
  EXPECT_EQ(rotation(0, 3), 0.0);
  EXPECT_GT(topo::RelativeRotationRms(tracks, 5)(0, 3), 0.0);
}

}  // namespace
