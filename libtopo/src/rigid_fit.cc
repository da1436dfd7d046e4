#include "libtopo/rigid_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "libtopo/marker_jumps.h"

namespace topo {
namespace {

// Weighted least-squares rotation and translation taking `model` onto `observed` (Kabsch /
// Umeyama without scale): minimises sum_k w_k |R m_k + t - o_k|². With H = sum_k w_k (o_k - ō)
// (m_k - m̄)ᵀ = U S Vᵀ, the proper rotation R = U diag(1, 1, det(U Vᵀ)) Vᵀ takes v_1 to u_1 and
// v_2 to u_2, hence v_1 x v_2 to u_1 x u_2: only the two largest singular directions are needed,
// v_i from the eigenvectors of HᵀH and u_i = H v_i / s_i. A symmetric 3x3 eigensolver does this
// in half the time of a 3x3 SVD, which was a sixth of skeleton's time (issue #14).
std::optional<Eigen::Isometry3d> Kabsch(const std::vector<Eigen::Vector3d>& model,
                                        const std::vector<Eigen::Vector3d>& observed,
                                        const std::vector<double>& weight) {
  double total = 0.0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero(), oc = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < model.size(); ++k) {
    total += weight[k];
    mc += weight[k] * model[k];
    oc += weight[k] * observed[k];
  }
  mc /= total;
  oc /= total;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < model.size(); ++k) h += weight[k] * (observed[k] - oc) * (model[k] - mc).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(h.transpose() * h);  // ascending
  // Three markers on one line leave a rotation about it free. The eigenvalues are s_i², exact to
  // about 1e-16 s_1², so a line shows as s_2 below 1e-6 s_1, not below the precision of an SVD.
  if (!(eigen.eigenvalues()[1] > 1e-12 * std::max(1.0, eigen.eigenvalues()[2]))) return std::nullopt;
  const Eigen::Vector3d v1 = eigen.eigenvectors().col(2);
  const Eigen::Vector3d v2 = (eigen.eigenvectors().col(1) - v1.dot(eigen.eigenvectors().col(1)) * v1).normalized();
  const Eigen::Vector3d u1 = (h * v1).normalized();
  Eigen::Vector3d u2 = h * v2;
  u2 = (u2 - u1.dot(u2) * u1).normalized();
  Eigen::Matrix3d u, v;
  u << u1, u2, u1.cross(u2);
  v << v1, v2, v1.cross(v2);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = u * v.transpose();
  pose.translation() = oc - pose.linear() * mc;
  return pose;
}

}  // namespace

const char* ToString(RigidModel model) { return model == RigidModel::kRigid ? "rigid" : "axis"; }

double MarkerNoiseVariance(double rms, size_t markers, RigidModel model) {
  const auto n = static_cast<double>(markers);
  const double dof = std::max(1.0, 3.0 * n - (model == RigidModel::kRigid ? 6.0 : 5.0));
  return rms * rms * n / dof;
}

