#include "libtopo/rigid_mutual_information.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>

#include <Eigen/Dense>

#include "libtopo/order_statistics.h"
#include "kernel_density.h"
#include "kernel_rows.h"
#include "motion_arrays.h"
#include "pairwise.h"

namespace topo {
namespace {

// Steele, Lea & Flood's SplitMix64: the pairs need independence, not the Mersenne twister's
// period, which showed in the profile (with 16 384 pairs, a tenth of a sampled MI's time). Below(n): uniform in [0, n < 2^32) by Lemire's
// multiply-shift of the high 32 bits (bias below n / 2^32).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  size_t Below(size_t n) { return static_cast<size_t>(((Next() >> 32) * static_cast<std::uint64_t>(n)) >> 32); }

 private:
  std::uint64_t state_;
};

// A kind of motion's samples as the kernel sees them, one feature a column so that the squared
// distances d² of one sample from a set of others are one vectorised pass over those columns.
// Each kind provides Subset(indices) and RowSquaredDistances(k, others, d2, from = 0), d² from
// others from `from` on into others.size() - from floats, in single precision: the kernel exp(-d² / 2h²) needs d² to a relative
// 1e-7, not to an absolute one.

// Rotations: each axis as a line (unit direction w, the axis point p nearest the origin, moment
// m = p x w) and its slide term (slide / s)², s = 2 sin(theta / 2).
class AxisLines {
 public:
  // Turns that are not the identity (w >= 0, so that each is at most pi) and their half sines
  // |vec| = sin(theta / 2): with w = cos(theta / 2), the axis, its point and its slide term need
  // no trigonometry.
  AxisLines(const MotionArrays& turns, const std::vector<double>& half_sines) : f_(turns.size(), kAxisLineFeatures) {
    const size_t n = turns.size();
    // Lines are compared wherever the origin is: put it at the axes' mean nearest point, so that
    // moments and |p|² are no larger than the axes' spread and lose the least to rounding. The
    // nearest points wait in p's columns.
    NearestAxisPoints(turns, half_sines.data(), f_.col(6).data(), f_.col(7).data(), f_.col(8).data());
    std::array<double, 3> centre{0.0, 0.0, 0.0};
    for (int c = 0; c < 3; ++c) {
      for (size_t k = 0; k < n; ++k) centre[c] += f_(static_cast<Eigen::Index>(k), 6 + c);
      centre[c] /= static_cast<double>(std::max<size_t>(n, 1));
    }
    std::array<double*, kAxisLineFeatures> columns;
    for (int c = 0; c < kAxisLineFeatures; ++c) columns[c] = f_.col(c).data();
    AxisLineFeatures(turns, half_sines.data(), centre.data(), columns.data());
  }
  size_t size() const { return static_cast<size_t>(f_.rows()); }
  AxisLines Subset(const std::vector<size_t>& indices) const { return AxisLines(RowsOf(f_, indices)); }
  void RowSquaredDistances(size_t k, const AxisLines& o, float* d2, size_t from = 0) const {
    std::array<double, kAxisLineFeatures> row;
    std::array<const double*, kAxisLineFeatures> columns;
    for (int c = 0; c < kAxisLineFeatures; ++c) {
      row[c] = f_(static_cast<Eigen::Index>(k), c);
      columns[c] = o.f_.col(c).data() + from;
    }
    AxisLineSquaredDistances(columns.data(), row.data(), o.size() - from, kParallelSin2, d2);
  }
  // d² of line a[r] from line b[r], for every r.
  void PairSquaredDistances(const std::vector<size_t>& a, const std::vector<size_t>& b, Eigen::ArrayXf& d2) const {
    std::array<const double*, kAxisLineFeatures> columns;
    for (int c = 0; c < kAxisLineFeatures; ++c) columns[c] = f_.col(c).data();
    d2.resize(static_cast<Eigen::Index>(a.size()));
    AxisLinePairSquaredDistances(columns.data(), a.data(), b.data(), a.size(), kParallelSin2, d2.data());
  }

