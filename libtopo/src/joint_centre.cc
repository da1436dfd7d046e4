#include "libtopo/joint_centre.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "libtopo/order_statistics.h"
#include "pairwise.h"

namespace topo {
namespace {

std::vector<size_t> CommonFrames(const RigidTrack& a, const RigidTrack& b) {
  std::vector<size_t> frames;
  for (size_t t = 0; t < std::min(a.poses.size(), b.poses.size()); ++t) {
    if (a.poses[t] && b.poses[t]) frames.push_back(t);
  }
  return frames;
}

// The frames' relative rotations Q = R_a^T R_b and the joint equations in a's frame. Each
// frame's R_a c_a + t_a = R_b c_b + t_b is, rotated by R_a^T (which keeps lengths),
// c_a - Q c_b = u with u = R_a^T (t_b - t_a): least squares then needs per frame only Q, u and
// Q^T u, since R_a^T R_a = R_b^T R_b = I.
struct JointEquations {
  std::vector<Eigen::Matrix3d> q;
  std::vector<Eigen::Vector3d> u, qt_u;
};

JointEquations EquationsOf(const RigidTrack& a, const RigidTrack& b, const std::vector<size_t>& frames) {
  JointEquations e;
  e.q.reserve(frames.size());
  e.u.reserve(frames.size());
  e.qt_u.reserve(frames.size());
  for (const size_t t : frames) {
    const Eigen::Isometry3d& pa = *a.poses[t];
    const Eigen::Isometry3d& pb = *b.poses[t];
    e.q.push_back(pa.linear().transpose() * pb.linear());
    e.u.push_back(pa.linear().transpose() * (pb.translation() - pa.translation()));
    e.qt_u.push_back(e.q.back().transpose() * e.u.back());
  }
  return e;
}

// The squared angle of rotation m: atan2 of its sine (half the norm of m - mᵀ's axial vector)
// and its cosine ((tr m - 1) / 2), exact for small angles and near pi alike.
double SquaredAngle(const Eigen::Matrix3d& m) {
  const Eigen::Vector3d axial(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
  const double angle = std::atan2(0.5 * axial.norm(), 0.5 * (m.trace() - 1.0));
  return angle * angle;
}

// Each frame's squared angle of b's rotation against a's away from the first frame.
std::vector<double> SquaredTurning(const std::vector<Eigen::Matrix3d>& q) {
  const Eigen::Matrix3d first_inverse = q[0].transpose();
  std::vector<double> angle_sq;
  angle_sq.reserve(q.size());
  for (const Eigen::Matrix3d& qt : q) angle_sq.push_back(SquaredAngle(first_inverse * qt));
  return angle_sq;
}

// The rms angle of b's rotation against a's away from the first frame.
double RotationRms(const std::vector<Eigen::Matrix3d>& q) {
  const Eigen::Matrix3d first_inverse = q[0].transpose();
  double sum = 0.0;
  for (const Eigen::Matrix3d& qt : q) sum += SquaredAngle(first_inverse * qt);
  return std::sqrt(sum / static_cast<double>(q.size()));
}

// The least squares of FitJointCentre under the Huber loss, and what a resampling needs of it:
// each common frame's equations, final robust weight and residual vector.
struct RobustJointFit {
  std::vector<size_t> frames;
  JointEquations eq;
  std::vector<double> weights;
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();  // (c_a; c_b)
  std::vector<Eigen::Vector3d> residuals;                               // c_a - Q c_b - u
  // The least Huber scale: what positions are known to, 1e-7 of the distances in the equations
  // (a float C3D's coordinates hold 6e-8 of their size). With exact markers the median residual
  // is rounding error (1e-12 mm); a scale that followed it would weigh the frames that turn as
  // outliers, and the ridge would take the centre (60 mm off for a standing trial's hips).
  double scale_floor = 1e-9;
};

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The 6x6 normal matrix of sum_t w_t |c_a - Q_t c_b - u_t|² from the sums W = sum w and
// S = sum w Q: [[W I, -S], [-Sᵀ, W I]].
Matrix6d JointNormal(double total, const Eigen::Matrix3d& s) {
  Matrix6d normal;
  normal << total * Eigen::Matrix3d::Identity(), -s, -s.transpose(), total * Eigen::Matrix3d::Identity();
  return normal;
}

// The normal equations JointNormal (c_a; c_b) = (sum w u; -sum w Qᵀu).
Vector6d SolveJointNormal(double total, const Eigen::Matrix3d& s, const Eigen::Vector3d& sum_u,
                          const Eigen::Vector3d& sum_qt_u) {
  Matrix6d normal = JointNormal(total, s);
  Vector6d rhs;
  rhs << sum_u, -sum_qt_u;
  // Segments that never move against each other leave the centre free along their common
  // motion: a little ridge picks the solution nearest their origins.
  normal += 1e-9 * std::max(1.0, normal.trace()) * Matrix6d::Identity();
  return normal.ldlt().solve(rhs);
}

std::optional<RobustJointFit> FitRobustly(const RigidTrack& a, const RigidTrack& b, const JointFitOptions& options) {
  RobustJointFit fit;
  fit.frames = CommonFrames(a, b);
  if (fit.frames.size() < std::max<size_t>(options.min_frames, 1)) return std::nullopt;
  fit.eq = EquationsOf(a, b, fit.frames);
  const size_t n = fit.frames.size();
  fit.weights.assign(n, 1.0);
  fit.residuals.resize(n);
  std::vector<double> norms(n), sorted(n);
  for (size_t k = 0; k < n; ++k) norms[k] = fit.eq.u[k].norm();
  fit.scale_floor = std::max(1e-7 * SelectUpperMedian(norms), 1e-9);
  for (int round = 0; round <= options.robust_iterations; ++round) {
    double total = 0.0;
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sum_u = Eigen::Vector3d::Zero(), sum_qt_u = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < n; ++k) {
      total += fit.weights[k];
      s += fit.weights[k] * fit.eq.q[k];
      sum_u += fit.weights[k] * fit.eq.u[k];
      sum_qt_u += fit.weights[k] * fit.eq.qt_u[k];
    }
    fit.x = SolveJointNormal(total, s, sum_u, sum_qt_u);
    const Eigen::Vector3d ca = fit.x.head<3>(), cb = fit.x.tail<3>();
    for (size_t k = 0; k < n; ++k) {
      fit.residuals[k] = ca - fit.eq.q[k] * cb - fit.eq.u[k];
      norms[k] = fit.residuals[k].norm();
    }
    sorted = norms;
    const double scale = std::max(options.huber_scale * SelectUpperMedian(sorted), fit.scale_floor);
    for (size_t k = 0; k < n; ++k) fit.weights[k] = norms[k] <= scale ? 1.0 : scale / norms[k];  // Huber
  }
  return fit;
}

// Both terms floored alike, so that exact (noiseless) motion stays finite.
double JointWeightOf(double rotation_rms, double rms, const JointFitOptions& options) {
  const double floor = 1e-9;
  const double displacement = std::min(rotation_rms, options.rotation_cap) * options.lever;
  return std::log((displacement + floor) / (rms + floor));
}

// The joint at centre x = (c_a; c_b) of a robust fit, its rms under the fit's weights: frames
// the loss discounts (a segment fitted from fewer markers that frame, a swapped marker) count as
// little in the weight as in the fit.
JointCentre CentreOf(const RobustJointFit& fit, const Vector6d& x) {
  JointCentre joint;
  joint.in_a = x.head<3>();
  joint.in_b = x.tail<3>();
  joint.frames = fit.frames.size();
  double sum_sq = 0.0, sum_weights = 0.0;
  for (size_t k = 0; k < fit.frames.size(); ++k) {
    sum_sq += fit.weights[k] * (joint.in_a - fit.eq.q[k] * joint.in_b - fit.eq.u[k]).squaredNorm();
    sum_weights += fit.weights[k];
  }
  joint.rms = std::sqrt(sum_sq / sum_weights);
  joint.rotation_rms = RotationRms(fit.eq.q);
  return joint;
}

}  // namespace

std::optional<JointCentre> FitJointCentre(const RigidTrack& a, const RigidTrack& b,
                                          const JointFitOptions& options) {
  const std::optional<RobustJointFit> fit = FitRobustly(a, b, options);
  if (!fit) return std::nullopt;
  return CentreOf(*fit, fit->x);
}

namespace {

// The objective of RefineJointCentre at centre c = (c_a; c_b): f = sum_t rho(s_t) + |c - c_0|² /
// tie², s_t = r_tᵀ C_t(c)⁻¹ r_t with r_t = A_t c_a + a_t - B_t c_b - b_t, rho the Huber loss on
// sqrt(s) (rho(s) = s up to huber², then 2 huber sqrt(s) - huber²). With `gradient` and `hessian`
// also its gradient, and the Gauss-Newton matrix sum rho'(s_t) 2 J_tᵀ C_t⁻¹ J_t + 2 I / tie²
// (J_t = [A_t, -B_t]). The gradient keeps C_t's own change with c: with g = C⁻¹ r and
// h = A_tᵀ g, the term gᵀ (dC/dc_a) g is 2 (Σ_a y) x h, y = h x (c_a - centroid_a), Σ_a the
// rotation's covariance in P_a (PoseCovariance::rotation, as AtPoint uses it); it is what moves
// the centre away from the markers, where least squares puts it too close.
struct RefineProblem {
  const RigidTrack& a;
  const RigidTrack& b;
  const std::vector<size_t>& frames;
  Eigen::Matrix<double, 6, 1> start;
  double tie, huber;

