#include "motion_arrays.h"

#include <cmath>

// Built with -fno-trapping-math and -fno-math-errno (CMakeLists.txt), so that the selects and
// square roots below vectorise.

namespace topo {

void MotionArrays::resize(std::size_t n) {
  for (auto* component : {&w, &x, &y, &z, &tx, &ty, &tz}) component->resize(n);
}

void MotionArrays::Set(std::size_t k, const Eigen::Isometry3d& g) {
  const Eigen::Quaterniond turn = Eigen::Quaterniond(g.linear()).normalized();
  w[k] = turn.w(), x[k] = turn.x(), y[k] = turn.y(), z[k] = turn.z();
  tx[k] = g.translation().x(), ty[k] = g.translation().y(), tz[k] = g.translation().z();
}

MotionArrays ArraysOf(const std::vector<Eigen::Isometry3d>& motions) {
  MotionArrays arrays;
  arrays.resize(motions.size());
  for (std::size_t k = 0; k < motions.size(); ++k) arrays.Set(k, motions[k]);
  return arrays;
}

MotionArrays MotionArrays::Gather(const std::vector<std::size_t>& indices) const {
  MotionArrays out;
  out.resize(indices.size());
  const std::vector<double>* from[] = {&w, &x, &y, &z, &tx, &ty, &tz};
  std::vector<double>* to[] = {&out.w, &out.x, &out.y, &out.z, &out.tx, &out.ty, &out.tz};
  for (int c = 0; c < 7; ++c) {
    for (std::size_t k = 0; k < indices.size(); ++k) (*to[c])[k] = (*from[c])[indices[k]];
  }
  return out;
}

namespace {

// The loops below take each component as a parameter of its own: GCC trusts __restrict there,
// and not on local pointers (no loop here vectorised with them).

// A rigid motion's unit quaternion (w, x, y, z) and shift t.
struct Motion {
  double w, x, y, z, t0, t1, t2;
};

// a^-1 b: turn conj(q_a) q_b, shift R_a^T (t_b - t_a).
inline Motion RelativePose(double aw, double ax, double ay, double az, double atx, double aty, double atz, double bw,
                           double bx, double by, double bz, double btx, double bty, double btz) {
  // q_a's vector part negated.
  const double s = aw, u0 = -ax, u1 = -ay, u2 = -az;
  // v' = v + s c + u x c with c = 2 u x v: v turned by the unit quaternion (s, u).
  const double v0 = btx - atx, v1 = bty - aty, v2 = btz - atz;
  const double c0 = 2.0 * (u1 * v2 - u2 * v1), c1 = 2.0 * (u2 * v0 - u0 * v2), c2 = 2.0 * (u0 * v1 - u1 * v0);
  return {s * bw - u0 * bx - u1 * by - u2 * bz,     s * bx + u0 * bw + u1 * bz - u2 * by,
          s * by - u0 * bz + u1 * bw + u2 * bx,     s * bz + u0 * by - u1 * bx + u2 * bw,
          v0 + s * c0 + (u1 * c2 - u2 * c1),        v1 + s * c1 + (u2 * c0 - u0 * c2),
          v2 + s * c2 + (u0 * c1 - u1 * c0)};
}

// g f^-1 for f^-1 = (fw, f0, f1, f2) (q_f's conjugate) and f's shift t: q_g conj(q_f), and
// t_g - R(q_g conj(q_f)) t.
inline Motion Since(const Motion& g, double fw, double f0, double f1, double f2, double t0, double t1, double t2) {
  const double s = g.w * fw - g.x * f0 - g.y * f1 - g.z * f2;
  const double u0 = g.w * f0 + g.x * fw + g.y * f2 - g.z * f1;
  const double u1 = g.w * f1 - g.x * f2 + g.y * fw + g.z * f0;
  const double u2 = g.w * f2 + g.x * f1 - g.y * f0 + g.z * fw;
  const double c0 = 2.0 * (u1 * t2 - u2 * t1), c1 = 2.0 * (u2 * t0 - u0 * t2), c2 = 2.0 * (u0 * t1 - u1 * t0);
  return {s, u0, u1, u2, g.t0 - (t0 + s * c0 + (u1 * c2 - u2 * c1)), g.t1 - (t1 + s * c1 + (u2 * c0 - u0 * c2)),
          g.t2 - (t2 + s * c2 + (u0 * c1 - u1 * c0))};
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void MotionsSinceOf(const double* __restrict gw, const double* __restrict gx, const double* __restrict gy,
                    const double* __restrict gz, const double* __restrict gtx, const double* __restrict gty,
                    const double* __restrict gtz, std::size_t n, double* __restrict ow, double* __restrict ox,
                    double* __restrict oy, double* __restrict oz, double* __restrict otx, double* __restrict oty,
                    double* __restrict otz) {
  const double fw = gw[0], f0 = -gx[0], f1 = -gy[0], f2 = -gz[0], t0 = gtx[0], t1 = gty[0], t2 = gtz[0];
  for (std::size_t k = 0; k < n; ++k) {
    const Motion m = Since({gw[k], gx[k], gy[k], gz[k], gtx[k], gty[k], gtz[k]}, fw, f0, f1, f2, t0, t1, t2);
    ow[k] = m.w, ox[k] = m.x, oy[k] = m.y, oz[k] = m.z, otx[k] = m.t0, oty[k] = m.t1, otz[k] = m.t2;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void RelativeMotionsSinceOf(const double* __restrict aw, const double* __restrict ax, const double* __restrict ay,
                            const double* __restrict az, const double* __restrict atx, const double* __restrict aty,
                            const double* __restrict atz, const double* __restrict bw, const double* __restrict bx,
                            const double* __restrict by, const double* __restrict bz, const double* __restrict btx,
                            const double* __restrict bty, const double* __restrict btz, std::size_t n,
                            double* __restrict ow, double* __restrict ox, double* __restrict oy, double* __restrict oz,
                            double* __restrict otx, double* __restrict oty, double* __restrict otz) {
  const Motion f = RelativePose(aw[0], ax[0], ay[0], az[0], atx[0], aty[0], atz[0], bw[0], bx[0], by[0], bz[0], btx[0],
                                bty[0], btz[0]);
  for (std::size_t k = 0; k < n; ++k) {
    const Motion r = RelativePose(aw[k], ax[k], ay[k], az[k], atx[k], aty[k], atz[k], bw[k], bx[k], by[k], bz[k],
                                  btx[k], bty[k], btz[k]);
    const Motion m = Since(r, f.w, -f.x, -f.y, -f.z, f.t0, f.t1, f.t2);
    ow[k] = m.w, ox[k] = m.x, oy[k] = m.y, oz[k] = m.z, otx[k] = m.t0, oty[k] = m.t1, otz[k] = m.t2;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void CanonicalTurnsOf(double* __restrict w, double* __restrict x, double* __restrict y, double* __restrict z,
                      const double* __restrict tx, const double* __restrict ty, const double* __restrict tz,
                      std::size_t n, double* __restrict half_sine, double* __restrict shift_length) {
  for (std::size_t k = 0; k < n; ++k) {
    const double sign = w[k] < 0.0 ? -1.0 : 1.0;
    w[k] *= sign, x[k] *= sign, y[k] *= sign, z[k] *= sign;
    half_sine[k] = std::sqrt(x[k] * x[k] + y[k] * y[k] + z[k] * z[k]);
    shift_length[k] = std::sqrt(tx[k] * tx[k] + ty[k] * ty[k] + tz[k] * tz[k]);
  }
}

// Of a turn (w >= 0, half sine s > 0) and its shift t: the unit axis a, cot(theta / 2), and the
// axis point nearest the origin: g x = R (x - p) + p + slide a, and in the plane normal to a,
// (I - R) p = t_perp is solved by p = (t_perp + cot(theta / 2) a x t_perp) / 2.
struct Axis {
  double a0, a1, a2, slide, p0, p1, p2;
};
// The unit axis and the slide along it, the axis point left at 0.
inline Axis AxisAndSlideOf(double x, double y, double z, double s, double t0, double t1, double t2) {
  const double a0 = x / s, a1 = y / s, a2 = z / s;
  return {a0, a1, a2, a0 * t0 + a1 * t1 + a2 * t2, 0.0, 0.0, 0.0};
}
inline Axis AxisOf(double w, double x, double y, double z, double s, double t0, double t1, double t2) {
  Axis axis = AxisAndSlideOf(x, y, z, s, t0, t1, t2);
  const double a0 = axis.a0, a1 = axis.a1, a2 = axis.a2, cot = w / s;
  const double q0 = t0 - axis.slide * a0, q1 = t1 - axis.slide * a1, q2 = t2 - axis.slide * a2;
  axis.p0 = 0.5 * (q0 + cot * (a1 * q2 - a2 * q1));
  axis.p1 = 0.5 * (q1 + cot * (a2 * q0 - a0 * q2));
  axis.p2 = 0.5 * (q2 + cot * (a0 * q1 - a1 * q0));
  return axis;
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void NearestAxisPointsOf(const double* __restrict w, const double* __restrict x, const double* __restrict y,
                         const double* __restrict z, const double* __restrict tx, const double* __restrict ty,
                         const double* __restrict tz, const double* __restrict half_sine, std::size_t n,
                         double* __restrict px, double* __restrict py, double* __restrict pz) {
  for (std::size_t k = 0; k < n; ++k) {
    const Axis axis = AxisOf(w[k], x[k], y[k], z[k], half_sine[k], tx[k], ty[k], tz[k]);
    px[k] = axis.p0, py[k] = axis.p1, pz[k] = axis.p2;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void AxisLineFeaturesOf(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                        const double* __restrict tx, const double* __restrict ty, const double* __restrict tz,
                        const double* __restrict half_sine, std::size_t n, double c0, double c1, double c2,
                        double* __restrict w0, double* __restrict w1, double* __restrict w2, double* __restrict m0,
                        double* __restrict m1, double* __restrict m2, double* __restrict p0, double* __restrict p1,
                        double* __restrict p2, double* __restrict p_squared, double* __restrict slide_term) {
  for (std::size_t k = 0; k < n; ++k) {
    const double s = half_sine[k];
    const Axis axis = AxisAndSlideOf(x[k], y[k], z[k], s, tx[k], ty[k], tz[k]);
    const double a0 = axis.a0, a1 = axis.a1, a2 = axis.a2, slide = axis.slide;
    // The axis point nearest the centre, from the one nearest the origin, and its moment p x a.
    const double q0 = p0[k] - c0, q1 = p1[k] - c1, q2 = p2[k] - c2;
    const double along = a0 * q0 + a1 * q1 + a2 * q2;
    const double r0 = q0 - along * a0, r1 = q1 - along * a1, r2 = q2 - along * a2;
    w0[k] = a0, w1[k] = a1, w2[k] = a2;
    m0[k] = r1 * a2 - r2 * a1, m1[k] = r2 * a0 - r0 * a2, m2[k] = r0 * a1 - r1 * a0;
    p0[k] = r0, p1[k] = r1, p2[k] = r2;
    p_squared[k] = r0 * r0 + r1 * r1 + r2 * r2;
    const double slide_over_chord = slide / (2.0 * s);
    slide_term[k] = slide_over_chord * slide_over_chord;
  }
}

}  // namespace

void MotionsSinceFirst(const MotionArrays& g, MotionArrays& out) {
  out.resize(g.size());
  if (g.size() == 0) return;
  MotionsSinceOf(g.w.data(), g.x.data(), g.y.data(), g.z.data(), g.tx.data(), g.ty.data(), g.tz.data(), g.size(),
                 out.w.data(), out.x.data(), out.y.data(), out.z.data(), out.tx.data(), out.ty.data(), out.tz.data());
}

void RelativeMotionsSinceFirst(const MotionArrays& a, const MotionArrays& b, MotionArrays& out) {
  out.resize(a.size());
  if (a.size() == 0) return;
  RelativeMotionsSinceOf(a.w.data(), a.x.data(), a.y.data(), a.z.data(), a.tx.data(), a.ty.data(), a.tz.data(),
                         b.w.data(), b.x.data(), b.y.data(), b.z.data(), b.tx.data(), b.ty.data(), b.tz.data(),
                         a.size(), out.w.data(), out.x.data(), out.y.data(), out.z.data(), out.tx.data(),
                         out.ty.data(), out.tz.data());
}

void CanonicalTurns(MotionArrays& g, double* half_sine, double* shift_length) {
  CanonicalTurnsOf(g.w.data(), g.x.data(), g.y.data(), g.z.data(), g.tx.data(), g.ty.data(), g.tz.data(), g.size(),
                   half_sine, shift_length);
}

void NearestAxisPoints(const MotionArrays& turns, const double* half_sine, double* px, double* py, double* pz) {
  NearestAxisPointsOf(turns.w.data(), turns.x.data(), turns.y.data(), turns.z.data(), turns.tx.data(),
                      turns.ty.data(), turns.tz.data(), half_sine, turns.size(), px, py, pz);
}

void AxisLineFeatures(const MotionArrays& turns, const double* half_sine, const double* centre,
                      double* const* columns) {
  AxisLineFeaturesOf(turns.x.data(), turns.y.data(), turns.z.data(), turns.tx.data(), turns.ty.data(),
                     turns.tz.data(), half_sine, turns.size(), centre[0], centre[1], centre[2],
                     columns[0], columns[1], columns[2], columns[3], columns[4], columns[5], columns[6], columns[7],
                     columns[8], columns[9], columns[10]);
}

}  // namespace topo
