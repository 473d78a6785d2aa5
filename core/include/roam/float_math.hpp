// roam/float_math.hpp — single-precision sin, cos, atan2, exp, log and pow that core uses for
// float instead of the C library's.
//
// Why its own: on a Cortex-M4F, newlib's sinf/cosf (with the Payne–Hanek reduction for huge
// arguments and its 792-byte table of 2/π), powf, expf, logf and atan2f are ~8.8 KiB of the
// firmware's text and each call costs far more than the few fused multiply-adds below; and
// host and target run the same code (C libraries' float functions differ by an ulp from one
// to the next; what still differs is where a compiler fuses a multiply-add). double keeps
// <cmath>: it is the reference.
//
// What each is (polynomials evaluated in float, Horner form; coefficients are Taylor's except
// atan's, a least-squares fit on (0, tan²(π/8)]):
// - sin_cos(x): x = k·π/2 + r, |r| ≤ π/4, with π/2 in four parts (Cody–Waite) so that k·π/2
//   is exact while |k| < 2^14 (|x| < 25,700); Taylor of degree 9 (sin) and 10 (cos) on r.
//   Beyond that the reduction loses digits as any float reduction does (the angle itself is
//   that coarse); at |x| ≥ 2^23, where float angles are a radian apart, the result is NaN.
// - atan2(y, x): atan of min/max in [0, 1], reduced once more at tan(π/8) by
//   atan t = π/4 + atan((t − 1)/(t + 1)); u + u³·P(u²), P of degree 4 (least squares).
//   C's signed-zero and infinity cases.
// - exp(x): x = n·ln 2 + r, |r| ≤ ln2/2 (ln 2 in two parts), Taylor of degree 7, times 2^n.
//   +∞ above 88.72; 0 below −87.34 (results are not denormal: float's smallest normal).
// - log(x): x = m·2^e, m ∈ [√½, √2); s = (m − 1)/(m + 1), ln m = 2s(1 + s²/3 + … + s⁸/9);
//   e·ln 2 in two parts. Denormal x scaled first. C's cases for 0, < 0, ∞, NaN.
// - pow(x, y): e^(y ln x), with C's special cases (y = 0, x = 1, zero, infinite and negative
//   bases with integer y). The error grows with |y ln x| (ln's rounding, multiplied by y):
//   2 + 2.5·|y ln x| ulp, 1.3e−5 relative at a result of 1e38 — core's powers (Γ, ROAM's
//   weights) are small.
// Measured against double over dense sweeps (tests/unit/test_float_math.cpp; docs/algorithm.md
// §11): sin, cos within 2.5 ulp (and 1.2e−7 absolute) for |x| < 25,700, next to their zeros
// too; atan2 within 3 ulp; exp within 1.5 ulp; log within 2 ulp; pow as above. No table, one
// division in atan2 and one in log, no errno; not constexpr (std::memcpy does the bit casts).
#ifndef ROAM_FLOAT_MATH_HPP_INCLUDED
#define ROAM_FLOAT_MATH_HPP_INCLUDED

#include <cstdint>
#include <cstring>
#include <limits>

// exp, log and pow are out of line, and known to the optimizer as pure functions of their
// arguments: one copy per image instead of an inlined copy at each of core's calls (4.8 KiB
// less text on the M4F at -O2, for under 1% more instructions). sin_cos and atan2 stay inline:
// out of line they cost 3–12% more instructions in the firmware's workloads.
#if defined(__GNUC__) || defined(__clang__)
#define ROAM_FLOAT_MATH_OUT_OF_LINE __attribute__((noinline, const))
#else
#define ROAM_FLOAT_MATH_OUT_OF_LINE
#endif