 private:
  // Below this sin² of the angle between two axes, w1.m2 + w2.m1 over |w1 x w2| is all rounding.
  static constexpr double kParallelSin2 = 1e-9;
  explicit AxisLines(Eigen::ArrayXXd features) : f_(std::move(features)) {}
  Eigen::ArrayXXd f_;
};

// Translations: K_T compares their axes by the angle between them, both ways one axis.
class ShiftAxes {
 public:
  explicit ShiftAxes(const std::vector<Eigen::Vector3d>& directions) : u_(directions.size(), 3) {
    for (size_t k = 0; k < directions.size(); ++k) u_.row(k) = directions[k].transpose().cast<float>();
  }
  size_t size() const { return static_cast<size_t>(u_.rows()); }
  ShiftAxes Subset(const std::vector<size_t>& indices) const { return ShiftAxes(RowsOf(u_, indices)); }
  void RowSquaredDistances(size_t k, const ShiftAxes& o, float* d2, size_t from = 0) const {
    const std::array<float, 3> u{u_(static_cast<Eigen::Index>(k), 0), u_(static_cast<Eigen::Index>(k), 1),
                                 u_(static_cast<Eigen::Index>(k), 2)};
    const std::array<const float*, 3> columns{o.u_.col(0).data() + from, o.u_.col(1).data() + from,
                                              o.u_.col(2).data() + from};
    AxisAngleSquared(columns.data(), u.data(), o.size() - from, d2);
  }
  void PairSquaredDistances(const std::vector<size_t>& a, const std::vector<size_t>& b, Eigen::ArrayXf& d2) const {
    const std::array<const float*, 3> columns{u_.col(0).data(), u_.col(1).data(), u_.col(2).data()};
    d2.resize(static_cast<Eigen::Index>(a.size()));
    AxisAnglePairSquared(columns.data(), a.data(), b.data(), a.size(), d2.data());
  }