std::optional<Eigen::Isometry3d> FitRigidPose(const std::vector<Eigen::Vector3d>& model,
                                              const std::vector<std::optional<Eigen::Vector3d>>& observed,
                                              const RigidFitOptions& options) {
  // Called for every segment and frame: the markers present go to buffers each thread keeps, so
  // that no call allocates once they have grown to the segment's size.
  thread_local std::vector<Eigen::Vector3d> m, o;
  thread_local std::vector<double> weight;
  m.clear();
  o.clear();
  for (size_t k = 0; k < model.size(); ++k) {
    if (observed[k]) {
      m.push_back(model[k]);
      o.push_back(*observed[k]);
    }
  }
  if (m.size() < 3) return std::nullopt;
  weight.assign(m.size(), 1.0);
  std::optional<Eigen::Isometry3d> pose = Kabsch(m, o, weight);
  if (!pose || m.size() == 3) return pose;  // three markers: the fit is exact, no outlier to find
  // The Cauchy loss rho(s) = c² log(1 + s / c²) of each marker's squared residual s, minimised by
  // iteratively reweighted least squares: each round is the weighted Kabsch with w = rho'(s) =
  // 1 / (1 + s / c²), which never raises the loss (rho is concave in s) and reaches its minimum
  // in a few rounds. The same minimum as a general solver's, at a fraction of its cost: the pose
  // fits were over half of skeleton's time with Ceres (issue #14).
  const double c2 = options.loss_scale * options.loss_scale;
  for (int round = 0; round < 50; ++round) {
    for (size_t k = 0; k < m.size(); ++k) weight[k] = 1.0 / (1.0 + (*pose * m[k] - o[k]).squaredNorm() / c2);
    const std::optional<Eigen::Isometry3d> next = Kabsch(m, o, weight);
    if (!next) break;
    double moved = 0.0;
    for (const Eigen::Vector3d& p : m) moved = std::max(moved, (*next * p - *pose * p).squaredNorm());
    pose = next;
    // Moved under 1e-5 of the loss scale (0.1 µm at 10 mm), far below any marker noise. Tighter
    // costs two more rounds a fit on average (5.3 eigensolves a fit instead of 3.5).
    if (moved < 1e-10 * c2) break;
  }
  return pose;
}

namespace {

// One frame's pose from the markers present: the model's rigid pose, or with 2 markers the swing
// that turns the model axis onto the observed one, about their midpoint (the spin about the axis
// is not observable and is left at zero).
std::optional<Eigen::Isometry3d> FitFramePose(const RigidTrack& track,
                                              const std::vector<std::optional<Eigen::Vector3d>>& observed,
                                              const RigidFitOptions& options) {
  if (track.model == RigidModel::kRigid) return FitRigidPose(track.model_points, observed, options);
  size_t a = 0, b = 0, found = 0;
  for (size_t k = 0; k < observed.size(); ++k) {
    if (observed[k]) (found++ == 0 ? a : b) = k;
  }
  if (found != 2) return std::nullopt;
  const Eigen::Vector3d model_axis = track.model_points[b] - track.model_points[a];
  const Eigen::Vector3d seen_axis = *observed[b] - *observed[a];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(model_axis, seen_axis).toRotationMatrix();
  pose.translation() = 0.5 * (*observed[a] + *observed[b]) -
                       pose.linear() * (0.5 * (track.model_points[a] + track.model_points[b]));
  return pose;
}

// The markers seen in frame t that belong to the model, into `observed` (its size that of
// in_model), which callers reuse from frame to frame.
void ModelMarkers(const SegmentPoints3d& segment, size_t t, const std::vector<bool>& in_model,
                  std::vector<std::optional<Eigen::Vector3d>>& observed) {
  observed.assign(in_model.size(), std::nullopt);
  const auto seen = segment.Frame(t);
  for (size_t k = 0; k < in_model.size() && k < seen.size(); ++k) {
    if (in_model[k]) observed[k] = seen[k];
  }
}

// The mean of the model points of the markers in the model.
Eigen::Vector3d ModelCentroid(const std::vector<Eigen::Vector3d>& points, const std::vector<bool>& in_model) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  size_t in = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    if (in_model[k]) {
      centroid += points[k];
      ++in;
    }
  }
  return centroid / static_cast<double>(in);
}

// A glitch the segment-size cut below keeps: a marker swapped onto one nearer than the segment
// is large (a thorax marker onto the head's, 13 cm off, made the thorax's rms 1.2 -> 15 mm and
// its joint with the pelvis undetermined). It begins and ends with a jump (JumpCounts) of the
// marker's offset from where its pose puts it, which steps by the noise alone from frame to
// frame. Between its jumps the offset runs in pieces; a piece whose mean offset is more than
// kGlitchLevels times the longest piece's, and more than half a jump's least distance above it,
// is a glitch while it lasts (GlitchPieces: unless such pieces would be more than a quarter of
// the marker's samples). Skin that slides over bone moves smoothly and makes no jump.
constexpr double kGlitchLevels = 3.0;

