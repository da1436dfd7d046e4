#include "pipeline/two_body_test.h"

#include <cmath>
#include <limits>
#include <map>

#include "libtopo/rigid_fit.h"

namespace pipeline {
namespace {

constexpr size_t kNone = std::numeric_limits<size_t>::max();
// Rounds of re-estimating the shape from the poses (FitRigidTrack's model uses 2).
constexpr int kShapeRounds = 3;

// A frame's markers of one group: recording and frame.
struct FrameRef {
  size_t recording, frame;
};

// The least-squares fit of `group` as one rigid body over `frames`: its residual sum of squares
// and residual degrees of freedom, 3N - 6P - (3n - 6) for N marker samples in P posed frames of a
// shape of n markers (less its 6 gauge freedoms). Nullopt when no frame shows every marker.
std::optional<std::pair<double, double>> FitOneBody(const std::vector<const mocap::MarkerRecording*>& recordings,
                                                    const std::vector<std::vector<size_t>>& point_of,
                                                    const std::vector<size_t>& group,
                                                    const std::vector<FrameRef>& frames) {
  const size_t n = group.size();
  std::vector<std::optional<Eigen::Vector3d>> seen(n);
  const auto Load = [&](const FrameRef& ref) {
    const mocap::MarkerRecording& rec = *recordings[ref.recording];
    size_t present = 0;
    for (size_t k = 0; k < n; ++k) {
      const size_t p = point_of[ref.recording][group[k]];
      seen[k].reset();
      if (p != kNone && rec.Present(ref.frame, p)) {
        seen[k] = Eigen::Vector3d(rec.At(ref.frame, p, 0), rec.At(ref.frame, p, 1), rec.At(ref.frame, p, 2));
        ++present;
      }
    }
    return present;
  };
  std::vector<Eigen::Vector3d> shape;
  for (const FrameRef& ref : frames) {
    if (Load(ref) == n) {
      for (const auto& s : seen) shape.push_back(*s);
      break;
    }
  }
  if (shape.empty()) return std::nullopt;
  const topo::RigidFitOptions fit;
  double rss = 0.0, samples = 0.0, posed = 0.0;
  for (int round = 0; round <= kShapeRounds; ++round) {
    std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
    std::vector<double> count(n, 0.0);
    rss = samples = posed = 0.0;
    for (const FrameRef& ref : frames) {
      Load(ref);
      const auto pose = topo::FitRigidPose(shape, seen, fit);
      if (!pose) continue;
      ++posed;
      const Eigen::Isometry3d to_body = pose->inverse();
      for (size_t k = 0; k < n; ++k) {
        if (!seen[k]) continue;
        rss += (*pose * shape[k] - *seen[k]).squaredNorm();
        ++samples;
        sum[k] += to_body * *seen[k];
        ++count[k];
      }
    }
    if (round == kShapeRounds) break;  // the residual is of this round's shape
    for (size_t k = 0; k < n; ++k) {
      if (count[k] > 0.0) shape[k] = sum[k] / count[k];
    }
  }
  return std::pair{rss, 3.0 * samples - 6.0 * posed - (3.0 * static_cast<double>(n) - 6.0)};
}

}  // namespace

std::vector<std::vector<size_t>> PointsOfMarkers(const std::vector<const mocap::MarkerRecording*>& recordings,
                                                 const std::vector<std::string>& labels) {
  std::map<std::string, size_t> marker_of;
  for (size_t i = 0; i < labels.size(); ++i) marker_of.emplace(labels[i], i);
  std::vector<std::vector<size_t>> point_of(recordings.size(), std::vector<size_t>(labels.size(), kNone));
  for (size_t r = 0; r < recordings.size(); ++r) {
    // Backwards, so that a label's first point is the one kept.
    for (size_t p = recordings[r]->labels.size(); p-- > 0;) {
      if (const auto it = marker_of.find(recordings[r]->labels[p]); it != marker_of.end()) point_of[r][it->second] = p;
    }
  }
  return point_of;
}

std::optional<TwoBodyTest> TestTwoBodies(const std::vector<const mocap::MarkerRecording*>& recordings,
                                         const std::vector<std::vector<size_t>>& point_of,
                                         const std::vector<size_t>& a, const std::vector<size_t>& b) {
  if (a.size() < 3 || b.size() < 3) return std::nullopt;
  // The frames in which each group can be posed, so that the union's fit and the two groups' fits
  // explain the same samples.
  std::vector<FrameRef> frames;
  for (size_t r = 0; r < recordings.size(); ++r) {
    const mocap::MarkerRecording& rec = *recordings[r];
    const auto Present = [&](const std::vector<size_t>& group, size_t f) {
      size_t present = 0;
      for (size_t i : group) present += point_of[r][i] != kNone && rec.Present(f, point_of[r][i]);
      return present;
    };
    for (size_t f = 0; f < rec.NumFrames(); ++f) {
      if (Present(a, f) >= 3 && Present(b, f) >= 3) frames.push_back({r, f});
    }
  }
  std::vector<size_t> both = a;
  both.insert(both.end(), b.begin(), b.end());
  const auto one = FitOneBody(recordings, point_of, both, frames);
  const auto first = FitOneBody(recordings, point_of, a, frames);
  const auto second = FitOneBody(recordings, point_of, b, frames);
  if (!one || !first || !second) return std::nullopt;
  TwoBodyTest test;
  test.frames = frames.size();
  const double rss_two = first->first + second->first;
  test.within_dof = first->second + second->second;
  test.between_dof = one->second - test.within_dof;
  if (!(test.within_dof > 0.0 && test.between_dof > 0.0 && rss_two > 0.0)) return std::nullopt;
  test.f = ((one->first - rss_two) / test.between_dof) / (rss_two / test.within_dof);
  test.z = (test.f - 1.0) / std::sqrt(2.0 / test.between_dof + 2.0 / test.within_dof);
  return test;
}

}  // namespace pipeline