namespace roam {
namespace float_math {

namespace detail {
static_assert(std::numeric_limits<float>::is_iec559 && sizeof(float) == 4, "float is IEEE binary32");

inline std::uint32_t bits_of(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
inline float float_of(std::uint32_t b) {
  float x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
inline float fabs(float x) { return float_of(bits_of(x) & 0x7fffffffu); }
inline bool sign_bit(float x) { return (bits_of(x) >> 31) != 0; }
inline float quiet_nan() { return std::numeric_limits<float>::quiet_NaN(); }
inline float infinity() { return std::numeric_limits<float>::infinity(); }

/// Nearest integer to v (ties away from zero) for |v| < 2^31.
inline std::int32_t round_to_int(float v) { return static_cast<std::int32_t>(v < 0.0f ? v - 0.5f : v + 0.5f); }

/// 2^n for n ∈ [−126, 127].
inline float power_of_two(std::int32_t n) { return float_of(static_cast<std::uint32_t>(n + 127) << 23); }
}  // namespace detail

struct SinCos {
  float sin;
  float cos;
};

/// sin x and cos x from one reduction.
inline SinCos sin_cos(float x) {
  if (!(detail::fabs(x) < 8388608.0f)) return {detail::quiet_nan(), detail::quiet_nan()};  // NaN, ±∞, |x| ≥ 2^23
  if (x == 0.0f) return {x, 1.0f};  // sin(−0) = −0 (the polynomial's sum would give +0)
  const std::int32_t k = detail::round_to_int(x * 0.636619772f);  // x / (π/2)
  const float kf = static_cast<float>(k);
  // π/2 = P1 + P2 + P3 + P4, P1…P3 with at most 10 significant bits: k·P1, k·P2 and k·P3 are
  // exact for |k| < 2^14, so r keeps its relative precision even next to a zero of sin or cos.
  constexpr float kP1 = 1.5703125f;                // 201 / 2^7
  constexpr float kP2 = 4.83989715576171875e-4f;   // 1015 / 2^21
  constexpr float kP3 = -1.62981450557708740e-7f;  // −175 / 2^30
  constexpr float kP4 = 6.07710063e-11f;
  const float r = (((x - kf * kP1) - kf * kP2) - kf * kP3) - kf * kP4;
  const float z = r * r;
  const float s =
      r + r * z * (-1.0f / 6 + z * (1.0f / 120 + z * (-1.0f / 5040 + z * (1.0f / 362880))));
  const float c = 1.0f + z * (-0.5f + z * (1.0f / 24 + z * (-1.0f / 720 + z * (1.0f / 40320 + z * (-1.0f / 3628800)))));
  switch (static_cast<std::uint32_t>(k) & 3u) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}
inline float sin(float x) { return sin_cos(x).sin; }
inline float cos(float x) { return sin_cos(x).cos; }

namespace detail {
/// atan t for t ∈ [0, 1].
inline float atan_unit(float t) {
  constexpr float kTanPiOver8 = 0.414213562f;
  constexpr float kPiOver4 = 0.785398163f;
  float base = 0.0f;
  float u = t;
  if (t > kTanPiOver8) {
    base = kPiOver4;
    u = (t - 1.0f) / (t + 1.0f);
  }
  const float z = u * u;
  const float p = -0.333333015f + z * (0.199978024f + z * (-0.142323256f + z * (0.105185598f + z * -0.0590240620f)));
  return base + (u + u * (z * p));
}
}  // namespace detail

/// The angle of (x, y) in [−π, π], with C's atan2 cases for zeros and infinities; NaN if either is.
inline float atan2(float y, float x) {
  if (y != y || x != x) return y + x;
  constexpr float kPi = 3.14159274f;
  constexpr float kPiOver2 = 1.57079637f;
  const float ax = detail::fabs(x);
  const float ay = detail::fabs(y);
  float a;
  if (ay == 0.0f && ax == 0.0f) {
    a = 0.0f;
  } else if (ax == detail::infinity() && ay == detail::infinity()) {
    a = 0.785398163f;
  } else if (ay > ax) {
    a = kPiOver2 - detail::atan_unit(ax / ay);
  } else {
    a = detail::atan_unit(ay / ax);
  }
  if (detail::sign_bit(x)) a = kPi - a;
  return detail::sign_bit(y) ? -a : a;
}

namespace detail {
/// e^x for x ∈ [−87.34, 88.72] (no range checks: exp and core's RBF kernel make them).
inline float exp_in_range(float x) {
  const std::int32_t n = round_to_int(x * 1.44269504f);  // x / ln 2, n ∈ [−126, 128]
  const float nf = static_cast<float>(n);
  // ln 2 = L1 + L2, L1 with 15 significant bits: n·L1 is exact.
  const float r = (x - nf * 0.693145752f) - nf * 1.42860677e-6f;
  const float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6 + r * (1.0f / 24 + r * (1.0f / 120 +
                                                                                     r * (1.0f / 720 + r * (1.0f / 5040)))))));
  if (n > 127) return (p * 2.0f) * power_of_two(127);
  return p * power_of_two(n);
}
}  // namespace detail

/// e^x.
ROAM_FLOAT_MATH_OUT_OF_LINE inline float exp(float x) {
  if (x != x) return x;
  if (x > 88.7228394f) return detail::infinity();
  if (x < -87.3365479f) return 0.0f;
  return detail::exp_in_range(x);
}

/// ln x.
ROAM_FLOAT_MATH_OUT_OF_LINE inline float log(float x) {
  if (x != x) return x;
  if (x < 0.0f) return detail::quiet_nan();
  if (x == 0.0f) return -detail::infinity();
  if (x == detail::infinity()) return x;
  std::int32_t e = 0;
  if (x < 1.17549435e-38f) {  // denormal: scale into the normal range
    x *= 8388608.0f;          // 2^23
    e = -23;
  }
  const std::uint32_t b = detail::bits_of(x);
  e += static_cast<std::int32_t>(b >> 23) - 127;
  float m = detail::float_of((b & 0x007fffffu) | 0x3f800000u);  // [1, 2)
  if (m > 1.41421356f) {
    m *= 0.5f;
    ++e;
  }
  const float s = (m - 1.0f) / (m + 1.0f);
  const float z = s * s;
  const float ln_m = 2.0f * s + 2.0f * s * (z * (1.0f / 3 + z * (1.0f / 5 + z * (1.0f / 7 + z * (1.0f / 9)))));
  const float ef = static_cast<float>(e);
  return ef * 0.693145752f + (ln_m + ef * 1.42860677e-6f);
}

/// x^y with C's special cases.
ROAM_FLOAT_MATH_OUT_OF_LINE inline float pow(float x, float y) {
  if (y == 0.0f || x == 1.0f) return 1.0f;
  if (x != x || y != y) return x + y;
  bool negate = false;
  if (detail::sign_bit(x)) {
    // A negative base has a real power only for an integer y (every float ≥ 2^24 is an even
    // one); −0 and −∞ have one for every y, negative for an odd integer.
    bool integer = true, odd = false;
    if (detail::fabs(y) < 16777216.0f) {
      const std::int32_t iy = static_cast<std::int32_t>(y);
      integer = static_cast<float>(iy) == y;
      odd = (iy & 1) != 0;
    }
    if (!integer && x != 0.0f && x != -detail::infinity()) return detail::quiet_nan();
    negate = integer && odd;
    x = -x;
    if (x == 1.0f) return negate ? -1.0f : 1.0f;
  }
  float r;
  if (x == 0.0f) {
    r = y > 0.0f ? 0.0f : detail::infinity();
  } else if (x == detail::infinity()) {
    r = y > 0.0f ? detail::infinity() : 0.0f;
  } else if (detail::fabs(y) == detail::infinity()) {
    r = (x < 1.0f) == (y > 0.0f) ? 0.0f : detail::infinity();
  } else {
    r = exp(y * log(x));
  }
  return negate ? -r : r;
}

}  // namespace float_math
}  // namespace roam

#endif  // ROAM_FLOAT_MATH_HPP_INCLUDED
