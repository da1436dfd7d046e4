#include "pipeline/two_body_test.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "libtopo/order_statistics.h"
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

// Samples left out of every fit: (recording, frame, marker).
using LeftOut = std::set<std::tuple<size_t, size_t, size_t>>;

struct BodyFit {
  double rss = 0.0, dof = 0.0;
  LeftOut outlying;      // with trim: samples farther from their pose than kOutlyingMedians median residuals
  bool trimmed = false;  // some sample was left out in some round
};

// The least-squares fit of `group` as one rigid body over `frames`, the samples of `left_out`
// missing, and with `trim` those its own residuals call glitches (BodyFit::outlying): its
// residual sum of squares and residual degrees of freedom, 3N - 6P - (3n - 6) for N marker
// samples in P posed frames of a shape of n markers (less its 6 gauge freedoms). Nullopt when no
// frame shows every marker.
std::optional<BodyFit> FitOneBody(const std::vector<const mocap::MarkerRecording*>& recordings,
                                  const std::vector<std::vector<size_t>>& point_of, const std::vector<size_t>& group,
                                  const std::vector<FrameRef>& frames, const LeftOut& left_out, bool trim) {
  const size_t n = group.size();
  std::vector<std::optional<Eigen::Vector3d>> seen(n);
  const auto Load = [&](size_t at, std::vector<std::optional<Eigen::Vector3d>>& out) {
    const FrameRef& ref = frames[at];
    const mocap::MarkerRecording& rec = *recordings[ref.recording];
    size_t present = 0;
    for (size_t k = 0; k < n; ++k) {
      const size_t p = point_of[ref.recording][group[k]];
      out[k].reset();
      if (p != kNone && rec.Present(ref.frame, p) && !left_out.count({ref.recording, ref.frame, group[k]})) {
        out[k] = Eigen::Vector3d(rec.At(ref.frame, p, 0), rec.At(ref.frame, p, 1), rec.At(ref.frame, p, 2));
        ++present;
      }
    }
    return present;
  };
  std::vector<Eigen::Vector3d> shape;
  for (size_t at = 0; at < frames.size() && shape.empty(); ++at) {
    if (Load(at, seen) == n) {
      for (const auto& s : seen) shape.push_back(*s);
    }
  }
  if (shape.empty()) return std::nullopt;
  const topo::RigidFitOptions fit;
  BodyFit body;
  double samples = 0.0, posed = 0.0;
  // With trim, residuals beyond kOutlyingMedians times their median about the first shape (one
  // frame's markers, which no glitch elsewhere has moved) are glitches, not noise: left out of
  // the shape's rounds and of the residual sum. Round 0 then only finds that cut.
  constexpr double kOutlyingMedians = 5.0;
  double cut = std::numeric_limits<double>::infinity();
  std::vector<double> residuals;
  std::vector<std::optional<Eigen::Isometry3d>> poses(frames.size());
  for (int round = trim ? -1 : 0; round <= kShapeRounds; ++round) {
    std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
    std::vector<double> count(n, 0.0);
    body.rss = samples = posed = 0.0;
    residuals.clear();
    // The frames' poses in parallel (over 100 000 frames the fits took a minute), then summed in
    // frame order, so that the sums do not depend on the threads.
#pragma omp parallel
    {
      std::vector<std::optional<Eigen::Vector3d>> markers(n);
#pragma omp for schedule(static)
      for (std::ptrdiff_t at = 0; at < static_cast<std::ptrdiff_t>(frames.size()); ++at) {
        Load(static_cast<size_t>(at), markers);
        poses[static_cast<size_t>(at)] = topo::FitRigidPose(shape, markers, fit);
      }
    }
    for (size_t at = 0; at < frames.size(); ++at) {
      Load(at, seen);
      const auto& pose = poses[at];
      if (!pose) continue;
      ++posed;
      const Eigen::Isometry3d to_body = pose->inverse();
      for (size_t k = 0; k < n; ++k) {
        if (!seen[k]) continue;
        const double r = (*pose * shape[k] - *seen[k]).norm();
        residuals.push_back(r);
        if (r > cut) {
          body.trimmed = true;
          if (round == kShapeRounds) body.outlying.insert({frames[at].recording, frames[at].frame, group[k]});
          continue;
        }
        body.rss += r * r;
        ++samples;
        sum[k] += to_body * *seen[k];
        ++count[k];
      }
    }
    if (round < 0) {
      cut = kOutlyingMedians * topo::SelectUpperMedian(residuals);
      continue;
    }
    if (round == kShapeRounds) break;  // the residual is of this round's shape
    for (size_t k = 0; k < n; ++k) {
      if (count[k] > 0.0) shape[k] = sum[k] / count[k];
    }
  }
  body.dof = 3.0 * samples - 6.0 * posed - (3.0 * static_cast<double>(n) - 6.0);
  return body;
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
  const auto Frames = [&](const LeftOut& left_out) {
    std::vector<FrameRef> frames;
    for (size_t r = 0; r < recordings.size(); ++r) {
      const mocap::MarkerRecording& rec = *recordings[r];
      const auto Present = [&](const std::vector<size_t>& group, size_t f) {
        size_t present = 0;
        for (size_t i : group) {
          present += point_of[r][i] != kNone && rec.Present(f, point_of[r][i]) && !left_out.count({r, f, i});
        }
        return present;
      };
      for (size_t f = 0; f < rec.NumFrames(); ++f) {
        if (Present(a, f) >= 3 && Present(b, f) >= 3) frames.push_back({r, f});
      }
    }
    return frames;
  };
  std::vector<size_t> both = a;
  both.insert(both.end(), b.begin(), b.end());
  // A glitch (a spike, a swap) is no Gaussian noise and would own the residuals of both models:
  // the samples either body's own fit leaves out are left out of all three fits, which then
  // explain the same samples.
  std::vector<FrameRef> frames = Frames({});
  const auto first_pass = FitOneBody(recordings, point_of, a, frames, {}, true);
  const auto second_pass = FitOneBody(recordings, point_of, b, frames, {}, true);
  if (!first_pass || !second_pass) return std::nullopt;
  LeftOut left_out = first_pass->outlying;
  left_out.insert(second_pass->outlying.begin(), second_pass->outlying.end());
  if (!left_out.empty()) frames = Frames(left_out);
  const auto one = FitOneBody(recordings, point_of, both, frames, left_out, false);
  // A trim that left nothing out in any round is the untrimmed fit (its first round only finds
  // the cut).
  const auto first = left_out.empty() && !first_pass->trimmed
                         ? first_pass
                         : FitOneBody(recordings, point_of, a, frames, left_out, false);
  const auto second = left_out.empty() && !second_pass->trimmed
                          ? second_pass
                          : FitOneBody(recordings, point_of, b, frames, left_out, false);
  if (!one || !first || !second) return std::nullopt;
  TwoBodyTest test;
  test.frames = frames.size();
  const double rss_two = first->rss + second->rss;
  test.within_dof = first->dof + second->dof;
  test.between_dof = one->dof - test.within_dof;
  if (!(test.within_dof > 0.0 && test.between_dof > 0.0 && rss_two > 0.0)) return std::nullopt;
  test.f = ((one->rss - rss_two) / test.between_dof) / (rss_two / test.within_dof);
  test.z = (test.f - 1.0) / std::sqrt(2.0 / test.between_dof + 2.0 / test.within_dof);
  return test;
}

}  // namespace pipeline
