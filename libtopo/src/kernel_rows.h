// The MI estimators' innermost loops: one sample against a row of others. They are plain loops so that
// the compiler vectorises them, built for x86-64-v4 (AVX-512) and x86-64-v3 (AVX2, FMA) beside the
// baseline and picked at run time (GCC target_clones; the results are the same bits on each, as
// measured on the MI matrices of `synth random` and `synth humanoid`). AVX-512 over AVX2 took the
// 3-D MI from 44 to 35 ms (sampled) and 1.40 to 0.89 s (exact) on the AMD EPYC (Zen 5) these
// figures come from. Eigen's float exp is scalar without SSE4.1 and glibc's expf is scalar:
// measured, 2.9 ns an element against 0.4 here; glibc's acos is scalar too.
#pragma once

#include <cstddef>

namespace topo {

// An axis line's features, as AxisLines stores them: unit direction w, moment m = p x w, the
// nearest point p, |p|², and the slide term (slide / s)².
inline constexpr int kAxisLineFeatures = 11;

// out[r] = d² of the line with `features` from line r of `columns` (kAxisLineFeatures arrays of
// n): D²/2 + both slide terms, where D² = (w1.m2 + w2.m1)² / sin² of the axes' angle, or for axes
// within parallel_sin2 of parallel, |p1 - p2|² - (w1.p2)² (p2.w2 = 0).
// Double precision inside: exact motion puts axes through a joint to within 1e-10 of a metre-sized
// scene, which single precision would blur to 1e-4 and a bandwidth of 1e-6 would then see as far.
void AxisLineSquaredDistances(const double* const* columns, const double* features, std::size_t n,
                              double parallel_sin2, float* __restrict out);
// out[r] = the same d² between lines a[r] and b[r] of `columns`.
void AxisLinePairSquaredDistances(const double* const* columns, const std::size_t* a, const std::size_t* b, std::size_t n,
                                  double parallel_sin2, float* __restrict out);

// out[r] = the squared angle between the axes (both ways one axis) of unit vector u and of unit
// vector r of `columns` (3 arrays of n): 2 asin(min(|u - v|, |u + v|) / 2), from the chord so
// that small angles keep their precision, where acos(|u.v|) would lose it near 1.
void AxisAngleSquared(const float* const* columns, const float* u, std::size_t n, float* __restrict out);
// out[r] = the same between unit vectors a[r] and b[r] of `columns`.
void AxisAnglePairSquared(const float* const* columns, const std::size_t* a, const std::size_t* b, std::size_t n,
                          float* __restrict out);

// out[r] = (x[r] - x0)² + (y[r] - y0)², differenced in double precision (an exact joint's centres
// agree to rounding, and the 2-D bandwidth's floor is 1e-6).
void PlaneSquaredDistances(const double* x, const double* y, double x0, double y0, std::size_t n,
                           float* __restrict out);

// out[r] = the square of a[r] - a0 wrapped into [-pi, pi]: angles in double precision, whose
// difference is taken before it is rounded to single.
void WrappedAngleSquared(const double* a, double a0, std::size_t n, float* __restrict out);

// sum_r log theta_r, theta_r = 2 atan2(s[r], c[r]) the angle of a turn whose unit quaternion has
// vector part of norm s[r] > 0 and scalar part c[r] >= 0: in single precision inside (about 3e-7
// of theta; theta below 1.2e-38, the least normal float, counts as that), summed in double.
double SumLogTurnAngles(const double* s, const double* c, std::size_t n);

// moments = {sum_r w[r] k[r], sum_r k[r], sum_r k[r]²}: a row of kernel values and their weights,
// summed in eight single-precision lanes (a sum kept in order is not vectorised).
void KernelRowMoments(const float* k, const float* w, std::size_t n, float* moments);

// b[r] += c k[r].
void AddScaled(float* __restrict b, const float* k, std::size_t n, float c);

// x[i] <- exp(a), a = scale * x[i] <= 0, to 6e-8 |a| + 3e-7 relative; 0 below e^-88.
void ExpScaled(float* __restrict x, std::size_t n, float scale);

}  // namespace topo