 private:
  explicit ShiftAxes(Eigen::ArrayXXf directions) : u_(std::move(directions)) {}
  Eigen::ArrayXXf u_;
};

// Silverman's rule in `dims` dimensions for m samples, on the scale of the median squared
// distance between two of them: for a Gaussian of per-axis sigma, the distance between two
// samples has median sigma * sqrt(2 * median chi²_dims). The median is taken over every pair of
// up to kAllPairsUpTo samples, and beyond over kScalePairs pairs drawn at random (a fixed seed)
// from all m: independent pairs, whose median's relative scatter is about 1 / sqrt(kScalePairs)
// in d², half that (0.8 %) in h.
template <typename Samples>
double Bandwidth(const Samples& samples, int dims, double floor) {
  constexpr size_t kAllPairsUpTo = 1024, kScalePairs = 4096;
  const size_t m = samples.size();
  if (m < 2) return floor;
  float median = 0.0F;
  if (m <= kAllPairsUpTo) {
    std::vector<float> pairs(m * (m - 1) / 2);
    float* next = pairs.data();
    for (size_t t = 0; t + 1 < m; ++t) {
      samples.RowSquaredDistances(t, samples, next, t + 1);
      next += m - t - 1;
    }
    median = UpperMedian(pairs);
  } else {
    std::vector<size_t> a(kScalePairs), b(kScalePairs);
    SplitMix64 random(m);
    for (size_t k = 0; k < kScalePairs; ++k) {
      a[k] = random.Below(m);
      const size_t j = random.Below(m - 1);
      b[k] = j >= a[k] ? j + 1 : j;
    }
    Eigen::ArrayXf d2;
    samples.PairSquaredDistances(a, b, d2);
    median = UpperMedian({d2.data(), static_cast<size_t>(d2.size())});
  }
  const double chi2_median = dims == 3 ? 2.366 : 0.455;
  const double sigma = std::sqrt(median / (2.0 * chi2_median));
  return std::max(floor, sigma * std::pow(4.0 / (static_cast<double>(m) * (dims + 2.0)), 1.0 / (dims + 4.0)));
}

// The kernel exp(-d² / 2h²) / (2 pi h²)^(dims / 2) of one kind of motion, summed.
template <typename Samples>
double KindLogDensitySum(const Samples& samples, int dims, double floor, size_t n,
                         const RigidMutualInformationOptions& options) {
  if (samples.size() == 0) return 0.0;
  const double h = Bandwidth(samples, dims, floor);
  return SumLogDensity(samples, -0.5 * dims * std::log(2.0 * std::numbers::pi * h * h),
                       static_cast<float>(-1.0 / (2.0 * h * h)), n, {options.method, options.sampled});
}

// RigidMotionEntropy's estimate, of `motions` (used up) whose turns are unit quaternions of either sign
// (made w >= 0 here).
double EntropyOf(MotionArrays& motions, const PoseNoise& noise, const RigidMutualInformationOptions& options) {
  const size_t n = motions.size();
  std::vector<double> half_sine(n), shift_length(n);
  CanonicalTurns(motions, half_sine.data(), shift_length.data());
  // With w >= 0, theta = 2 atan2(|vec|, w) exceeds a < pi exactly where |vec| > sin(a / 2).
  const double least_half_sine = std::sin(0.5 * std::min(options.rotation_sigmas * noise.angle, std::numbers::pi));
  const double least_shift = options.shift_sigmas * noise.shift;
  std::vector<size_t> turned;
  std::vector<Eigen::Vector3d> shifts;
  turned.reserve(n);
  size_t identities = 0;
  for (size_t k = 0; k < n; ++k) {
    if (half_sine[k] > least_half_sine && half_sine[k] > 0.0) {
      turned.push_back(k);
    } else if (shift_length[k] > least_shift && shift_length[k] > 0.0) {
      shifts.push_back(Eigen::Vector3d(motions.tx[k], motions.ty[k], motions.tz[k]) / shift_length[k]);
    } else {
      ++identities;
    }
  }
  const bool all_turned = turned.size() == n;
  const MotionArrays turns = all_turned ? std::move(motions) : motions.Gather(turned);
  std::vector<double> half_sines;
  if (all_turned) {
    half_sines = std::move(half_sine);
  } else {
    half_sines.reserve(turned.size());
    for (const size_t k : turned) half_sines.push_back(half_sine[k]);
  }
  // Condition 4: the identities are one atom of unit weight, leave-one-out (n_I - 1) / (n - 1).
  const double nd = static_cast<double>(n), identities_d = static_cast<double>(identities);
  double log_density_sum =
      identities > 0 ? identities_d * std::log(std::max((identities_d - 1.0) / (nd - 1.0), 1.0 / nd)) : 0.0;
  log_density_sum += KindLogDensitySum(AxisLines(turns, half_sines), 3, options.min_centre_bandwidth, n, options);
  log_density_sum += KindLogDensitySum(ShiftAxes(shifts), 1, options.min_direction_bandwidth, n, options);
  const double log_theta_sum = SumLogTurnAngles(half_sines.data(), turns.w.data(), half_sines.size());
  const double jacobian = options.jacobian ? 5.0 * log_theta_sum / nd : 0.0;
  return -log_density_sum / nd + jacobian;
}

// A track's poses as unit quaternions and translations over `posed`, the frames that have one.
struct QuaternionTrack {
  explicit QuaternionTrack(const RigidTrack& track) {
    for (size_t t = 0; t < track.poses.size(); ++t) {
      if (track.poses[t]) posed.push_back(t);
    }
    poses.resize(posed.size());
    for (size_t k = 0; k < posed.size(); ++k) poses.Set(k, *track.poses[posed[k]]);
  }
  std::vector<size_t> posed;
  MotionArrays poses;
};

}  // namespace

PoseNoise RigidPoseNoise(const RigidTrack& track) {
  const auto n = static_cast<double>(track.model_points.size());
  if (n < 2) return {};
  const double sigma2 = MarkerNoiseVariance(track.rms, track.model_points.size(), track.model);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const auto& m : track.model_points) inertia += m.squaredNorm() * Eigen::Matrix3d::Identity() - m * m.transpose();
  // Rotation covariance sigma² J^-1; an axis model has no spin, whose zero inertia is left out.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  double trace_inverse = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (eig.eigenvalues()[k] > 1e-9 * eig.eigenvalues().maxCoeff()) trace_inverse += 1.0 / eig.eigenvalues()[k];
  }
  return {std::sqrt(sigma2 * trace_inverse), std::sqrt(3.0 * sigma2 / n)};
}