  double Evaluate(const Eigen::Matrix<double, 6, 1>& c, Eigen::Matrix<double, 6, 1>* gradient,
                  Eigen::Matrix<double, 6, 6>* hessian) const {
    const Eigen::Vector3d ca = c.head<3>(), cb = c.tail<3>();
    const double tie_weight = 1.0 / (tie * tie);
    double f = tie_weight * (c - start).squaredNorm();
    if (gradient) *gradient = 2.0 * tie_weight * (c - start);
    if (hessian) *hessian = 2.0 * tie_weight * Eigen::Matrix<double, 6, 6>::Identity();
    for (const size_t t : frames) {
      const Eigen::Matrix3d& ra = a.poses[t]->linear();
      const Eigen::Matrix3d& rb = b.poses[t]->linear();
      const PoseCovariance& pa = *a.pose_covariance[t];
      const PoseCovariance& pb = *b.pose_covariance[t];
      const Eigen::Matrix3d covariance = ra * pa.AtPoint(ca) * ra.transpose() + rb * pb.AtPoint(cb) * rb.transpose();
      const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
      if (llt.info() != Eigen::Success) continue;
      const Eigen::Vector3d r = ra * ca + a.poses[t]->translation() - rb * cb - b.poses[t]->translation();
      const Eigen::Vector3d g = llt.solve(r);
      const double s = std::max(r.dot(g), 0.0), root = std::sqrt(s);
      const bool inside = root <= huber;
      f += inside ? s : 2.0 * huber * root - huber * huber;
      if (!gradient) continue;
      const double slope = inside ? 1.0 : huber / root;  // rho'(s)
      const Eigen::Vector3d ha = ra.transpose() * g, hb = rb.transpose() * g;
      const Eigen::Vector3d ya = ha.cross(ca - pa.centroid), yb = hb.cross(cb - pb.centroid);
      gradient->head<3>() += slope * (2.0 * ha - 2.0 * (pa.rotation * ya).cross(ha));
      gradient->tail<3>() += slope * (-2.0 * hb - 2.0 * (pb.rotation * yb).cross(hb));
      const Eigen::Matrix3d inverse = llt.solve(Eigen::Matrix3d::Identity());
      const Eigen::Matrix3d wa = 2.0 * slope * ra.transpose() * inverse, wb = 2.0 * slope * rb.transpose() * inverse;
      hessian->block<3, 3>(0, 0) += wa * ra;
      hessian->block<3, 3>(0, 3) -= wa * rb;
      hessian->block<3, 3>(3, 0) -= wb * ra;
      hessian->block<3, 3>(3, 3) += wb * rb;
    }
    return f;
  }
};

// RefineJointCentre, its steps kept off direction `held` (unit) where one is given.
JointCentre RefineHolding(const RigidTrack& a, const RigidTrack& b, const JointCentre& initial,
                          const JointRefineOptions& options, const std::optional<Vector6d>& held) {
  if (a.pose_covariance.empty() || b.pose_covariance.empty() || options.tie <= 0) return initial;
  std::vector<size_t> frames = CommonFrames(a, b);
  std::erase_if(frames, [&](size_t t) { return !a.pose_covariance[t] || !b.pose_covariance[t]; });
  // Noiseless poses: least squares is already exact, and there is nothing to whiten by.
  const double noise = a.rms + b.rms;
  if (frames.empty() || !(noise > 1e-9)) return initial;
  Eigen::Matrix<double, 6, 1> start;
  start << initial.in_a, initial.in_b;
  const RefineProblem problem{a, b, frames, start, options.tie, options.huber};
  // Gauss-Newton steps on the full gradient, each halved until f falls: the stationary point of
  // f itself (a general solver's; it was Ceres with automatic derivatives, a fifth of skeleton's
  // time, issue #14), reached without differentiating the Gauss-Newton matrix.
  // Held: the steps span the other five directions (basis: the eigenvectors of -held heldᵀ
  // after its first, which is `held` itself, eigenvalue -1), Newton's within them.
  Eigen::Matrix<double, 6, 5> free_basis;
  if (held) free_basis = Eigen::SelfAdjointEigenSolver<Matrix6d>(-*held * held->transpose()).eigenvectors().rightCols<5>();
  Eigen::Matrix<double, 6, 1> centre = start, gradient;
  Eigen::Matrix<double, 6, 6> hessian;
  double f = problem.Evaluate(centre, &gradient, &hessian);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const Eigen::Matrix<double, 6, 1> step =
        held ? Vector6d(-free_basis * (free_basis.transpose() * hessian * free_basis).ldlt().solve(free_basis.transpose() * gradient))
             : Vector6d(-hessian.ldlt().solve(gradient));
    double length = 1.0, next_f = f;
    Eigen::Matrix<double, 6, 1> next = centre;
    for (int halving = 0; halving < 20; ++halving, length *= 0.5) {
      next = centre + length * step;
      next_f = problem.Evaluate(next, nullptr, nullptr);
      if (next_f < f) break;
    }
    if (!(next_f < f)) break;
    const double moved = (next - centre).norm();
    centre = next;
    f = problem.Evaluate(centre, &gradient, &hessian);
    if (moved < 1e-6 * options.tie) break;
  }
  JointCentre refined = initial;
  refined.in_a = centre.head<3>();
  refined.in_b = centre.tail<3>();
  double sum_sq = 0.0;
  for (const size_t t : frames) {
    sum_sq += (*a.poses[t] * refined.in_a - *b.poses[t] * refined.in_b).squaredNorm();
  }
  refined.rms = std::sqrt(sum_sq / static_cast<double>(frames.size()));
  return refined;
}

}  // namespace

