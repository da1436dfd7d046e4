#include "libtopo/rigid_groups.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include "libtopo/nearest_rotation.h"

#include "pairwise.h"

namespace topo {
namespace {

// A track's mean tr P over its posed frames (0 without covariance).
double MeanRotationNoise(const RigidTrack& track) {
  double sum = 0.0;
  size_t n = 0;
  for (const auto& c : track.pose_covariance) {
    if (!c) continue;
    sum += c->rotation.trace();
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

std::optional<PoseCovariance> CovarianceAt(const RigidTrack& track, size_t t) {
  return t < track.pose_covariance.size() ? track.pose_covariance[t] : std::nullopt;
}

}  // namespace

RelativeStillness MeasureStillness(const std::vector<RigidTrack>& tracks, size_t min_frames) {
  const auto n = static_cast<int>(tracks.size());
  RelativeStillness s;
  s.turning = s.noise_turning = s.shift = s.noise_shift = Eigen::MatrixXd::Zero(n, n);
  s.frames = Eigen::MatrixXi::Zero(n, n);
  std::vector<double> rotation_noise(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) rotation_noise[i] = MeanRotationNoise(tracks[i]);
  ForEachPairInParallel(n, [&](int i, int j) {
    const RigidTrack& a = tracks[i];
    const RigidTrack& b = tracks[j];
    const size_t end = std::min(a.poses.size(), b.poses.size());
    // Q_t = R_aᵀ R_b and x_t = R_aᵀ (t_b - t_a) of a common frame.
    const auto relative = [&](size_t t) {
      const Eigen::Matrix3d ra_t = a.poses[t]->linear().transpose();
      return std::make_pair(Eigen::Matrix3d(ra_t * b.poses[t]->linear()),
                            Eigen::Vector3d(ra_t * (b.poses[t]->translation() - a.poses[t]->translation())));
    };
    // Two passes, Q_t and x_t made afresh in each rather than kept: memory stays flat however
    // long the recording. The means first: the chordal mean rotation (the rotation nearest the
    // mean of the Q_t) and the mean x_t.
    Eigen::Matrix3d q_sum = Eigen::Matrix3d::Zero();
    Eigen::Vector3d x_mean = Eigen::Vector3d::Zero();
    size_t frames = 0;
    for (size_t t = 0; t < end; ++t) {
      if (!a.poses[t] || !b.poses[t]) continue;
      const auto [q, x] = relative(t);
      q_sum += q;
      x_mean += x;
      ++frames;
    }
    s.noise_turning(i, j) = s.noise_turning(j, i) = std::sqrt(rotation_noise[i] + rotation_noise[j]);
    if (frames < std::max<size_t>(min_frames, 1)) return;
    x_mean /= static_cast<double>(frames);
    const Eigen::Matrix3d mean_inverse = NearestRotation(q_sum).transpose();
    double angle_sq = 0.0, shift_sq = 0.0, noise_sq = 0.0;
    size_t noise_frames = 0;
    for (size_t t = 0; t < end; ++t) {
      if (!a.poses[t] || !b.poses[t]) continue;
      const auto [q, x] = relative(t);
      const double angle = Eigen::AngleAxisd(mean_inverse * q).angle();
      angle_sq += angle * angle;
      shift_sq += (x - x_mean).squaredNorm();
      const auto ca = CovarianceAt(a, t), cb = CovarianceAt(b, t);
      if (ca && cb) {
        noise_sq += ca->AtPoint(x).trace() + cb->AtPoint(Eigen::Vector3d::Zero().eval()).trace();
        ++noise_frames;
      }
    }
    s.frames(i, j) = s.frames(j, i) = static_cast<int>(frames);
    const auto f = static_cast<double>(frames);
    s.turning(i, j) = s.turning(j, i) = std::sqrt(angle_sq / f);
    s.shift(i, j) = s.shift(j, i) = std::sqrt(shift_sq / f);
    if (noise_frames > 0) {
      s.noise_shift(i, j) = s.noise_shift(j, i) = std::sqrt(noise_sq / static_cast<double>(noise_frames));
    }
  });
  return s;
}

std::vector<std::vector<int>> RigidGroups(const std::vector<RelativeStillness>& recordings, double sigmas) {
  if (recordings.empty()) return {};
  const auto n = static_cast<int>(recordings.front().turning.rows());
  // Each pair's stillness: its largest motion over noise in any recording (still below sigmas).
  Eigen::MatrixXd motion = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      double worst = -1.0;
      for (const RelativeStillness& r : recordings) {
        if (r.frames(i, j) == 0) continue;
        const double turning = r.turning(i, j) / r.noise_turning(i, j);
        const double shift = r.shift(i, j) / r.noise_shift(i, j);
        // 0/0 (no predicted noise, no motion) is NaN: never still.
        worst = std::isnan(turning) || std::isnan(shift) ? std::numeric_limits<double>::infinity()
                                                          : std::max({worst, turning, shift});
      }
      if (worst >= 0.0) motion(i, j) = motion(j, i) = worst;
    }
  }
  std::vector<std::pair<int, int>> still;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (motion(i, j) < sigmas) still.emplace_back(i, j);
    }
  }
  std::stable_sort(still.begin(), still.end(),
                   [&](const auto& a, const auto& b) { return motion(a.first, a.second) < motion(b.first, b.second); });
  std::vector<std::vector<int>> groups(n);
  std::vector<int> group_of(n);
  for (int i = 0; i < n; ++i) {
    groups[i] = {i};
    group_of[i] = i;
  }
  for (const auto& [i, j] : still) {
    const int gi = group_of[i], gj = group_of[j];
    if (gi == gj) continue;
    const bool all_still = std::all_of(groups[gi].begin(), groups[gi].end(), [&](int a) {
      return std::all_of(groups[gj].begin(), groups[gj].end(), [&](int b) { return motion(a, b) < sigmas; });
    });
    if (!all_still) continue;
    for (const int b : groups[gj]) group_of[b] = gi;
    groups[gi].insert(groups[gi].end(), groups[gj].begin(), groups[gj].end());
    groups[gj].clear();
  }
  std::vector<std::vector<int>> result;
  for (auto& g : groups) {
    if (g.size() < 2) continue;
    std::sort(g.begin(), g.end());
    result.push_back(std::move(g));
  }
  std::sort(result.begin(), result.end());
  return result;
}

}  // namespace topo
