#include "kernel_rows.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstdint>
#include <cstring>
#include <limits>

// Built with -fno-trapping-math and -fno-math-errno (CMakeLists.txt): without the first GCC
// keeps the selects below as branches, without the second it keeps each square root a call that
// may set errno, and vectorises neither loop.

namespace topo {

namespace {

// d² of two axis lines, features f (one line) and c[.][r] (another), as AxisLineSquaredDistances
// states it.
inline float AxisLineSquaredDistance(const double* f, const double* const* c, std::size_t r, double parallel_sin2) {
  const double cosine = f[0] * c[0][r] + f[1] * c[1][r] + f[2] * c[2][r];
  const double reciprocal =
      f[0] * c[3][r] + f[1] * c[4][r] + f[2] * c[5][r] + f[3] * c[0][r] + f[4] * c[1][r] + f[5] * c[2][r];
  const double sin2 = 1.0 - cosine * cosine;
  const double w_dot_p = f[0] * c[6][r] + f[1] * c[7][r] + f[2] * c[8][r];
  const double parallel =
      std::max(f[9] + c[9][r] - 2.0 * (f[6] * c[6][r] + f[7] * c[7][r] + f[8] * c[8][r]) - w_dot_p * w_dot_p, 0.0);
  const double crossing = reciprocal * reciprocal / std::max(sin2, parallel_sin2);
  return static_cast<float>(0.5 * (sin2 > parallel_sin2 ? crossing : parallel) + f[10] + c[10][r]);
}

// The squared angle between the axes of unit vectors u and v, as AxisAngleSquared states it:
// asin(x) for 0 <= x <= 1/2 as x + x z P(z), z = x², P the minimax polynomial of Cephes' asinf
// (relative error about 2.5e-7); above 1/2 from asin(x) = pi/2 - 2 asin(sqrt((1 - x) / 2)).
inline float AxisAngleSquaredOf(float ux, float uy, float uz, float vx, float vy, float vz) {
  const auto asin_small = [](float x) {
    const float z = x * x;
    return x + x * z * ((((4.2163199048e-2F * z + 2.4181311049e-2F) * z + 4.5470025998e-2F) * z + 7.4953002686e-2F) * z +
                        1.6666752422e-1F);
  };
  constexpr float kHalfPi = 1.57079632679F;
  const float dx = ux - vx, dy = uy - vy, dz = uz - vz;
  const float sx = ux + vx, sy = uy + vy, sz = uz + vz;
  const float half_chord = 0.5F * std::sqrt(std::min(dx * dx + dy * dy + dz * dz, sx * sx + sy * sy + sz * sz));
  const float x = std::min(half_chord, 1.0F);
  const float far = kHalfPi - 2.0F * asin_small(std::sqrt(0.5F * (1.0F - x)));
  const float angle = 2.0F * (x > 0.5F ? far : asin_small(x));
  return angle * angle;
}

// atan(x) for 0 <= x <= 1: Cephes' atanf, its range reduced about tan(pi / 8) (relative error
// about 2e-7).
inline float AtanOfUnitRange(float x) {
  constexpr float kTanEighth = 0.414213562F, kQuarterPi = 0.785398163F;
  const bool reduce = x > kTanEighth;
  const float y = reduce ? (x - 1.0F) / (x + 1.0F) : x;
  const float z = y * y;
  const float p = (((8.05374449538e-2F * z - 1.38776856032e-1F) * z + 1.99777106478e-1F) * z - 3.33329491539e-1F) * z;
  return (reduce ? kQuarterPi : 0.0F) + y + y * p;
}

// log(x) for a normal x > 0: Cephes' logf, x = f 2^e with sqrt(1/2) <= f < sqrt(2) from the
// float's bits (relative error about 1e-7).
inline float LogOfNormal(float x) {
  std::int32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  std::int32_t e = ((bits >> 23) & 0xff) - 126;  // x = g 2^e, 1/2 <= g < 1
  bits = (bits & 0x807fffff) | 0x3f000000;
  float g;
  std::memcpy(&g, &bits, sizeof g);
  const bool low = g < 0.707106781F;
  e -= low ? 1 : 0;
  const float f = (low ? g + g : g) - 1.0F;
  const float z = f * f;
  float y = ((((((((7.0376836292e-2F * f - 1.1514610310e-1F) * f + 1.1676998740e-1F) * f - 1.2420140846e-1F) * f +
                 1.4249322787e-1F) * f - 1.6668057665e-1F) * f + 2.0000714765e-1F) * f - 2.4999993993e-1F) * f +
             3.3333331174e-1F) * f * z;
  const auto ef = static_cast<float>(e);
  y += -2.12194440e-4F * ef - 0.5F * z;
  return f + y + 0.693359375F * ef;
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
double SumLogTurnAngles(const double* s, const double* c, std::size_t n) {
  constexpr float kHalfPi = 1.57079632679F;
  // A block's logs in one vectorised pass, then summed in double (a floating-point sum is kept
  // in order, and so not vectorised).
  constexpr std::size_t kBlock = 256;
  std::array<float, kBlock> logs;
  double sum = 0.0;
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t count = std::min(kBlock, n - begin);
    for (std::size_t r = 0; r < count; ++r) {
      const auto sr = static_cast<float>(s[begin + r]), cr = static_cast<float>(c[begin + r]);
      const bool steep = sr > cr;
      const float ratio = steep ? cr / sr : sr / cr;
      const float half = steep ? kHalfPi - AtanOfUnitRange(ratio) : AtanOfUnitRange(ratio);
      // A turn below single precision's least normal (never one of rounding, about 1e-16) is
      // counted at it.
      logs[r] = LogOfNormal(std::max(2.0F * half, std::numeric_limits<float>::min()));
    }
    for (std::size_t r = 0; r < count; ++r) sum += static_cast<double>(logs[r]);
  }
  return sum;
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void AxisLineSquaredDistances(const double* const* columns, const double* features, std::size_t n,
                              double parallel_sin2, float* __restrict out) {
  for (std::size_t r = 0; r < n; ++r) out[r] = AxisLineSquaredDistance(features, columns, r, parallel_sin2);
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void AxisLinePairSquaredDistances(const double* const* columns, const std::size_t* a, const std::size_t* b, std::size_t n,
                                  double parallel_sin2, float* __restrict out) {
  std::array<const double*, kAxisLineFeatures> at;
  for (std::size_t r = 0; r < n; ++r) {
    std::array<double, kAxisLineFeatures> f;
    for (int c = 0; c < kAxisLineFeatures; ++c) {
      f[c] = columns[c][a[r]];
      at[c] = columns[c] + b[r];
    }
    out[r] = AxisLineSquaredDistance(f.data(), at.data(), 0, parallel_sin2);
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void AxisAngleSquared(const float* const* columns, const float* u, std::size_t n, float* __restrict out) {
  for (std::size_t r = 0; r < n; ++r) {
    out[r] = AxisAngleSquaredOf(u[0], u[1], u[2], columns[0][r], columns[1][r], columns[2][r]);
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void AxisAnglePairSquared(const float* const* columns, const std::size_t* a, const std::size_t* b, std::size_t n,
                          float* __restrict out) {
  const float *x = columns[0], *y = columns[1], *z = columns[2];
  for (std::size_t r = 0; r < n; ++r) out[r] = AxisAngleSquaredOf(x[a[r]], y[a[r]], z[a[r]], x[b[r]], y[b[r]], z[b[r]]);
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void PlaneSquaredDistances(const double* x, const double* y, double x0, double y0, std::size_t n,
                           float* __restrict out) {
  for (std::size_t r = 0; r < n; ++r) {
    const double dx = x[r] - x0, dy = y[r] - y0;
    out[r] = static_cast<float>(dx * dx + dy * dy);
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void WrappedAngleSquared(const double* a, double a0, std::size_t n, float* __restrict out) {
  constexpr double kTurn = 2.0 * std::numbers::pi, kPerTurn = 1.0 / kTurn;
  for (std::size_t r = 0; r < n; ++r) {
    double d = a[r] - a0;
    d -= kTurn * std::rint(d * kPerTurn);
    out[r] = static_cast<float>(d * d);
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void KernelRowMoments(const float* k, const float* w, std::size_t n, float* moments) {
  // Eight lanes as a GCC vector (GCC does not vectorise lane arrays in a loop by itself here).
  using Lanes = float __attribute__((vector_size(32)));
  constexpr std::size_t kLanes = 8;
  Lanes weighted{}, plain{}, squares{};
  std::size_t r = 0;
  for (; r + kLanes <= n; r += kLanes) {
    Lanes kr, wr;
    std::memcpy(&kr, k + r, sizeof kr);
    std::memcpy(&wr, w + r, sizeof wr);
    weighted += wr * kr;
    plain += kr;
    squares += kr * kr;
  }
  moments[0] = moments[1] = moments[2] = 0.0F;
  for (std::size_t j = 0; j < kLanes; ++j) {
    moments[0] += weighted[j];
    moments[1] += plain[j];
    moments[2] += squares[j];
  }
  for (; r < n; ++r) {
    moments[0] += w[r] * k[r];
    moments[1] += k[r];
    moments[2] += k[r] * k[r];
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void AddScaled(float* __restrict b, const float* k, std::size_t n, float c) {
  for (std::size_t r = 0; r < n; ++r) b[r] += c * k[r];
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
void ExpScaled(float* __restrict x, std::size_t n, float scale) {
  // e^a = 2^y, y = a log2(e) = k + g with k = round(y), |g| <= 1/2; 2^g = e^(g ln 2) by its Taylor
  // series to degree 6 (remainder below 1.3e-7), 2^k by building the float's exponent bits.
  constexpr float kLog2e = 1.44269504F, kLn2 = 0.693147181F;
  constexpr float kRound = 12582912.0F;  // 1.5 * 2^23: adding it rounds to an integer, held in
  constexpr std::int32_t kRoundBits = 0x4B400000;  // the low mantissa bits of these bits
  const float log2_scale = scale * kLog2e;
  for (std::size_t i = 0; i < n; ++i) {
    const float y = std::max(x[i] * log2_scale, -127.0F);  // 2^-127 builds as 0
    const float rounded = y + kRound;
    const float z = (y - (rounded - kRound)) * kLn2;
    const float two_g =
        1.0F + z * (1.0F + z * (0.5F + z * (1.0F / 6 + z * (1.0F / 24 + z * (1.0F / 120 + z * (1.0F / 720))))));
    std::int32_t bits;
    std::memcpy(&bits, &rounded, sizeof bits);
    bits = (bits - kRoundBits + 127) << 23;
    float two_k;
    std::memcpy(&two_k, &bits, sizeof two_k);
    x[i] = two_g * two_k;
  }
}

}  // namespace topo
