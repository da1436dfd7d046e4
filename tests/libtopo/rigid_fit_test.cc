// 3-D rigid poses from markers: exact without noise, robust to a swapped marker, and a marker
// model re-estimated from all frames rather than taken from one noisy frame.
#include "libtopo/rigid_fit.h"

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rigid_chain.h"

namespace {

using topo_test::RandomPose;

double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

const std::vector<Eigen::Vector3d> kModel = {{60, 0, 0}, {0, 40, 0}, {-30, -20, 50}, {10, -40, -30}};

TEST(FitRigidPose, RecoversAnExactPose) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d truth = RandomPose(rng);
    std::vector<std::optional<Eigen::Vector3d>> seen;
    for (const auto& m : kModel) seen.emplace_back(truth * m);
    const auto pose = topo::FitRigidPose(kModel, seen);
    ASSERT_TRUE(pose);
    EXPECT_LT(RotationError(*pose, truth), 1e-9);
    EXPECT_LT((pose->translation() - truth.translation()).norm(), 1e-6);
  }
}

// Three markers lie in a plane: the markers' cross-covariance has a zero singular value, and the
// rotation comes from the other two alone. Near-planar layouts (the fourth marker 0.1 mm off the
// plane) are no different.
TEST(FitRigidPose, RecoversAnExactPoseFromMarkersInAPlane) {
  std::mt19937_64 rng(4);
  const std::vector<Eigen::Vector3d> three = {kModel[0], kModel[1], kModel[2]};
  const std::vector<Eigen::Vector3d> flat = {{60, 0, 0}, {0, 40, 0}, {-30, -20, 0}, {10, -40, 0.1}};
  for (const auto& model : {three, flat}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Isometry3d truth = RandomPose(rng);
      std::vector<std::optional<Eigen::Vector3d>> seen;
      for (const auto& m : model) seen.emplace_back(truth * m);
      const auto pose = topo::FitRigidPose(model, seen);
      ASSERT_TRUE(pose);
      EXPECT_NEAR(pose->linear().determinant(), 1.0, 1e-12);
      EXPECT_LT(RotationError(*pose, truth), 1e-9) << model.size() << " markers, trial " << trial;
      EXPECT_LT((pose->translation() - truth.translation()).norm(), 1e-6);
    }
  }
}

TEST(FitRigidPose, NeedsThreeMarkersOffOneLine) {
  std::vector<std::optional<Eigen::Vector3d>> two = {kModel[0], kModel[1], std::nullopt, std::nullopt};
  EXPECT_FALSE(topo::FitRigidPose(kModel, two));
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {10, 0, 0}, {25, 0, 0}};
  std::vector<std::optional<Eigen::Vector3d>> seen(line.begin(), line.end());
  EXPECT_FALSE(topo::FitRigidPose(line, seen));
}

TEST(FitRigidPose, ASwappedMarkerLosesItsPull) {
  std::vector<Eigen::Vector3d> model = kModel;
  model.push_back({-50, 30, -20});
  std::mt19937_64 rng(2);
  int good = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d truth = RandomPose(rng);
    std::vector<std::optional<Eigen::Vector3d>> seen;
    for (const auto& m : model) seen.emplace_back(truth * m);
    *seen[2] += Eigen::Vector3d(150, -80, 40);  // a marker 18 cm off, as a label swap gives
    const auto pose = topo::FitRigidPose(model, seen);
    topo::RigidFitOptions plain;
    plain.loss_scale = 1e9;  // the Cauchy loss this wide is plain least squares
    const auto unweighted = topo::FitRigidPose(model, seen, plain);
    ASSERT_TRUE(pose && unweighted);
    // Least squares turns the pose by 0.3-0.7 rad; the Cauchy loss leaves about 0.01.
    good += RotationError(*pose, truth) < 0.02 && RotationError(*unweighted, truth) > 0.2;
  }
  EXPECT_GE(good, 18);
}

