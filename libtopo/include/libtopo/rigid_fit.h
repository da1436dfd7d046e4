// 3-D rigid poses of segments from their labelled markers: the step beyond the paper's 2-D SPM
// for motion capture, where markers are measured in 3-D.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace topo {

// One segment's markers over a recording: Frame(t)[k] is marker k in frame t, none where it is
// not seen. Every frame has the segment's NumMarkers() markers, all frames in one array: a frame
// a vector of its own was a heap block a segment and frame, 1.5 million of them over 100 000
// frames of 15 segments, most of the solve's allocations that grew with the frames (issue #14).
class SegmentPoints3d {
 public:
  using Point = std::optional<Eigen::Vector3d>;
  SegmentPoints3d() = default;
  SegmentPoints3d(std::string name, size_t markers) : name(std::move(name)), markers_(markers) {}

  std::string name;
  size_t NumMarkers() const { return markers_; }
  size_t NumFrames() const { return frames_; }
  std::span<const Point> Frame(size_t t) const { return {points_.data() + t * markers_, markers_}; }
  std::span<Point> Frame(size_t t) { return {points_.data() + t * markers_, markers_}; }
  // Appends a frame in which no marker is seen, and returns it.
  std::span<Point> AddFrame() {
    points_.resize(points_.size() + markers_);
    return Frame(frames_++);
  }
  // Appends a frame of `points`; throws std::invalid_argument unless they are NumMarkers().
  void AddFrame(std::span<const Point> points);
  void Reserve(size_t frames) { points_.reserve(frames * markers_); }

 private:
  size_t markers_ = 0, frames_ = 0;
  std::vector<Point> points_;  // frame t's markers at [t * markers_, (t + 1) * markers_)
};

enum class RigidModel {
  kRigid,  // 3 or more markers: a full rotation and translation
  kAxis,   // 2 markers: the rotation that swings the marker axis, no spin about it
};
const char* ToString(RigidModel model);

// What marker noise does to one frame's fitted pose, to first order: least squares over n
// markers with isotropic noise of variance sigma² moves their centroid by sigma²/n per axis and
// turns the segment about it with covariance sigma² J⁻¹ (J: the markers' inertia about their
// centroid), the two uncorrelated. In the segment's frame.
struct PoseCovariance {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the markers fitted that frame
  double centroid_variance = 0.0;                      // per axis
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();  // of the rotation vector, rad²
  // The covariance of where the pose puts point q (segment frame): sigma²/n I + [d]x sigma² J⁻¹
  // [d]xᵀ with d = q - centroid. A template, for Ceres' automatic derivatives.
  template <typename T>
  Eigen::Matrix<T, 3, 3> AtPoint(const Eigen::Matrix<T, 3, 1>& q) const {
    const Eigen::Matrix<T, 3, 1> d = q - centroid.cast<T>();
    Eigen::Matrix<T, 3, 3> cross;
    cross << T(0), -d.z(), d.y(), d.z(), T(0), -d.x(), -d.y(), d.x(), T(0);
    return T(centroid_variance) * Eigen::Matrix<T, 3, 3>::Identity() + cross * rotation.cast<T>() * cross.transpose();
  }
};

struct RigidTrack {
  std::string name;
  RigidModel model = RigidModel::kRigid;
  // Segment frame -> world, one a frame; nullopt where too few markers were present. The
  // segment's frame has its origin at its markers' centroid in the reference frame.
  std::vector<std::optional<Eigen::Isometry3d>> poses;
  std::vector<Eigen::Vector3d> model_points;  // the markers in the segment's frame
  // Root mean square marker residual over all posed frames, of the samples within the segment's
  // size (its markers' farthest distance from their centroid, at least
  // RigidFitOptions::loss_scale) and not glitches. Those beyond (spikes, ghosts, markers of
  // another segment) and the glitches are counted in outlying_samples, and a frame left with
  // fewer other markers than its model needs is unposed, counted in outlying_frames. Infinite,
  // none outlying, where not fitted to markers.
  double rms = 0.0;
  size_t outlying_samples = 0, outlying_frames = 0;
  // The samples of posed frames that rms leaves out (outlying, or glitches: FitRigidTrack), as
  // (frame, marker) in frame order. What is measured later on the segment's markers (a trial's
  // figures, the skeleton's motion, the poses' noise) leaves out the same.
  std::vector<std::pair<std::size_t, std::size_t>> left_out;
  bool LeftOut(std::size_t frame, std::size_t marker) const {
    return std::binary_search(left_out.begin(), left_out.end(), std::pair{frame, marker});
  }
  // Each frame's pose noise, with sigma² from `rms`; empty where not fitted from markers (known
  // motion, the axis model), nullopt in frames without a pose.
  std::vector<std::optional<PoseCovariance>> pose_covariance;
};

struct RigidFitOptions {
  // Cauchy loss scale (length units) of the robust refinement: a swapped marker loses its pull.
  double loss_scale = 10.0;
  // Rounds of re-estimating the marker model from all fitted frames (0: the reference frame's
  // markers as they were seen).
  int model_rounds = 2;
  // Frames those rounds pose and average over, evenly spread (0: all). The model's error then
  // falls as the marker noise over sqrt(model_frames), 1/45 of it at 2 000, while the rounds cost
  // the same however long the recording: over 100 000 frames they were two thirds of the pose
  // fits, the largest part of skeleton's time (issue #14).
  size_t model_frames = 2000;
};

// Per-coordinate marker noise variance from a fit's rms marker residual over n markers: the
// residual keeps 3n - 6 of the 3n coordinates' degrees of freedom (3n - 5 for an axis).
double MarkerNoiseVariance(double rms, size_t markers, RigidModel model);

// The pose from a model and the markers present: closed-form least squares (Kabsch), then the
// Cauchy loss's minimum by reweighted Kabsch fits. Needs 3 markers not on one line; nullopt
// otherwise.
std::optional<Eigen::Isometry3d> FitRigidPose(const std::vector<Eigen::Vector3d>& model,
                                              const std::vector<std::optional<Eigen::Vector3d>>& observed,
                                              const RigidFitOptions& options = {});

// Fits every frame of a segment. The model starts as the frame with the most markers present and
// is then re-estimated as each marker's mean place in the segment's frame; it is centred on its
// markers. Segments with 2 markers get the kAxis model; with fewer, no poses. Samples farther
// from their pose than the segment is large are outlying (RigidTrack::rms).
RigidTrack FitRigidTrack(const SegmentPoints3d& segment, const RigidFitOptions& options = {});

}  // namespace topo
