// Whether two groups of markers move as one rigid body or as two: the extra-sum-of-squares F test
// of nested least-squares fits. Pair spreads judge one pair of markers at a time; a body that
// barely turns against its neighbour shows instead in all its markers' residuals together, which
// is what a rigid fit of the union pools.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mocap_io/marker_recording.h"

namespace pipeline {

struct TwoBodyTest {
  double f = 0.0;             // (ΔRSS / Δdof) / (RSS₂ / dof₂)
  double between_dof = 0.0;   // Δdof: what the second body's poses add
  double within_dof = 0.0;    // dof₂: the two bodies' residual degrees of freedom
  // (f - 1) / sd(f) under one rigid body with Gaussian marker noise, sd(f)² = 2/Δdof + 2/dof₂ (the
  // F distribution's, for large degrees of freedom).
  double z = 0.0;
  size_t frames = 0;  // frames in which both groups had 3 markers, all recordings together
};

// Each recording's point holding each of `labels` (its first point of that label), SIZE_MAX where
// it has none: the `point_of` TestTwoBodies takes, marker i being labels[i].
std::vector<std::vector<size_t>> PointsOfMarkers(const std::vector<const mocap::MarkerRecording*>& recordings,
                                                 const std::vector<std::string>& labels);

// `point_of[r][i]`: recording r's point holding marker i, or SIZE_MAX where it has none. Each group
// is fitted as one rigid body (a shape shared by all recordings, a pose a frame, by generalised
// Procrustes: FitRigidPose's poses, least squares but for its Cauchy loss against swapped markers,
// the shape re-estimated as the markers' mean place), and so is their union, over the frames in
// which each group has 3 markers or more. Nullopt when a group has fewer than 3 markers, or no
// frame shows all of the union's markers (no shape to start from).
std::optional<TwoBodyTest> TestTwoBodies(const std::vector<const mocap::MarkerRecording*>& recordings,
                                         const std::vector<std::vector<size_t>>& point_of,
                                         const std::vector<size_t>& a, const std::vector<size_t>& b);

}  // namespace pipeline