// The reweighted fits stop at the Cauchy loss's minimum: no small turn or shift of the pose, in
// any direction, lowers sum_k c² log(1 + |R m_k + t - o_k|² / c²), with noisy markers and one
// swapped.
TEST(FitRigidPose, StopsAtTheCauchyLossMinimum) {
  std::vector<Eigen::Vector3d> model = kModel;
  model.push_back({-50, 30, -20});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const topo::RigidFitOptions options;
  const double c2 = options.loss_scale * options.loss_scale;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d truth = RandomPose(rng);
    std::vector<std::optional<Eigen::Vector3d>> seen;
    for (const auto& m : model) seen.emplace_back(truth * m + 2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    if (trial % 2 == 0) *seen[1] += Eigen::Vector3d(-60, 90, 30);
    const auto pose = topo::FitRigidPose(model, seen, options);
    ASSERT_TRUE(pose);
    const auto loss = [&](const Eigen::Isometry3d& p) {
      double sum = 0.0;
      for (size_t k = 0; k < model.size(); ++k) sum += c2 * std::log1p((p * model[k] - *seen[k]).squaredNorm() / c2);
      return sum;
    };
    const double at_fit = loss(*pose);
    for (int axis = 0; axis < 6; ++axis) {
      for (const double step : {-1e-4, 1e-4}) {
        Eigen::Isometry3d moved = *pose;
        if (axis < 3) {
          moved.linear() = pose->linear() * Eigen::AngleAxisd(step, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
        } else {
          moved.translation() += 10.0 * step * Eigen::Vector3d::Unit(axis - 3);
        }
        EXPECT_GE(loss(moved), at_fit - 1e-9) << trial << " " << axis << " " << step;
      }
    }
  }
}

// kModel's markers with 1 mm noise on a segment in random poses, one a frame.
struct NoisySegment {
  topo::SegmentPoints3d segment{"Thigh", kModel.size()};
  std::vector<Eigen::Isometry3d> truth;

  NoisySegment(std::uint64_t seed, int frames) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int t = 0; t < frames; ++t) {
      truth.push_back(RandomPose(rng));
      std::vector<std::optional<Eigen::Vector3d>> frame;
      for (const auto& m : kModel) frame.emplace_back(truth.back() * m + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      segment.AddFrame(frame);
    }
  }

  // Summed over frames and markers: the squared distance of where the track puts each marker
  // from its true, noiseless place.
  double SquaredError(const topo::RigidTrack& track) const {
    double sum = 0.0;
    for (size_t t = 0; t < truth.size(); ++t) {
      for (size_t k = 0; k < kModel.size(); ++k) sum += (*track.poses[t] * track.model_points[k] - truth[t] * kModel[k]).squaredNorm();
    }
    return sum;
  }
};

// Noisy markers over many frames: the re-estimated model gives better poses than the one frame's.
TEST(FitRigidTrack, ReestimatedModelBeatsTheReferenceFrame) {
  int better = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const NoisySegment noisy(seed, 200);
    // How far the fitted pose puts each marker from its true, noiseless place.
    double error[2] = {0.0, 0.0};
    for (int rounds = 0; rounds < 2; ++rounds) {
      topo::RigidFitOptions options;
      options.model_rounds = rounds == 0 ? 0 : 2;
      const topo::RigidTrack track = topo::FitRigidTrack(noisy.segment, options);
      ASSERT_EQ(track.model, topo::RigidModel::kRigid);
      error[rounds] = noisy.SquaredError(track);
    }
    // The pose itself misplaces markers by 1.5 mm² on average here; one frame's model adds as much again.
    better += error[1] < 0.8 * error[0];
  }
  EXPECT_GE(better, 18);
}

// The model re-estimated from a spread of 100 of 2 000 frames: its markers' error stays within
// the noise over sqrt(100), every frame is still posed, and the poses are as good as with all.
TEST(FitRigidTrack, AModelFromASpreadOfFramesIsAsGood) {
  int as_good = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const NoisySegment noisy(seed, 2000);
    double error[2] = {0.0, 0.0};
    for (int spread = 0; spread < 2; ++spread) {
      topo::RigidFitOptions options;
      options.model_frames = spread == 0 ? 0 : 100;
      const topo::RigidTrack track = topo::FitRigidTrack(noisy.segment, options);
      for (size_t t = 0; t < noisy.truth.size(); ++t) ASSERT_TRUE(track.poses[t]) << "frame " << t;
      error[spread] = noisy.SquaredError(track);
    }
    // The pose's own error is about 1.5 mm² a marker; a model from 100 frames adds 1/100 of the
    // noise's 3 mm², from one frame (the test above) all of it.
    as_good += error[1] < 1.03 * error[0];
  }
  EXPECT_GE(as_good, 9);
}