JointCentre RefineJointCentre(const RigidTrack& a, const RigidTrack& b, const JointCentre& initial,
                              const JointRefineOptions& options) {
  return RefineHolding(a, b, initial, options, std::nullopt);
}

std::optional<JointCentre> LocateJoint(const RigidTrack& a, const RigidTrack& b, const JointFitOptions& fit,
                                       const JointRefineOptions& refine) {
  const std::optional<JointCentre> joint = FitJointCentre(a, b, fit);
  if (!joint) return joint;
  return RefineJointCentre(a, b, *joint, refine);
}

std::optional<JointCentre> LocateHingeJoint(const RigidTrack& a, const RigidTrack& b, const NeighbourJoints& neighbours,
                                            const JointFitOptions& fit_options, const JointRefineOptions& refine) {
  if (neighbours.empty()) return std::nullopt;
  const std::optional<RobustJointFit> fit = FitRobustly(a, b, fit_options);
  if (!fit) return std::nullopt;
  // The direction least squares determines least, k = (k_a; k_b) (unit): its curvature
  // kᵀ N k = sum w |k_a - Q k_b|² against what the poses' noise alone gives it. A rotation
  // error e moves k_b's image by e x Q k_b, |e x .|² averaging 2/3 |e|² over directions, and
  // |k_b|² is a half for a hinge's axis: sum w (tr Σ_a + tr Σ_b) / 3.
  double total = 0.0, noise_curvature = 0.0;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < fit->frames.size(); ++k) {
    const size_t t = fit->frames[k];
    total += fit->weights[k];
    s += fit->weights[k] * fit->eq.q[k];
    if (!a.pose_covariance.empty() && !b.pose_covariance.empty() && a.pose_covariance[t] && b.pose_covariance[t]) {
      noise_curvature +=
          fit->weights[k] * (a.pose_covariance[t]->rotation.trace() + b.pose_covariance[t]->rotation.trace()) / 3.0;
    }
  }
  const Matrix6d normal = JointNormal(total, s);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(normal);
  const Vector6d k = eigen.eigenvectors().col(0);
  const double curvature = eigen.eigenvalues()(0);
  // A hinge: that direction within the noise, the next one well beyond it (a pair that hardly
  // turns has three directions near the noise, and no axis to be level along).
  const double free_curvature = neighbours.z_axis * neighbours.z_axis * noise_curvature;
  const bool free_axis = curvature <= std::max(free_curvature, 1e-6 * normal.trace()) &&
                         eigen.eigenvalues()(1) > neighbours.z_others * neighbours.z_others * noise_curvature;
  if (!free_axis) return std::nullopt;
  // Along k, level with the neighbours: x + m k, m the least squares of
  // sum_p (k_P . (x_P + m k_P) - k_P . p)² / |k_P|² over each point p in segment P's frame
  // whose bone runs across the axis (at least 60 degrees from it). A forearm that turns
  // about its own length has its wrist along that axis, not level with the elbow. It takes two
  // neighbours that agree on the level within a quarter of the shorter bone (15 degrees off
  // square): one alone cannot tell a bone askew of the axis (walk 002's right shoulder, 31
  // frames swinging one way: its one neighbour, the elbow, 14 degrees off square, put it 79 mm
  // along; on 20 placements, 8.6 / 45.8 mm against 7.8 / 39.5 with two asked), and two that
  // disagree say the bones do not run square to this axis (01_01.c3d's right elbow: +68 and
  // -70 mm, where virtual markers' agree within 25 mm). Otherwise the motion's place stands.
  double num = 0.0, den = 0.0, lowest = INFINITY, highest = -INFINITY, shortest = INFINITY;
  int used = 0;
  const auto level = [&](int part, const std::vector<Eigen::Vector3d>& points) {
    const Eigen::Vector3d kp = k.segment<3>(part);
    if (!(kp.norm() > 1e-6)) return;  // the direction hardly moves this segment's centre
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d bone = p - fit->x.segment<3>(part);
      if (std::abs(kp.dot(bone)) > 0.5 * kp.norm() * bone.norm()) continue;
      num += kp.dot(bone);
      den += kp.squaredNorm();
      const double shift = kp.dot(bone) / kp.squaredNorm();
      lowest = std::min(lowest, shift);
      highest = std::max(highest, shift);
      shortest = std::min(shortest, bone.norm());
      ++used;
    }
  };
  level(0, neighbours.in_a);
  level(3, neighbours.in_b);
  if (used < 2 || highest - lowest > 0.25 * shortest) return std::nullopt;
  const JointCentre joint = CentreOf(*fit, fit->x + (num / den) * k);
  // The refinement keeps that place: the whitened sum alone drifts along a free axis, since the
  // poses' noise grows away from the markers and nothing in the motion holds the centre there.
  JointCentre levelled = RefineHolding(a, b, joint, refine, k);
  if (k.head<3>().norm() > 1e-6) levelled.levelled_axis_in_a = k.head<3>().normalized();
  return levelled;
}

