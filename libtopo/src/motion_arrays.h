// Rigid motions as arrays, one a component, and the 3-D MI's steps over every frame of them:
// plain loops that the compiler vectorises, built like kernel_rows.cc for AVX-512, AVX2 and the
// baseline and picked at run time. As quaternion objects a frame at a time, these steps took a
// quarter of a sampled 3-D MI's time (issue #14); as arrays, the MI took 27.5 ms against 32.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

namespace topo {

// Motions (or poses) x -> R x + t, frame by frame: R's unit quaternion (w, x, y, z) and t.
struct MotionArrays {
  std::vector<double> w, x, y, z, tx, ty, tz;
  std::size_t size() const { return w.size(); }
  void resize(std::size_t n);
  // Motion k from an isometry: its rotation's unit quaternion (normalised, since a fitted
  // rotation is orthonormal only to rounding) and its translation.
  void Set(std::size_t k, const Eigen::Isometry3d& g);
  // The motions at `indices`, in their order.
  MotionArrays Gather(const std::vector<std::size_t>& indices) const;
};

// Isometries as motion arrays (MotionArrays::Set).
MotionArrays ArraysOf(const std::vector<Eigen::Isometry3d>& motions);

// out[k] = g[k] g[0]^-1: turn q_k conj(q_0), shift t_k - R(q_k conj(q_0)) t_0 (Eq. 15).
void MotionsSinceFirst(const MotionArrays& g, MotionArrays& out);

// out[k] = r[k] r[0]^-1 of the relative poses r[k] = a[k]^-1 b[k] (turn conj(q_a) q_b, shift
// R_a^T (t_b - t_a)): b's motion in a's frame since the first frame (Eq. 16), in one pass.
void RelativeMotionsSinceFirst(const MotionArrays& a, const MotionArrays& b, MotionArrays& out);

// Each turn's unit quaternion made w >= 0 in place (a turn of at most pi), and half_sine[k] =
// |(x, y, z)| = sin(theta / 2), shift_length[k] = |t|.
void CanonicalTurns(MotionArrays& g, double* half_sine, double* shift_length);

// The axis lines' features (kAxisLineFeatures columns, see kernel_rows.h) of turns that are not
// the identity, given their half sines: unit direction w, the axis point nearest the origin, its
// moment and |p|², and the slide term (slide / 2 sin(theta / 2))², the origin put at `centre`.
// NearestAxisPoints gives each turn's nearest axis point to the world origin, whose mean makes
// a centre that keeps the features no larger than the axes' spread; AxisLineFeatures finds
// those points in p's columns (6-8) and moves them to the centre there.
void NearestAxisPoints(const MotionArrays& turns, const double* half_sine, double* px, double* py, double* pz);
void AxisLineFeatures(const MotionArrays& turns, const double* half_sine, const double* centre,
                      double* const* columns);

}  // namespace topo