// A piece of a marker's offset from its pose between jumps: its frames and their offsets summed.
struct OffsetPiece {
  double sum = 0.0;
  size_t frames = 0;
  double Mean() const { return sum / static_cast<double>(frames); }
};

// The pieces of marker k's samples in `residuals` (frame_begin, marker_of: each residual's frame
// and marker; infinite: left out) that are a glitch, as a mask over the residuals, and how far
// the worst glitch stands above its bound (0: none).
double GlitchOf(const RigidTrack& track, const SegmentPoints3d& segment, size_t k, const std::vector<double>& residuals,
                const std::vector<size_t>& frame_begin, const std::vector<std::uint32_t>& marker_of, std::vector<char>& mask) {
  const size_t frames = segment.NumFrames();
  // The offset steps by noise alone, whose 3-D norm passes 8 times its median about once in
  // 10^20 steps: a tighter bound than a moving marker's own.
  JumpOptions jumps;
  jumps.steps = 8.0;
  // Per frame, a buffer each thread keeps (every marker of every segment comes here).
  thread_local std::vector<Eigen::Vector3d> offset;
  thread_local std::vector<size_t> sample;  // frame -> k's residual, or none
  thread_local std::vector<std::uint32_t> piece_of;
  offset.resize(frames);
  sample.assign(frames, residuals.size());
  for (size_t t = 0; t < frames; ++t) {
    for (size_t i = frame_begin[t]; i < frame_begin[t + 1]; ++i) {
      if (marker_of[i] != k || std::isinf(residuals[i])) continue;
      sample[t] = i;
      offset[t] = *segment.Frame(t)[k] - *track.poses[t] * track.model_points[k];
    }
  }
  const auto seen = [&](size_t t) { return sample[t] < residuals.size(); };
  JumpCounts(frames, [&](size_t t) { return seen(t) ? &offset[t] : nullptr; }, piece_of, jumps);
  if (piece_of.empty() || piece_of.back() == 0) return 0.0;
  thread_local std::vector<OffsetPiece> pieces;
  pieces.assign(piece_of.back() + 1, {});
  for (size_t t = 0; t < frames; ++t) {
    if (!seen(t)) continue;
    pieces[piece_of[t]].sum += offset[t].norm();
    ++pieces[piece_of[t]].frames;
  }
  const auto Bound = [&](double level) { return std::max(kGlitchLevels * level, level + 0.5 * jumps.min_distance); };
  thread_local std::vector<char> glitch;
  const std::optional<double> level =
      GlitchPieces(pieces, [&](double mean, double longest) { return mean > Bound(longest); }, glitch);
  if (!level) return 0.0;
  double worst = 0.0;
  for (size_t c = 0; c < pieces.size(); ++c) {
    if (glitch[c]) worst = std::max(worst, pieces[c].Mean() / Bound(*level));
  }
  mask.assign(residuals.size(), 0);
  for (size_t t = 0; t < frames; ++t) {
    if (seen(t) && glitch[piece_of[t]]) mask[sample[t]] = 1;
  }
  return worst;
}