// One marker's coordinate off by a kilometre in one frame (a spike of the capture): that frame's
// pose still follows the other markers, and the fit rms, which every pose's noise comes from,
// stays the noise's, the spike counted as outlying. It made the rms 17 m on a 600-frame
// humanoid, and the tree wrong. Where the frame has only three markers, no pose fits them
// all and none can be told the spike: the frame is unposed.
TEST(FitRigidTrack, ASpikeNeitherMovesItsPoseNorTheNoise) {
  int good = 0, three_unposed = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    NoisySegment noisy(seed, 300);
    const size_t spiked = 100 + seed;
    (*noisy.segment.Frame(spiked)[seed % 4]).x() += 1e6;
    NoisySegment three = noisy;
    three.segment.Frame(spiked)[(seed + 1) % 4].reset();
    const double clean_rms = topo::FitRigidTrack(NoisySegment(seed, 300).segment).rms;
    const topo::RigidTrack with_three = topo::FitRigidTrack(three.segment);
    three_unposed += !with_three.poses[spiked] && with_three.outlying_frames == 1 &&
                     std::abs(with_three.rms - clean_rms) < 0.02 * clean_rms;
    const topo::RigidTrack track = topo::FitRigidTrack(noisy.segment);
    ASSERT_TRUE(track.poses[spiked]);
    // Where the spiked frame's pose puts the markers, against their true places.
    double misplaced = 0.0;
    for (size_t k = 0; k < kModel.size(); ++k) {
      const Eigen::Vector3d placed = *track.poses[spiked] * track.model_points[k];
      misplaced = std::max(misplaced, (placed - noisy.truth[spiked] * kModel[k]).norm());
    }
    good += misplaced < 8.0 && std::abs(track.rms - clean_rms) < 0.02 * clean_rms && track.outlying_samples == 1 &&
            track.outlying_frames == 0;
  }
  EXPECT_EQ(good, 20);
  EXPECT_EQ(three_unposed, 20);
}

// A label swap onto a marker nearer than the segment is large: for 60 frames one marker is seen
// 35 mm from its place (the size cut, at the segment's 60 mm, keeps it). Its offset from the pose
// jumps there and back, and those samples are left out as outlying: the rms stays the noise's.
// Kept in, they made it 2.9-4.3 times the noise's (0 of 20 seeds within 5 %). The track says
// which samples it left out, and those frames' pose noise is of the three markers left.
TEST(FitRigidTrack, ALabelSwapNearerThanTheSegmentLeavesTheNoiseAlone) {
  int good = 0, listed = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    NoisySegment noisy(seed, 600);
    const double clean_rms = topo::FitRigidTrack(noisy.segment).rms;
    const Eigen::Vector3d away = Eigen::Vector3d(20.0, -25.0, 15.0) * (35.0 / std::sqrt(20.0 * 20 + 25 * 25 + 15 * 15));
    for (size_t t = 200; t < 260; ++t) *noisy.segment.Frame(t)[seed % 4] += noisy.truth[t].linear() * away;
    const topo::RigidTrack track = topo::FitRigidTrack(noisy.segment);
    good += std::abs(track.rms - clean_rms) < 0.05 * clean_rms && track.outlying_samples >= 60 &&
            track.outlying_samples <= 70;
    size_t swapped_listed = 0;
    for (size_t t = 200; t < 260; ++t) swapped_listed += track.LeftOut(t, seed % 4);
    ASSERT_TRUE(track.pose_covariance[230] && track.pose_covariance[100]);
    const double variance_ratio =
        track.pose_covariance[230]->centroid_variance / track.pose_covariance[100]->centroid_variance;
    listed += swapped_listed >= 59 && track.left_out.size() == track.outlying_samples &&
              std::abs(variance_ratio - 4.0 / 3.0) < 1e-9 && !track.LeftOut(100, seed % 4);
  }
  EXPECT_GE(good, 19) << "of 20 seeds";
  EXPECT_GE(listed, 19) << "of 20 seeds";
}

