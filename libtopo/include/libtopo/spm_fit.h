// Fitting an SPM pose to labelled 2-D points (Taycher et al. 2002, Section 6: "segment poses
// re-estimated from the feature point coordinates").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "libtopo/pose_track.h"
#include "libtopo/spm.h"

namespace topo {

struct SpmFitOptions {
  // Scale of the Cauchy loss, in the points' length units: residuals well beyond it (a swapped
  // or mislabelled point) lose their pull on the pose. About twice the point noise.
  double loss_scale = 2.0;
  int max_iterations = 500;
};

struct SpmFitResult {
  Spm pose;
  double rms = 0.0;  // root mean square residual over the points used
  int num_points = 0;
};

// The SPM M minimising sum_k rho(|M model_k - observed_k|^2) over the points observed (rho the
// Cauchy loss of scale loss_scale), by iteratively reweighted least squares (at most
// max_iterations steps, each in closed form) from the closed-form least-squares similarity.
// Needs at least 2 points; nullopt with fewer.
std::optional<SpmFitResult> FitSpm(const std::vector<Eigen::Vector2d>& model,
                                   const std::vector<std::optional<Eigen::Vector2d>>& observed,
                                   const SpmFitOptions& options = {});

// The closed-form least-squares similarity (complex linear regression): the initial guess.
// Needs at least 2 points, not all at one place.
std::optional<Spm> FitSimilarityClosedForm(
    const std::vector<Eigen::Vector2d>& model,
    const std::vector<std::optional<Eigen::Vector2d>>& observed);

// One segment's labelled points over a recording: frames[t][k] is point k in frame t.
struct SegmentPoints2d {
  std::string name;
  std::vector<std::vector<std::optional<Eigen::Vector2d>>> frames;
};

// Fits a pose to every frame of a segment. The model shape is the frame with the most points
// present, centred on their centroid (points absent there are not used). The noise figures of
// the track come from the pooled fit residuals.
PoseTrack FitPoseTrack(const SegmentPoints2d& segment, const SpmFitOptions& options = {});

}  // namespace topo