// Sets the residuals of glitches beyond any cut, one marker at a time. A glitch pulls its frame's
// pose, and with it its partners' offsets, which then jump too (on four markers a partner's can
// jump where the glitch's own hardly does): in the frames of a piece that looks like a glitch,
// the marker left out is the one without which the others fit best. Those frames are posed
// again without it before the next is judged.
void LeaveOutGlitches(RigidTrack& track, const SegmentPoints3d& segment, const std::vector<bool>& in_model,
                      const RigidFitOptions& options, std::vector<double>& residuals,
                      const std::vector<size_t>& frame_begin, const std::vector<std::uint32_t>& marker_of) {
  const size_t frames = segment.NumFrames();
  std::vector<char> mask;
  std::vector<std::optional<Eigen::Vector3d>> observed;
  // The frames a candidate touches posed again without its samples: their new poses (none where
  // too few markers are left: the count in FitRigidTrack unposes the frame), their samples' new
  // residuals (the candidate's infinite), and the rms of the finite ones.
  struct Refit {
    std::vector<std::pair<size_t, Eigen::Isometry3d>> poses;
    std::vector<std::pair<size_t, double>> residuals;
    double rms = 0.0;
  };
  const auto Repose = [&](const std::vector<char>& left_out, Refit& refit) {
    refit.poses.clear();
    refit.residuals.clear();
    double sum_sq = 0.0;
    size_t count = 0;
    for (size_t t = 0; t < frames; ++t) {
      bool touched = false;
      for (size_t i = frame_begin[t]; i < frame_begin[t + 1]; ++i) touched |= left_out[i] != 0;
      if (!touched) continue;
      ModelMarkers(segment, t, in_model, observed);
      for (size_t i = frame_begin[t]; i < frame_begin[t + 1]; ++i) {
        if (left_out[i] || std::isinf(residuals[i])) observed[marker_of[i]].reset();
        if (left_out[i]) refit.residuals.emplace_back(i, std::numeric_limits<double>::infinity());
      }
      const std::optional<Eigen::Isometry3d> pose = FitFramePose(track, observed, options);
      if (!pose) continue;
      refit.poses.emplace_back(t, *pose);
      for (size_t i = frame_begin[t]; i < frame_begin[t + 1]; ++i) {
        if (!observed[marker_of[i]]) continue;
        const double r = (*pose * track.model_points[marker_of[i]] - *observed[marker_of[i]]).norm();
        refit.residuals.emplace_back(i, r);
        sum_sq += r * r;
        ++count;
      }
    }
    refit.rms = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0;
  };
  Refit refit, best_refit;
  std::vector<char> candidate, worst_mask;
  for (size_t round = 0; round < in_model.size(); ++round) {
    // The marker whose offset looks most like a glitch: its pieces' frames.
    double worst = 0.0;
    for (size_t k = 0; k < in_model.size(); ++k) {
      if (!in_model[k]) continue;
      if (const double excess = GlitchOf(track, segment, k, residuals, frame_begin, marker_of, mask); excess > worst) {
        worst = excess;
        worst_mask.swap(mask);
      }
    }
    if (worst == 0.0) return;
    std::vector<char> in_glitch(frames, 0);
    for (size_t t = 0; t < frames; ++t) {
      for (size_t i = frame_begin[t]; i < frame_begin[t + 1]; ++i) in_glitch[t] |= worst_mask[i];
    }
    // A glitch does not pause for a few frames: the frames between two of its frames at most
    // JumpOptions::reach apart are its too. The pieces miss them where that marker is not seen (a
    // gap of the capture), or where, as one of three, its pull on the pose hides its offset;
    // then the pose stood 40-60 mm off, and later rounds cannot find it, since a jump is judged
    // only within reach frames of the marker's last sample kept.
    for (size_t t = 0, last = frames; t < frames; ++t) {
      if (!in_glitch[t]) continue;
      if (last < t && t - last <= JumpOptions{}.reach + 1) {
        std::fill(in_glitch.begin() + static_cast<std::ptrdiff_t>(last) + 1,
                  in_glitch.begin() + static_cast<std::ptrdiff_t>(t), 1);
      }
      last = t;
    }
    // In those frames, each marker in turn left out.
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < in_model.size(); ++j) {
      if (!in_model[j]) continue;
      candidate.assign(residuals.size(), 0);
      for (size_t t = 0; t < frames; ++t) {
        for (size_t i = frame_begin[t]; i < frame_begin[t + 1] && in_glitch[t]; ++i) {
          candidate[i] = marker_of[i] == j && !std::isinf(residuals[i]);
        }
      }
      Repose(candidate, refit);
      if (refit.rms < best) {
        best = refit.rms;
        std::swap(best_refit, refit);
      }
    }
    if (!std::isfinite(best)) return;
    for (const auto& [i, r] : best_refit.residuals) residuals[i] = r;
    for (const auto& [t, pose] : best_refit.poses) track.poses[t] = pose;
  }
}

}  // namespace

