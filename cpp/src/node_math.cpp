// SPDX-License-Identifier: MIT
// The batched transcendental functions of detail/node_math.hpp. Each kernel is the branch-free form of the FreeBSD
// msun (fdlibm) algorithm: sin and cos by a three-part Cody-Waite reduction by pi/2 and the k_sin/k_cos minimax
// polynomials, exp by e_exp's reduction by ln 2 and its rational form, x^e from the e_log reduction x = 2^k m,
// m in [sqrt(1/2), sqrt(2)), and its polynomial for log m. The few arguments a kernel does not cover
// (huge angles, results below the normal range, NaN, infinities) are redone with the C library's functions.

#include "terrawheel/detail/node_math.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__GNUC__) || defined(__clang__)
#define TERRAWHEEL_NODE_INLINE [[gnu::always_inline]] inline
#else
#define TERRAWHEEL_NODE_INLINE inline
#endif
#ifndef TERRAWHEEL_NODE_AVX2  // -DTERRAWHEEL_NODE_AVX2=0: the baseline kernels alone
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TERRAWHEEL_NODE_AVX2 1
#else
#define TERRAWHEEL_NODE_AVX2 0
#endif
#endif

namespace terrawheel {
namespace detail {
namespace {

using u64 = std::uint64_t;
TERRAWHEEL_NODE_INLINE u64 bits_of(double x) noexcept {
  u64 u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
TERRAWHEEL_NODE_INLINE double from_bits(u64 u) noexcept {
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

constexpr double shifter = 0x1.8p52;  // x + shifter - shifter rounds x to the nearest integer (|x| < 2^51)
constexpr double sincos_limit = 1e5;  // the reduction by pi/2 below is exact to ~2^-110 for |x| below this
constexpr double exp_min = -708.0, exp_max = 709.0;  // e^x normal, 2^k representable

/// sin and cos of x (|x| <= sincos_limit): x = k pi/2 + r, |r| <= pi/4, and the quadrant from k.
TERRAWHEEL_NODE_INLINE void sincos1(double x, double& s, double& c) noexcept {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00, pio2_2 = 6.07710050630396597660e-11,
                   pio2_2t = 2.02226624879595063154e-21;
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double shifted = x * two_over_pi + shifter, k = shifted - shifter;
  const double t = x - k * pio2_1, w2 = k * pio2_2, r0 = t - w2;
  const double w = k * pio2_2t - ((t - r0) - w2), r = r0 - w;
  const double z = r * r, v = z * z;
  const double ps = S2 + z * (S3 + z * S4) + z * v * (S5 + z * S6);
  const double sr = r + z * r * (S1 + z * ps);
  const double pc = z * (C1 + z * (C2 + z * C3)) + v * v * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z, one_hz = 1.0 - hz;
  const double cr = one_hz + (((1.0 - one_hz) - hz) + z * pc);
  const u64 q = bits_of(shifted);  // k in the low bits: the quadrant is k mod 4
  const double sa = (q & 1) ? cr : sr, ca = (q & 1) ? sr : cr;
  s = (q & 2) ? -sa : sa;
  c = ((q + 1) & 2) ? -ca : ca;
}

/// log m of a positive normal x = 2^k m, m in [sqrt(1/2), sqrt(2)), and k.
TERRAWHEEL_NODE_INLINE double log_mantissa(double x, double& k) noexcept {
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01, Lg3 = 2.857142874366239149e-01,
                   Lg4 = 2.222219843214978396e-01, Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  constexpr u64 sqrt_half = 0x3fe6a09e667f3bcdULL;  // the bits of sqrt(1/2): m >= sqrt(2) carries into k
  const u64 u = bits_of(x) + (0x3ff0000000000000ULL - sqrt_half);
  k = from_bits((u >> 52) | 0x4330000000000000ULL) - (0x1p52 + 1023.0);
  const double m = from_bits((u & 0x000fffffffffffffULL) + sqrt_half);
  const double f = m - 1.0, s = f / (2.0 + f), z = s * s, w = z * z;
  const double t1 = w * (Lg2 + w * (Lg4 + w * Lg6)), t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const double hfsq = 0.5 * f * f;
  return f - (hfsq - s * (hfsq + t2 + t1));
}

/// e^x for exp_min <= x <= exp_max: x = k ln 2 + r, |r| <= ln(2) / 2.
TERRAWHEEL_NODE_INLINE double exp1(double x) noexcept {
  constexpr double inv_ln2 = 1.44269504088896338700e+00;
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  const double shifted = x * inv_ln2 + shifter, k = shifted - shifter;
  const double hi = x - k * ln2_hi, lo = k * ln2_lo, r = hi - lo, t = r * r;
  const double c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  return y * from_bits((bits_of(shifted) + 1023) << 52);  // y 2^k: k + 1023 in the exponent field
}

TERRAWHEEL_NODE_INLINE bool log_covers(double x) noexcept { return x >= 0x1p-1022 && x <= 0x1.fffffffffffffp1023; }

TERRAWHEEL_NODE_INLINE void sincos_n(const double* x, double* s, double* c, int n) noexcept {
  for (int i = 0; i < n; ++i) sincos1(x[i], s[i], c[i]);
  for (int i = 0; i < n; ++i)
    if (!(std::abs(x[i]) <= sincos_limit)) s[i] = std::sin(x[i]), c[i] = std::cos(x[i]);
}

TERRAWHEEL_NODE_INLINE void exp_n(const double* x, double* out, int n) noexcept {
  for (int i = 0; i < n; ++i) out[i] = exp1(x[i]);
  for (int i = 0; i < n; ++i)
    if (!(x[i] >= exp_min && x[i] <= exp_max)) out[i] = std::exp(x[i]);
}

/// x^e = 2^n exp(f) with n = round(k e_hi) and f = (k e_hi - n + k e_lo) ln 2 + e log m, where e_hi is e to 26
/// bits (k e_hi is then exact): f is small, so its rounding costs a few units in the last place, where
/// exp(e log x) would lose |e log x| of them.
TERRAWHEEL_NODE_INLINE void cpow_n(const double* x, double e, double* out, int n) noexcept {
  constexpr double ln2 = 6.93147180559945286227e-01;
  const double e_hi = from_bits(bits_of(e) & 0xfffffffff8000000ULL), e_lo = e - e_hi;
  double whole[node_batch], f[node_batch];
  for (int i = 0; i < n; ++i) {
    double k;
    const double log_m = log_mantissa(x[i], k), a = k * e_hi, shifted = a + shifter;
    whole[i] = shifted - shifter;
    f[i] = ((a - whole[i]) + k * e_lo) * ln2 + e * log_m;
    out[i] = exp1(f[i]) * from_bits((bits_of(shifted) + 1023) << 52);
  }
  // the C library where 2^n is not normal, or where |f| is large enough for its rounding to cost more than a few
  // ulp (|e| > 10 or so: the laws' exponents are at most 5)
  for (int i = 0; i < n; ++i)
    if (!(x[i] > 0.0)) out[i] = 0.0;
    else if (!log_covers(x[i]) || !(std::abs(whole[i]) <= 1000.0 && std::abs(f[i]) <= 4.0)) out[i] = std::pow(x[i], e);
}

void sincos_baseline(const double* x, double* s, double* c, int n) noexcept { sincos_n(x, s, c, n); }
void exp_baseline(const double* x, double* out, int n) noexcept { exp_n(x, out, n); }
void cpow_baseline(const double* x, double e, double* out, int n) noexcept { cpow_n(x, e, out, n); }
#if TERRAWHEEL_NODE_AVX2
[[gnu::target("avx2")]] void sincos_avx2(const double* x, double* s, double* c, int n) noexcept {
  sincos_n(x, s, c, n);
}
[[gnu::target("avx2")]] void exp_avx2(const double* x, double* out, int n) noexcept { exp_n(x, out, n); }
[[gnu::target("avx2")]] void cpow_avx2(const double* x, double e, double* out, int n) noexcept {
  cpow_n(x, e, out, n);
}
/// Whether this processor runs AVX2 (asked once; a constant afterwards).
bool avx2() noexcept {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

}  // namespace

void node_sincos(const double* x, double* s, double* c, int n) noexcept {
#if TERRAWHEEL_NODE_AVX2
  if (avx2()) return sincos_avx2(x, s, c, n);
#endif
  sincos_baseline(x, s, c, n);
}

void node_exp(const double* x, double* out, int n) noexcept {
#if TERRAWHEEL_NODE_AVX2
  if (avx2()) return exp_avx2(x, out, n);
#endif
  exp_baseline(x, out, n);
}

void node_cpow(const double* x, double e, double* out, int n) noexcept {
  if (e == 0.0) {  // x^0 = 1 for x > 0, also where log x is infinite
    for (int i = 0; i < n; ++i) out[i] = x[i] > 0.0 ? 1.0 : 0.0;
    return;
  }
#if TERRAWHEEL_NODE_AVX2
  if (avx2()) return cpow_avx2(x, e, out, n);
#endif
  cpow_baseline(x, e, out, n);
}

}  // namespace detail
}  // namespace terrawheel