double SharedCentreDistanceSq(const Eigen::Isometry3d& g1, const Eigen::Isometry3d& g2) {
  MotionArrays turns = ArraysOf({g1, g2});
  std::vector<double> half_sines(2), shift_lengths(2);
  CanonicalTurns(turns, half_sines.data(), shift_lengths.data());
  const AxisLines lines(turns, half_sines);
  std::array<float, 2> d2;
  lines.RowSquaredDistances(0, lines, d2.data());
  return d2[1];
}

double RigidMotionEntropy(const std::vector<Eigen::Isometry3d>& motions, const PoseNoise& noise,
                          const RigidMutualInformationOptions& options) {
  MotionArrays arrays = ArraysOf(motions);
  return EntropyOf(arrays, noise, options);
}

Eigen::MatrixXd RigidMutualInformationMatrix(const std::vector<RigidTrack>& tracks,
                                             const RigidMutualInformationOptions& options) {
  const auto n = static_cast<int>(tracks.size());
  std::vector<PoseNoise> noise(n);
  for (int s = 0; s < n; ++s) noise[s] = RigidPoseNoise(tracks[s]);
  // Every motion below comes from quaternion products over arrays of frames: isometry products,
  // rotation matrices and an atan2 a frame took about a third of a sampled MI's time (measured
  // at tolerance 0.2), and quaternion objects a frame at a time a quarter (motion_arrays.h).
  std::vector<QuaternionTrack> poses;
  for (const auto& track : tracks) poses.emplace_back(track);
  // H(xi_j): each segment's own motion since its first posed frame, in the world (Eq. 15).
  std::vector<double> marginal(n, 0.0);
#pragma omp parallel for schedule(dynamic)
  for (int s = 0; s < n; ++s) {
    const QuaternionTrack& g = poses[s];
    if (g.posed.size() < 2) continue;
    MotionArrays motions;
    MotionsSinceFirst(g.poses, motions);
    // A motion against the first frame carries the noise of two poses.
    marginal[s] = EntropyOf(motions, {std::sqrt(2.0) * noise[s].angle, std::sqrt(2.0) * noise[s].shift}, options);
  }
  Eigen::MatrixXd mi = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  mi.diagonal().setZero();
  ForEachPairInParallel(n, [&](int i, int j) {
    const QuaternionTrack &gi = poses[i], &gj = poses[j];
    // Each track's place of each frame both posed, unless both posed the same frames.
    const bool same_frames = gi.posed == gj.posed;
    std::vector<size_t> at_i, at_j;
    for (size_t a = 0, b = 0; !same_frames && a < gi.posed.size() && b < gj.posed.size();) {
      if (gi.posed[a] < gj.posed[b]) {
        ++a;
      } else if (gj.posed[b] < gi.posed[a]) {
        ++b;
      } else {
        at_i.push_back(a++), at_j.push_back(b++);
      }
    }
    if ((same_frames ? gi.posed.size() : at_i.size()) < options.min_common_frames) return;
    // H(xi_j|i) = H(xi_{j|i}) (Eq. 11): j's pose in i's frame, g_i^-1 g_j, as a motion since
    // the first common frame (Eq. 16). It serves i given j too: that motion is this one inverted
    // and conjugated by a fixed transform, which leaves angles and every d unchanged.
    MotionArrays motions;
    if (same_frames) {
      RelativeMotionsSinceFirst(gi.poses, gj.poses, motions);
    } else {
      RelativeMotionsSinceFirst(gi.poses.Gather(at_i), gj.poses.Gather(at_j), motions);
    }
    // A relative motion since the first frame carries the noise of four poses: two segments in
    // two frames, so its standard deviation is sqrt(2) hypot(sigma_i, sigma_j).
    const PoseNoise pair{2.0 * std::hypot(noise[i].angle, noise[j].angle) / std::sqrt(2.0),
                         2.0 * std::hypot(noise[i].shift, noise[j].shift) / std::sqrt(2.0)};
    mi(i, j) = mi(j, i) = 0.5 * (marginal[i] + marginal[j]) - EntropyOf(motions, pair, options);
  });
  RankUnweighedPairsLowest(mi);
  return mi;
}

}  // namespace topo