Eigen::MatrixXd RelativeRotationRms(const std::vector<RigidTrack>& tracks, size_t min_frames) {
  const auto n = static_cast<int>(tracks.size());
  Eigen::MatrixXd rotation = Eigen::MatrixXd::Zero(n, n);
  ForEachPairInParallel(n, [&](int i, int j) {
    // Only the relative rotations: the rest of the joint equations is not needed here.
    std::vector<Eigen::Matrix3d> q;
    for (size_t t = 0; t < std::min(tracks[i].poses.size(), tracks[j].poses.size()); ++t) {
      if (tracks[i].poses[t] && tracks[j].poses[t]) q.push_back(tracks[i].poses[t]->linear().transpose() * tracks[j].poses[t]->linear());
    }
    if (q.size() >= std::max<size_t>(min_frames, 1)) rotation(i, j) = rotation(j, i) = RotationRms(q);
  });
  return rotation;
}

namespace {

// A matrix of joint weights before any pair is weighed.
Eigen::MatrixXd UnweighedMatrix(int n) {
  Eigen::MatrixXd weight = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  weight.diagonal().setZero();
  return weight;
}

// JointWeights' matrices before any pair is weighed.
PairwiseJoints UnweighedPairs(int n) { return {UnweighedMatrix(n), Eigen::MatrixXd::Zero(n, n)}; }

// Pair (i, j)'s entries of JointWeights, from its fitted joint.
void WeighPair(int i, int j, const JointCentre& joint, const JointFitOptions& options, PairwiseJoints& result) {
  result.weight(i, j) = result.weight(j, i) = JointWeightOf(joint.rotation_rms, joint.rms, options);
  result.rotation_rms(i, j) = result.rotation_rms(j, i) = joint.rotation_rms;
}

// What a replica needs of one pair's frames, summed over them. The equations are centred on the
// whole recording's fit: with e_t = -(c_a0 - Q_t c_b0 - u_t), the residual at (c_a0 + d_a,
// c_b0 + d_b) is d_a - Q_t d_b - e_t, an equation of the same form in small numbers, whose sums
// lose nothing to cancellation.
struct ResampleSums {
  double count = 0.0, total = 0.0;  // frames, sum w
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();  // sum w Q
  Eigen::Vector3d e = Eigen::Vector3d::Zero(), qt_e = Eigen::Vector3d::Zero();  // sum w e, sum w Qᵀe
  double e_sq = 0.0, angle_sq = 0.0;  // sum w |e|², sum θ²