void SegmentPoints3d::AddFrame(std::span<const Point> points) {
  if (points.size() != markers_) {
    throw std::invalid_argument("segment " + name + ": a frame of " + std::to_string(points.size()) +
                                " markers, where it has " + std::to_string(markers_));
  }
  points_.insert(points_.end(), points.begin(), points.end());
  ++frames_;
}

RigidTrack FitRigidTrack(const SegmentPoints3d& segment, const RigidFitOptions& options) {
  RigidTrack track;
  track.name = segment.name;
  track.poses.resize(segment.NumFrames());
  size_t reference = 0, most = 0;
  for (size_t t = 0; t < segment.NumFrames(); ++t) {
    size_t present = 0;
    for (const auto& p : segment.Frame(t)) present += p.has_value();
    if (present > most) {
      most = present;
      reference = t;
    }
  }
  if (most < 2) return track;
  const auto ref = segment.Frame(reference);
  std::vector<bool> in_model(ref.size());
  track.model_points.assign(ref.size(), Eigen::Vector3d::Zero());
  for (size_t k = 0; k < ref.size(); ++k) {
    in_model[k] = ref[k].has_value();
    if (ref[k]) track.model_points[k] = *ref[k];
  }
  track.model = most >= 3 ? RigidModel::kRigid : RigidModel::kAxis;
  // The first model is one frame's markers, noise and all; every pose fitted to it inherits that
  // frame's noise as a fixed error. Each round re-estimates the model as the markers' mean place
  // in the segment's frame over all posed frames (generalised Procrustes), which averages it out.
  // The re-estimating rounds pose an even spread of at most model_frames frames; only the last
  // poses them all.
  std::vector<size_t> spread;
  const size_t frames = segment.NumFrames();
  const size_t stride = options.model_frames > 0 ? (frames + options.model_frames - 1) / options.model_frames : 1;
  for (size_t t = 0; t < frames; t += stride) spread.push_back(t);
  std::vector<std::optional<Eigen::Vector3d>> observed;
  for (int round = 0; round <= options.model_rounds; ++round) {
    const Eigen::Vector3d centroid = ModelCentroid(track.model_points, in_model);
    for (size_t k = 0; k < ref.size(); ++k) {
      if (in_model[k]) track.model_points[k] -= centroid;
    }
    const auto pose_frame = [&](size_t t) {
      ModelMarkers(segment, t, in_model, observed);
      track.poses[t] = FitFramePose(track, observed, options);
    };
    if (round == options.model_rounds) {
      for (size_t t = 0; t < frames; ++t) pose_frame(t);
      break;
    }
    for (const size_t t : spread) pose_frame(t);
    std::vector<Eigen::Vector3d> sum(ref.size(), Eigen::Vector3d::Zero());
    std::vector<size_t> count(ref.size(), 0);
    for (const size_t t : spread) {
      if (!track.poses[t]) continue;
      const Eigen::Isometry3d to_segment = track.poses[t]->inverse();
      for (size_t k = 0; k < ref.size(); ++k) {
        const auto& seen = in_model[k] ? segment.Frame(t)[k] : std::nullopt;
        if (!seen) continue;
        const Eigen::Vector3d local = to_segment * *seen;
        // A marker far from its model place (swapped, or a ghost) is left out of the mean.
        if ((local - track.model_points[k]).norm() > options.loss_scale) continue;
        sum[k] += local;
        ++count[k];
      }
    }
    for (size_t k = 0; k < ref.size(); ++k) {
      if (count[k] > 0) track.model_points[k] = sum[k] / static_cast<double>(count[k]);
    }
  }
  // The noise estimate: the rms residual of the marker samples the fits kept. A sample far off
  // (a spike, a ghost, a marker of another segment) has lost its pull on its pose through the
  // Cauchy loss, but one 1 km spike among 2 400 samples made the rms 17 m, and with it every
  // pose's covariance, the rigid groups' test and each edge's noise. A residual larger than the
  // segment itself (its markers' farthest distance from their centroid, and at least the loss
  // scale) is no skin moving over bone: it is counted as outlying instead. (Five times the
  // median residual, as a Gaussian would have it, left out 98 of the 500 samples of the ballet's
  // thorax, whose skin does move, and changed its tree.) A frame left with fewer markers within
  // that than its model needs (3, or 2 for the axis) has a pose its markers do not hold (three
  // markers of which one is a kilometre off fit no triangle): it is unposed.
  std::vector<double> residuals;
  std::vector<size_t> frame_begin(frames + 1, 0);
  std::vector<std::uint32_t> marker_of;  // each residual's marker (a segment has a few)
  for (size_t t = 0; t < frames; ++t) {
    frame_begin[t] = residuals.size();
    if (!track.poses[t]) continue;
    for (size_t k = 0; k < ref.size(); ++k) {
      const auto& seen = in_model[k] ? segment.Frame(t)[k] : std::nullopt;
      if (!seen) continue;
      residuals.push_back((*track.poses[t] * track.model_points[k] - *seen).norm());
      marker_of.push_back(static_cast<std::uint32_t>(k));
    }
  }
  frame_begin[frames] = residuals.size();
  LeaveOutGlitches(track, segment, in_model, options, residuals, frame_begin, marker_of);
  double sum_sq = 0.0;
  size_t count = 0;
  if (!residuals.empty()) {
    const Eigen::Vector3d centroid = ModelCentroid(track.model_points, in_model);
    double cut = options.loss_scale;
    for (size_t k = 0; k < ref.size(); ++k) {
      if (in_model[k]) cut = std::max(cut, (track.model_points[k] - centroid).norm());
    }
    const size_t needed = track.model == RigidModel::kRigid ? 3 : 2;
    for (size_t t = 0; t < frames; ++t) {
      const auto begin = residuals.begin() + static_cast<std::ptrdiff_t>(frame_begin[t]);
      const auto end = residuals.begin() + static_cast<std::ptrdiff_t>(frame_begin[t + 1]);
      const auto held = static_cast<size_t>(std::count_if(begin, end, [&](double r) { return r <= cut; }));
      track.outlying_samples += static_cast<size_t>(end - begin) - held;
      if (held < needed && begin != end) {
        track.poses[t].reset();
        ++track.outlying_frames;
        continue;
      }
      for (size_t i = frame_begin[t]; i < frame_begin[t + 1]; ++i) {
        if (residuals[i] > cut) {
          track.left_out.emplace_back(t, marker_of[i]);
          continue;
        }
        sum_sq += residuals[i] * residuals[i];
        ++count;
      }
    }
  }
  track.rms = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0;
  if (track.model == RigidModel::kRigid) {
    const double sigma_sq = MarkerNoiseVariance(
        track.rms, static_cast<size_t>(std::count(in_model.begin(), in_model.end(), true)), track.model);
    track.pose_covariance.resize(segment.NumFrames());
    for (size_t t = 0; t < segment.NumFrames(); ++t) {
      if (!track.poses[t]) continue;
      // The model points of the markers this frame's pose was fitted to.
      ModelMarkers(segment, t, in_model, observed);
      for (size_t k = 0; k < observed.size(); ++k) {
        if (track.LeftOut(t, k)) observed[k].reset();
      }
      PoseCovariance c;
      size_t fitted = 0;
      for (size_t k = 0; k < observed.size(); ++k) {
        if (!observed[k]) continue;
        c.centroid += track.model_points[k];
        ++fitted;
      }
      c.centroid /= static_cast<double>(fitted);
      Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
      for (size_t k = 0; k < observed.size(); ++k) {
        if (!observed[k]) continue;
        const Eigen::Vector3d d = track.model_points[k] - c.centroid;
        inertia += d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
      }
      c.centroid_variance = sigma_sq / static_cast<double>(fitted);
      c.rotation = sigma_sq * inertia.inverse();
      track.pose_covariance[t] = c;
    }
  }
  return track;
}

}  // namespace topo