// The same swap, 35 to 130 mm, with each partner missing in one of its frames (gaps of the
// capture): there the swapped marker is one of three and pulls the pose, and either the partner
// whose offset looks most like a glitch is not seen to say so, or the pull hides the swapped
// marker's own offset. Those frames lie between frames of the glitch and are its too: they are
// unposed (two markers hold no pose), not posed wrong. Such a pose once stood 40-60 mm off, and a
// session's skeleton carried the upper body a metre astray there; before, 10, 17 and 15 of 20
// seeds at 35, 80 and 130 mm had no pose more than 8 mm off.
TEST(FitRigidTrack, ASwappedMarkerOneOfThreeInAGapIsNotPosed) {
  for (const double distance : {35.0, 80.0, 130.0}) {
    int good = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      NoisySegment noisy(seed, 600);
      const size_t swapped = seed % 4;
      const Eigen::Vector3d away =
          Eigen::Vector3d(20.0, -25.0, 15.0) * (distance / std::sqrt(20.0 * 20 + 25 * 25 + 15 * 15));
      for (size_t t = 200; t < 260; ++t) *noisy.segment.Frame(t)[swapped] += noisy.truth[t].linear() * away;
      for (size_t p = 1; p < 4; ++p) noisy.segment.Frame(200 + 15 * p)[(swapped + p) % 4].reset();
      const topo::RigidTrack track = topo::FitRigidTrack(noisy.segment);
      double misplaced = 0.0;
      for (size_t t = 200; t < 260; ++t) {
        if (!track.poses[t]) continue;
        for (size_t k = 0; k < kModel.size(); ++k) {
          misplaced = std::max(misplaced, (*track.poses[t] * track.model_points[k] - noisy.truth[t] * kModel[k]).norm());
        }
      }
      good += misplaced < 8.0;
    }
    EXPECT_GE(good, 19) << "of 20 seeds, " << distance << " mm";
  }
}

// Frames of one segment's markers, one array for all: each frame keeps its own markers, and a
// frame of another count is refused with the segment's name.
TEST(SegmentPoints3d, KeepsEachFrameAndRefusesAFrameOfOtherMarkers) {
  topo::SegmentPoints3d segment{"Shank", 3};
  const std::array<topo::SegmentPoints3d::Point, 3> first{Eigen::Vector3d(1, 2, 3), std::nullopt, Eigen::Vector3d(4, 5, 6)};
  segment.AddFrame(first);
  const auto second = segment.AddFrame();
  EXPECT_FALSE(second[0] || second[1] || second[2]);
  second[1] = Eigen::Vector3d(7, 8, 9);
  ASSERT_EQ(segment.NumFrames(), 2u);
  EXPECT_EQ(*segment.Frame(0)[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(segment.Frame(0)[1].has_value());
  EXPECT_EQ(*segment.Frame(0)[2], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(*segment.Frame(1)[1], Eigen::Vector3d(7, 8, 9));
  const std::array<topo::SegmentPoints3d::Point, 2> short_frame{};
  try {
    segment.AddFrame(short_frame);
    ADD_FAILURE() << "a frame of 2 markers was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Shank"), std::string::npos) << e.what();
  }
  EXPECT_EQ(segment.NumFrames(), 2u);
  EXPECT_EQ(segment.NumMarkers(), 3u);
}

TEST(FitRigidTrack, TwoMarkersGetTheAxisModel) {
  topo::SegmentPoints3d segment{"Hand", 2};
  std::mt19937_64 rng(3);
  std::vector<Eigen::Isometry3d> truth;
  for (int t = 0; t < 30; ++t) {
    truth.push_back(RandomPose(rng));
    const std::array<topo::SegmentPoints3d::Point, 2> frame{truth.back() * kModel[0], truth.back() * kModel[1]};
    segment.AddFrame(frame);
  }
  const topo::RigidTrack track = topo::FitRigidTrack(segment);
  EXPECT_EQ(track.model, topo::RigidModel::kAxis);
  EXPECT_LT(track.rms, 1e-6);
  // The axis between the two markers turns as the segment does.
  const Eigen::Vector3d axis = (kModel[1] - kModel[0]).normalized();
  for (size_t t = 0; t < truth.size(); ++t) {
    const Eigen::Vector3d fitted = track.poses[t]->linear() * (track.model_points[1] - track.model_points[0]).normalized();
    EXPECT_LT((fitted - truth[t].linear() * axis).norm(), 1e-6);
  }
}

}  // namespace