  // A frame drawn `times` times with robust weight w.
  void Add(int times, double w, const Eigen::Matrix3d& q, const Eigen::Vector3d& e_t, double angle_sq_t) {
    count += times;
    w *= times;
    total += w;
    s += w * q;
    e += w * e_t;
    qt_e += w * (q.transpose() * e_t);
    e_sq += w * e_t.squaredNorm();
    angle_sq += times * angle_sq_t;
  }
};

// The joint weight of the frames summed: the normal equations solved for (d_a, d_b), and
// sum w r² = W (|d_a|² + |d_b|²) + sum w |e|² - 2 d_aᵀ S d_b - 2 d_a·sum w e + 2 d_b·sum w Qᵀe
// (|Q d_b| = |d_b|).
double JointWeightOfSums(const ResampleSums& sums, const JointFitOptions& options) {
  if (sums.count < static_cast<double>(std::max<size_t>(options.min_frames, 1)) || !(sums.total > 0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Matrix<double, 6, 1> d = SolveJointNormal(sums.total, sums.s, sums.e, sums.qt_e);
  const Eigen::Vector3d da = d.head<3>(), db = d.tail<3>();
  const double sum_sq = sums.total * (da.squaredNorm() + db.squaredNorm()) + sums.e_sq - 2.0 * da.dot(sums.s * db) -
                        2.0 * da.dot(sums.e) + 2.0 * db.dot(sums.qt_e);
  return JointWeightOf(std::sqrt(sums.angle_sq / sums.count), std::sqrt(std::max(sum_sq, 0.0) / sums.total), options);
}

}  // namespace

PairwiseJoints JointWeights(const std::vector<RigidTrack>& tracks, const JointFitOptions& options) {
  const auto n = static_cast<int>(tracks.size());
  PairwiseJoints result = UnweighedPairs(n);
  ForEachPairInParallel(n, [&](int i, int j) {
    if (const auto joint = FitJointCentre(tracks[i], tracks[j], options)) WeighPair(i, j, *joint, options, result);
  });
  RankUnweighedPairsLowest(result.weight);
  return result;
}

std::vector<Eigen::MatrixXd> ResampledJointWeights(const std::vector<RigidTrack>& tracks,
                                                   const std::vector<std::vector<FrameRange>>& replicas,
                                                   const JointFitOptions& options,
                                                   const std::function<void(int, int)>& progress,
                                                   PairwiseJoints* whole) {
  const auto n = static_cast<int>(tracks.size());
  if (whole) *whole = UnweighedPairs(n);
  size_t frames = 0;
  for (const auto& track : tracks) frames = std::max(frames, track.poses.size());
  const size_t replica_count = replicas.size();
  // Each pair's sums over each replica's frames.
  std::vector<std::vector<ResampleSums>> sums(replica_count, std::vector<ResampleSums>(static_cast<size_t>(n) * n));
  // How often each replica draws each frame (replica r's counts from r * frames).
  std::vector<int> drawn_all(frames * replica_count, 0);
  {
    std::vector<int> count(frames + 1);
    for (size_t r = 0; r < replica_count; ++r) {
      std::fill(count.begin(), count.end(), 0);
      for (const auto& [begin, end] : replicas[r]) {
        ++count[std::min(begin, frames)];
        --count[std::min(end, frames)];
      }
      for (size_t t = 0, running = 0; t < frames; ++t) drawn_all[r * frames + t] = static_cast<int>(running += count[t]);
    }
  }
  // The pairs take all the time (each is refitted, then resampled by every replica), so progress
  // counts them, told on the calling thread (OpenMP's thread 0).
  const int pairs = n * (n - 1) / 2;
  std::atomic<int> pairs_done{0};
  int told = 0;
  const auto Resample = [&](int i, int j) {
    const std::optional<RobustJointFit> fit = FitRobustly(tracks[i], tracks[j], options);
    if (!fit) return;
    if (whole) WeighPair(i, j, CentreOf(*fit, fit->x), options, *whole);
    const std::vector<double> angle_sq = SquaredTurning(fit->eq.q);
    const size_t common = fit->frames.size();
    std::vector<Eigen::Vector3d> e(common);
    for (size_t k = 0; k < common; ++k) e[k] = -fit->residuals[k];
    // The replicas go over the frames a chunk at a time, every replica over one chunk before the
    // next: a pair's per-frame terms are 12 MB over 100 000 frames, and read whole once a replica
    // they made this 15-20 times slower there than over 10 000 frames, where the rest of
    // skeleton is 10 times slower (BM_BootstrapJointWeightsHumanoid; issue #14). Each replica
    // still sums its frames in order, so the sums are those of a replica at a time, bit for bit.
    constexpr size_t kChunk = 2048;
    const auto ForEachChunk = [&](const auto& body) {
      for (size_t begin = 0; begin < common; begin += kChunk) {
        const size_t end = std::min(common, begin + kChunk);
        for (size_t r = 0; r < replica_count; ++r) body(r, begin, end, &drawn_all[r * frames]);
      }
    };
    std::vector<ResampleSums> held(replica_count);
    ForEachChunk([&](size_t r, size_t begin, size_t end, const int* drawn) {
      for (size_t k = begin; k < end; ++k) {
        const int times = drawn[fit->frames[k]];
        if (times > 0) held[r].Add(times, fit->weights[k], fit->eq.q[k], e[k], angle_sq[k]);
      }
    });
    // One reweighting step: the Huber weights at the centre the whole fit's weights give, scaled
    // by the replica's own median, as FitJointCentre would reweigh them. Without it the weights'
    // own spread is missed: on held-out trials (seeds 111-130, 1 mm) 37 wrong edges of 7120 went
    // unflagged against 23 with a full refit of each replica (26 with the step).
    std::vector<char> reweighed(replica_count, 0);
    std::vector<Eigen::Matrix<double, 6, 1>> d(replica_count);
    for (size_t r = 0; r < replica_count; ++r) {
      reweighed[r] = held[r].count >= static_cast<double>(std::max<size_t>(options.min_frames, 1)) && held[r].total > 0;
      if (reweighed[r]) d[r] = SolveJointNormal(held[r].total, held[r].s, held[r].e, held[r].qt_e);
    }
    // Each replica's residual norms at its centre (replica r's from r * common); kept from pair
    // to pair, since over a long recording they are most of the memory a pair takes.
    thread_local std::vector<double> norms;
    norms.resize(replica_count * common);
    ForEachChunk([&](size_t r, size_t begin, size_t end, const int* drawn) {
      if (!reweighed[r]) return;
      double* norm = &norms[r * common];
      for (size_t k = begin; k < end; ++k) {
        if (drawn[fit->frames[k]] > 0) norm[k] = (d[r].head<3>() - fit->eq.q[k] * d[r].tail<3>() - e[k]).norm();
      }
    });
    // Their medians, a frame counted as often as it is drawn, one replica at a time: all of them
    // at once took another 16 MB a thread over 100 000 frames.
    thread_local std::vector<double> drawn_norms;
    std::vector<double> scale(replica_count);
    for (size_t r = 0; r < replica_count; ++r) {
      if (!reweighed[r]) continue;
      const int* drawn = &drawn_all[r * frames];
      const double* norm = &norms[r * common];
      drawn_norms.clear();
      for (size_t k = 0; k < common; ++k) {
        drawn_norms.insert(drawn_norms.end(), static_cast<size_t>(drawn[fit->frames[k]]), norm[k]);
      }
      scale[r] = std::max(options.huber_scale * SelectUpperMedian(drawn_norms), fit->scale_floor);
      held[r] = ResampleSums{};
    }
    ForEachChunk([&](size_t r, size_t begin, size_t end, const int* drawn) {
      if (!reweighed[r]) return;
      const double* norm = &norms[r * common];
      for (size_t k = begin; k < end; ++k) {
        const int times = drawn[fit->frames[k]];
        if (times > 0) held[r].Add(times, norm[k] <= scale[r] ? 1.0 : scale[r] / norm[k], fit->eq.q[k], e[k], angle_sq[k]);
      }
    });
    for (size_t r = 0; r < replica_count; ++r) sums[r][static_cast<size_t>(i) * n + j] = held[r];
  };
  ForEachPairInParallel(n, [&](int i, int j) {
    Resample(i, j);
    const int done = ++pairs_done;
    if (progress && omp_get_thread_num() == 0) {
      told = done;
      progress(done, pairs);
    }
  });
  if (progress && told < pairs) progress(pairs, pairs);
  if (whole) RankUnweighedPairsLowest(whole->weight);
  std::vector<Eigen::MatrixXd> weights;
  for (size_t r = 0; r < replica_count; ++r) {
    Eigen::MatrixXd& w = weights.emplace_back(UnweighedMatrix(n));
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) w(i, j) = w(j, i) = JointWeightOfSums(sums[r][static_cast<size_t>(i) * n + j], options);
    }
    RankUnweighedPairsLowest(w);
  }
  return weights;
}

}  // namespace topo
