// roam/fixed_point.hpp — a saturating binary fixed-point scalar (Q16.16 by default) that the
// whole core runs with on a CPU without an FPU (Cortex-M3), with its <limits>, Eigen and
// roam::math glue. Include it next to <roam/roam.hpp>; nothing else in core depends on it.
//
//   using S = roam::q16_16;
//   roam::Scene<S, 2, 4> scene = ...;                  // exactly as with float or double
//   roam::reset_fixed_point_overflows();
//   const roam::Result<S, 2> r = roam::evaluate(scene, x);
//   if (!r.ok() || roam::fixed_point_overflows() != 0) command_stop();
//
// Representation. `Fixed<Storage, FracBits>` holds a 32-bit two's-complement integer `raw` and
// means raw / 2^FracBits: Q16.16 covers [−32768, 32768) in steps of 2^−16 ≈ 1.5e−5. Products
// and quotients are formed in 64 bits. Generated headers write tables as raw integers
// (`Fixed::from_raw`); literals in code use the explicit constexpr constructors
// (`q16_16(0.3)`, `q16_16(2)`), which round to nearest and saturate.
//
// Arithmetic. +, −, ×, ÷, unary −, the compound assignments and every conversion into the
// type saturate: a result beyond the range becomes the largest or the lowest value, never a
// wrapped one (no undefined behaviour anywhere). × and ÷ round to nearest, ties away from zero,
// so (−a)·b = −(a·b) exactly. Division by zero gives the largest value of the dividend's sign
// (0 for 0/0). Comparisons are those of the raw integers.
//
// Overflow counter. Every saturation — of an operation, a conversion, or a math function
// (exp of a large argument, log or sqrt of a negative number, log(0), division by zero) — is
// counted in one global, `fixed_point_overflows()`, cleared with `reset_fixed_point_overflows()`.
// The counter itself saturates at 2^32 − 1: it never wraps back to "no overflow". It is a plain
// global, not an atomic, by design: on a microcontroller the evaluator runs in one context (the
// control loop), a lock-free atomic read-modify-write needs LDREX/STREX (absent on Cortex-M0)
// and would cost on a path that is otherwise a compare and a branch, and the counter is a
// diagnostic whose only failure mode under concurrent use is an under-count. Read and reset it
// from the context that evaluates; on a host with several evaluating threads, read it only as
// "some thread saturated". An out-of-range literal in a constant expression does not count:
// it fails to compile (the counting branch is not a constant expression).
//
// Integer only. No function below uses a floating-point type except the constexpr constructor
// from a floating literal and the explicit conversions to float/double for the host. The
// literal constructor is forced inline, so `S(0.3)` folds to an integer constant at -O1 and
// above even outside constant expressions (at -O0 it is a run-time double operation: on an
// FPU-less MCU build with optimization, or write tables with `Fixed::from_raw`). The math
// functions (sqrt, exp, log, pow, sin, cos, atan2, abs, isfinite) are hidden friends found by
// argument-dependent lookup from roam::math::* and from Eigen; they are constexpr (the tests
// evaluate them at compile time), and tests/unit/fixed_point_integer_only.cpp builds a full
// evaluation with GCC's -mgeneral-regs-only, which rejects any floating-point instruction.
// Accuracy in Q16.16 (measured by tests/unit/test_fixed_point.cpp): every function within
// 0.5 LSB, i.e. correctly rounded from an internal result good to ~1e−9 (Q2.30 or finer: for
// atan2 a 17-entry table of atan(i/16) and a degree-4 Taylor polynomial at each entry, Taylor
// polynomials of degree 10–11 for sin/cos, a 13-entry table and degree 4 for exp — 0.50006 LSB at every input, 2.2e−9
// relative above 1 — a 32-entry table and degree 5 for log), plus, for results above 1, 2.2e−9 (exp) and 5e−9 (pow, |b| ≤ 4) relative.
// ÷ and sqrt are exact (the correctly rounded quotient and root, bit for bit those of 64-bit
// integer division and a digit-by-digit root: tested at every divisor near a power of two,
// every divisor below 2^16, every radicand below 2^22 and millions of random operands).
// pow(a, b) is e^(b ln a): the ~1e−9 error of ln a is multiplied by b, so in general pow is
// within 1e−8 + 2e−9·|b| relative (3.4e−5 at |b| = 32767; the fuzz target checks this).
//
// Norms. Eigen's v.norm() squares every coefficient in the scalar type: squares below one LSB
// vanish (‖(0.003, 0.001)‖ comes out 0, a unit vector built from it is garbage) and squares
// above the range saturate (‖v‖ > 181 in Q16.16). roam::math::norm, which core uses wherever a
// vector can be short or long, is specialized below to sum the exact squares of the raw values
// in 64 bits and take a correctly rounded integer square root.
//
// Cost on Cortex-M. No function makes a 64-bit division: ÷ takes a reciprocal from a 128-entry
// seed table and two Newton steps (Cortex-M0, host) or 16-bit quotient digits from the 32-bit
// UDIV (M3/M4; one or two UDIVs when the numerator or the divisor is short), sqrt a reciprocal
// square root from a 96-entry table, two Newton steps and one correction step (M0, host) or the
// top word's root from UDIV Newton steps and one digit more (M3/M4), and all then correct the
// result exactly (a few compares, rarely a step) — every core computes the same bits. + and −
// are the 32-bit operation and its overflow flag. M3/M4 multiply 32×32→64 in one instruction
// (SMULL/UMULL); ARMv6-M (Cortex-M0) has no such product, and every one here is formed from
// four 16×16 MULS instead of the generic 64×64 library multiply. Instructions per call on the
// firmware images (QEMU, `bench primitive`, through a function pointer), Cortex-M3 / M0:
// × 16 / 70, ÷ 44 / 413, sqrt 84 / 552, exp 106 / 462, log 111 / 489, sin and cos 163 / 905,
// atan2 128 / 661, pow 290 / 1320; a 2D unit vector (a short v: doubled, its norm, one
// reciprocal) 307 / 1494.
// A learned model's RBF sums (math::rbf_sum), vector quotients (math::divide) and unit vectors
// (math::unit) have forms of their own here (below), as accurate or more for fewer instructions. The math helpers are out
// of line (one copy per image). Tables should still hold reciprocals (multiply by 1/scale
// instead of dividing by scale) wherever the value is known in advance.
//
// Rounding right shifts use only non-negative operands; atan2's polynomial and the RBF sum's
// distances rely on arithmetic right shift of negative integers (implementation-defined before
// C++20, arithmetic on every compiler roam supports; a static_assert checks it).
//
// Formulas: docs/algorithm.md §8.
#ifndef ROAM_FIXED_POINT_HPP_INCLUDED
#define ROAM_FIXED_POINT_HPP_INCLUDED

#include "roam/math.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <type_traits>

// Forces the floating-literal constructor inline so that the optimizer folds `S(0.3)` to an
// integer constant even where it is not a constant expression (GCC at -Os otherwise emits a
// runtime double multiply: a soft-float call on an FPU-less MCU).
#if defined(__GNUC__) || defined(__clang__)
#define ROAM_FIXED_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define ROAM_FIXED_ALWAYS_INLINE inline
#endif

// The math helpers stay out of line: one copy per image instead of an inlined copy in every
// template instance that calls them (a call costs a few instructions against their tens to
// hundreds; on a Cortex-M3 image it saves kilobytes of text).
#if defined(__GNUC__) || defined(__clang__)
#define ROAM_FIXED_OUT_OF_LINE __attribute__((noinline))
#else
#define ROAM_FIXED_OUT_OF_LINE
#endif

namespace roam {

// ---- the overflow counter -------------------------------------------------------------------

namespace fixed_detail {

/// Saturations since the last reset (see the header comment: a global, not thread-safe).
inline std::uint32_t overflow_count = 0;

inline void note_overflow() {
  if (overflow_count != 0xFFFFFFFFu) ++overflow_count;
}

}  // namespace fixed_detail

/// Number of fixed-point saturations (overflows, divisions by zero, domain errors, saturating
/// conversions) since the last reset; sticks at 2^32 − 1.
inline std::uint32_t fixed_point_overflows() { return fixed_detail::overflow_count; }

/// Clears the fixed-point overflow counter.
inline void reset_fixed_point_overflows() { fixed_detail::overflow_count = 0; }

// ---- integer helpers and constants ----------------------------------------------------------

namespace fixed_detail {

static_assert((-7 >> 1) == -4, "roam::Fixed needs arithmetic right shift of negative integers");

/// v / 2^s rounded to nearest, ties away from zero; s in [1, 62], |v| < 2^63 − 2^(s−1).
constexpr std::int64_t round_shift(std::int64_t v, int s) {
  const std::int64_t half = std::int64_t(1) << (s - 1);
  return v >= 0 ? (v + half) >> s : -((-v + half) >> s);
}

/// round_shift for a 32-bit v (s in [1, 30], |v| < 2^31 − 2^(s−1)): the same value without
/// 64-bit arithmetic.
constexpr std::int32_t round_shift32(std::int32_t v, int s) {
  const std::int32_t half = std::int32_t(1) << (s - 1);
  return v >= 0 ? std::int32_t((v + half) >> s) : std::int32_t(-((half - v) >> s));
}

/// Number of significant bits of v (0 for 0).
constexpr int bit_length(std::uint64_t v) {
#if defined(__GNUC__) || defined(__clang__)
  return v == 0 ? 0 : 64 - __builtin_clzll(v);
#else
  int n = 0;
  while (v != 0) {
    v >>= 1;
    ++n;
  }
  return n;
#endif
}

constexpr std::uint64_t magnitude(std::int64_t v) {
  return v < 0 ? std::uint64_t(0) - std::uint64_t(v) : std::uint64_t(v);
}

/// v · 2^s for s ≥ 0 without shifting a negative number (undefined before C++20).
constexpr std::int64_t scale_up(std::int64_t v, int s) { return v * (std::int64_t(1) << s); }

// Constants, correctly rounded (computed with 60-digit decimal arithmetic).
constexpr std::int64_t kLn2Q58 = 199786072581291495;       // ln 2 · 2^58
constexpr std::int64_t kInvLn2Q30 = 1549082005;            // 1/ln 2 · 2^30
constexpr std::int64_t kHalfPiQ62 = 7244019458077122842;   // π/2 · 2^62
constexpr std::int64_t kTwoOverPiQ30 = 683565276;          // 2/π · 2^30
constexpr std::int32_t kOneQ30 = std::int32_t(1) << 30;

// log: for m in [1 + i/32, 1 + (i+1)/32), kLogRecip[i] ≈ 1/(1 + (i + 1/2)/32) · 2^30 and
// kLogNegLn[i] = −ln(kLogRecip[i] / 2^30) · 2^30 (of the rounded reciprocal, so that the table
// itself adds only the last rounding). m · kLogRecip[i] is within 1 ± 0.0154.
constexpr std::int32_t kLogRecip[32] = {
    1057222719, 1025663832, 995934445, 967879954, 941362695, 916259690, 892460737, 869866794,
    848388602,  827945503,  808464432, 789879043, 772128952, 755159085, 738919105, 723362913,
    708448214,  694136129,  680390859, 667179386, 654471207, 642238100, 630453915, 619094385,
    608136962,  597560667,  587345955, 577474594, 567929560, 558694933, 549755814, 541098242};
constexpr std::int32_t kLogNegLn[32] = {
    16647494,  49187615,  80770534,  111450959, 141279038, 170300854, 198558849, 226092199,
    252937143, 279127266, 304693756, 329665621, 354069895, 377931807, 401274939, 424121372,
    446491802, 468405661, 489881214, 510935649, 531585167, 551845049, 571729724, 591252841,
    610427312, 629265371, 647778619, 665978070, 683874180, 701476899, 718795691, 735839570};

// exp: e^(j/16) · 2^30, j = −6 … 6, correctly rounded.
inline constexpr std::int32_t kExpSixteenthsQ30[13] = {
    737971244,  785566300,  836230973,  890163238,  947573834,  1008687096, 1073741824,
    1142992222, 1216708887, 1295179868, 1378711793, 1467631064, 1562285135};

// atan2: atan(i/16) · 2^30, i = 0 … 16, and constants, correctly rounded.
inline constexpr std::int32_t kAtanSixteenthsQ30[17] = {
    0,         67021687,  133525159, 199015846, 263043837, 325220151, 385227074, 442822340, 497837829,
    550173994, 599791448, 646701114, 690954054, 732631822, 771837835, 808690030, 843314857};
constexpr std::int64_t kHalfPiQ30 = 1686629713;  // π/2 · 2^30
constexpr std::int64_t kPiQ30 = 3373259426;      // π · 2^30
/// Taylor coefficients of atan at a = i/16, c_k = (−1)^(k+1) Im((i/(1 + i a))^k)/k · 2^30, k = 1…4:
/// atan(a + u) = atan a + c1 u + c2 u² + c3 u³ + c4 u⁴ for |u| ≤ 1/32 within 6e−9 (the u⁵ term).
inline constexpr std::int32_t kAtanTaylorQ30[17][4] = {
    {1073741824, 0, -357913941, 0},
    {1069563840, -66587632, -349606660, 65812361},
    {1057222719, -130119719, -325632938, 124175789},
    {1037275121, -187883795, -288639927, 169174342},
    {1010580540, -237783657, -242446081, 197467396},
    {978213192, -278494859, -191345459, 208572232},
    {941362695, -309489105, -139434970, 204428908},
    {901239039, -330946795, -90112601, 188524940},
    {858993459, -343597384, -45812984, 164926744},
    {815661445, -348531893, -7967319, 137486716},
    {772128952, -347024248, 22875007, 109351411},
    {729119117, -340384521, 46840150, 82767690},
    {687194767, -329853488, 64504682, 59109745},
    {646771546, -316537604, 76694722, 39030729},
    {608136962, -301377610, 84329849, 22658196},
    {571471740, -285141825, 88315583, 9780756},
    {536870912, -268435456, 89478485, 0}};

// The RBF kernel's exponential: 2^(−(i + 1/2)/32) · 2^31, i = 0 … 31, correctly rounded.
inline constexpr std::uint32_t kExp2NegMidQ31[32] = {
    2124350982, 2078830522, 2034285470, 1990694927, 1948038440, 1906295993, 1865448001, 1825475297,
    1786359126, 1748081133, 1710623359, 1673968228, 1638098541, 1602997467, 1568648537, 1535035634,
    1502142985, 1469955159, 1438457051, 1407633882, 1377471191, 1347954824, 1319070932, 1290805962,
    1263146652, 1236080024, 1209593378, 1183674286, 1158310587, 1133490379, 1109202018, 1085434106};
constexpr std::int64_t kLn2Q30 = 744261118;  // ln 2 · 2^30

/// Leading zeros of a non-zero 32-bit value (ARMv6-M has no CLZ: there it is a library call).
constexpr int clz32(std::uint32_t v) {
#if defined(__GNUC__) || defined(__clang__)
  return __builtin_clz(v);
#else
  int n = 0;
  while ((v & 0x80000000u) == 0) {
    v <<= 1;
    ++n;
  }
  return n;
#endif
}

/// a · b for 32-bit operands from four 16 × 16-bit products (what ARMv6-M, without a 64-bit
/// product, runs instead of the generic 64 × 64 library multiply).
constexpr std::uint64_t mul_u32_by_halves(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
  const std::uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
  const std::uint32_t mid = (ll >> 16) + (lh & 0xFFFFu) + (hl & 0xFFFFu);  // < 3 · 2^16
  const std::uint32_t lo = (mid << 16) | (ll & 0xFFFFu);
  const std::uint32_t hi = hh + (lh >> 16) + (hl >> 16) + (mid >> 16);
  return (std::uint64_t(hi) << 32) | lo;
}

/// a · b for signed 32-bit operands from the unsigned product, its high word corrected for the
/// operands' signs (two's complement).
constexpr std::int64_t mul_s32_by_unsigned(std::int32_t a, std::int32_t b) {
  const std::uint64_t p = mul_u32_by_halves(std::uint32_t(a), std::uint32_t(b));
  const std::uint32_t hi = std::uint32_t(p >> 32) - (a < 0 ? std::uint32_t(b) : 0u) - (b < 0 ? std::uint32_t(a) : 0u);
  const std::uint64_t u = (std::uint64_t(hi) << 32) | std::uint32_t(p);
  // Back to signed without an implementation-defined conversion.
  return u >> 63 ? -std::int64_t(~u) - 1 : std::int64_t(u);
}

/// a · b, 32 × 32 → 64 bits: one UMULL / SMULL on ARMv7-M, the above on ARMv6-M.
constexpr std::uint64_t mul_u32(std::uint32_t a, std::uint32_t b) {
#if defined(__ARM_ARCH_6M__)
  return mul_u32_by_halves(a, b);
#else
  return std::uint64_t(a) * b;
#endif
}
constexpr std::int64_t mul_s32(std::int32_t a, std::int32_t b) {
#if defined(__ARM_ARCH_6M__)
  return mul_s32_by_unsigned(a, b);
#else
  return std::int64_t(a) * b;
#endif
}

/// Seeds for the reciprocal: for dn in [2^31, 2^32) with bits 30…24 equal to i, 1/D for the
/// interval's midpoint D = (257 + 2i)/512, as 2^15/D = 2^24/(257 + 2i), rounded (relative error
/// ≤ 2^−8 over the interval).
struct RecipSeeds {
  std::uint16_t v[128] = {};
  constexpr RecipSeeds() {
    for (int i = 0; i < 128; ++i) v[i] = std::uint16_t(((1u << 25) / std::uint32_t(257 + 2 * i) + 1) / 2);
  }
};
inline constexpr RecipSeeds kRecipSeeds{};

/// 1/D · 2^31 for D = dn / 2^32 in [0.5, 1) (dn ≥ 2^31), in (2^31, 2^32), relative error
/// ≤ 2^−30: the seed, then two Newton steps y ← y + y(1 − Dy) (2^−8 → 2^−16 → 2^−30). Every
/// product is 32 × 32 bits (y is kept below 2^32: 1/D = 2 only for dn = 2^31).
constexpr std::uint32_t reciprocal_q31(std::uint32_t dn) {
  std::uint32_t y = std::uint32_t(kRecipSeeds.v[(dn >> 24) & 0x7Fu]) << 16;
  for (int step = 0; step < 2; ++step) {
    const std::uint32_t dy = std::uint32_t(mul_u32(dn, y) >> 32);  // D·y ≈ 2^31
    const bool below = dy < 0x80000000u;                            // y < 1/D: step up
    const std::uint32_t e = below ? 0x80000000u - dy : dy - 0x80000000u;  // < 2^24
    const std::uint64_t t = mul_u32(y, e) >> 31;
    const std::uint64_t next = below ? std::uint64_t(y) + t : std::uint64_t(y) - t;
    y = next > 0xFFFFFFFFu ? 0xFFFFFFFFu : std::uint32_t(next);
  }
  return y;
}

/// floor(num / d) for d ≥ 1 when the quotient is below 2^32, else 2^32 (the caller saturates):
/// a quotient from the reciprocal, then corrected exactly by the remainder — the result of a
/// 64-by-32-bit division, without one (software on every Cortex-M). num < 2^60.
/// divide_by_reciprocal: the quotient given d's leading zeros s and y = reciprocal_q31(d << s),
/// so that one reciprocal serves every division by the same d (math::divide).
constexpr std::uint64_t divide_by_reciprocal(std::uint64_t num, std::uint32_t d, int s, std::uint32_t y) {
  if ((num >> 32) >= d) return std::uint64_t(1) << 32;
  // q ≈ num · 2^s / dn = num · y · 2^(s − 63), num in 32-bit words (num >> 32 < d < 2^32).
  const std::uint64_t t = (mul_u32(std::uint32_t(num >> 32), y) << 1) + (mul_u32(std::uint32_t(num), y) >> 31);
  const std::uint64_t qe = t >> (32 - s);
  // The true quotient is below 2^32 and |qe − num/d| ≤ 2^−30 · qe + 2: a few steps at most.
  std::uint32_t q = qe > 0xFFFFFFFFu ? 0xFFFFFFFFu : std::uint32_t(qe);
  std::int64_t r = std::int64_t(num) - std::int64_t(mul_u32(q, d));
  while (r < 0) {
    --q;
    r += d;
  }
  while (r >= std::int64_t(d)) {
    ++q;
    r -= d;
  }
  return q;
}

/// divide_u64_u32_reciprocal: the same with its own reciprocal, for cores without a divide
/// instruction (Cortex-M0) and the host.
ROAM_FIXED_OUT_OF_LINE constexpr std::uint64_t divide_u64_u32_reciprocal(std::uint64_t num, std::uint32_t d) {
  const int s = clz32(d);
  return divide_by_reciprocal(num, d, s, reciprocal_q31(d << s));
}

/// The same quotient from two 32-by-16-bit digit divisions (Knuth's algorithm D with base 2^16:
/// the divisor normalized, each digit estimated by a 32-bit divide and corrected at most
/// twice), for cores with a 32-bit divide instruction (Cortex-M3/M4: UDIV).
/// Two short cuts first, exact too: a numerator below 2^32 is one 32-bit divide; a divisor
/// below 2^16 needs no normalization and no correction (each digit's dividend fits 32 bits).
ROAM_FIXED_OUT_OF_LINE constexpr std::uint64_t divide_u64_u32_digits(std::uint64_t num, std::uint32_t d) {
  const std::uint32_t u1 = std::uint32_t(num >> 32), u0 = std::uint32_t(num);
  if (u1 >= d) return std::uint64_t(1) << 32;
  if (u1 == 0) return u0 / d;
  constexpr std::uint32_t b = 65536;
  if (d < b) {  // u1 < d < 2^16: (u1 · 2^16 + u0's upper half) < 2^32, its remainder < 2^16
    const std::uint32_t t1 = (u1 << 16) | (u0 >> 16), q1 = t1 / d;
    const std::uint32_t t0 = ((t1 - q1 * d) << 16) | (u0 & 0xFFFFu);
    return (std::uint64_t(q1) << 16) + t0 / d;
  }
  const int s = clz32(d);
  const std::uint32_t v = d << s, vn1 = v >> 16, vn0 = v & 0xFFFFu;
  const std::uint32_t un32 = s == 0 ? u1 : (u1 << s) | (u0 >> (32 - s));  // < v
  const std::uint32_t un10 = u0 << s, un1 = un10 >> 16, un0 = un10 & 0xFFFFu;
  std::uint32_t q1 = un32 / vn1, rhat = un32 - q1 * vn1;
  while (q1 >= b || q1 * vn0 > b * rhat + un1) {
    --q1;
    rhat += vn1;
    if (rhat >= b) break;
  }
  const std::uint32_t un21 = un32 * b + un1 - q1 * v;  // modulo 2^32: the true value is < v
  std::uint32_t q0 = un21 / vn1;
  rhat = un21 - q0 * vn1;
  while (q0 >= b || q0 * vn0 > b * rhat + un0) {
    --q0;
    rhat += vn1;
    if (rhat >= b) break;
  }
  return std::uint64_t(q1) * b + q0;
}

/// floor(num / d) (d ≥ 1, num < 2^60) when below 2^32, else 2^32: exact either way.
inline constexpr std::uint64_t divide_u64_u32(std::uint64_t num, std::uint32_t d) {
#if defined(__ARM_FEATURE_IDIV) && defined(__arm__)
  return divide_u64_u32_digits(num, d);
#else
  return divide_u64_u32_reciprocal(num, d);
#endif
}

/// Seeds for the reciprocal square root: for m in [2^30, 2^32) with m >> 25 = 32 + i,
/// 1/√M at the interval's midpoint M = (65 + 2i)/256, as 2^15/√M = 2^19/√(65 + 2i), rounded
/// (relative error ≤ 2^−7).
struct RsqrtSeeds {
  std::uint16_t v[96] = {};
  constexpr RsqrtSeeds() {
    for (int i = 0; i < 96; ++i) {
      // floor(√(2^38 / (65 + 2i))) bit by bit (compile time only).
      const std::uint64_t n = (std::uint64_t(1) << 38) / std::uint64_t(65 + 2 * i);
      std::uint64_t r = 0;
      for (std::uint64_t bit = std::uint64_t(1) << 20; bit != 0; bit >>= 1) {
        if ((r + bit) * (r + bit) <= n) r += bit;
      }
      v[i] = std::uint16_t(r);
    }
  }
};
inline constexpr RsqrtSeeds kRsqrtSeeds{};

/// floor(√n) from an estimate r within a few units of √n: the f with f² ≤ n < (f + 1)².
constexpr std::uint32_t isqrt_floor_from(std::uint64_t n, std::uint64_t r) {
  std::uint32_t f = r > 0xFFFFFFFFu ? 0xFFFFFFFFu : std::uint32_t(r);
  while (mul_u32(f, f) > n) --f;
  while (f < 0xFFFFFFFFu && mul_u32(f + 1, f + 1) <= n) ++f;
  return f;
}

/// √n rounded to nearest from f = floor(√n): up when √n ≥ f + 1/2, i.e. n − f² > f.
constexpr std::uint64_t isqrt_round_floor(std::uint64_t n, std::uint32_t f) {
  return n - mul_u32(f, f) > f ? std::uint64_t(f) + 1 : f;
}

/// √n rounded to nearest (n < 2^64; at most 2^32). n normalized to m = n · 4^j in [2^62, 2^64);
/// 1/√ of its top word by the seed and two Newton steps y ← y(3 − My²)/2 (2^−7 → 2^−13 → 2^−25);
/// √n ≈ M·y, then one step r ← r + (n − r²)/(2r) (error below 2^−17 units), then exact: floor(√n)
/// by r² ≤ n < (r + 1)², and up when √n ≥ r + 1/2, i.e. n − r² > r. No division.
ROAM_FIXED_OUT_OF_LINE constexpr std::uint64_t isqrt_rounded_reciprocal(std::uint64_t n) {
  if (n == 0) return 0;
  const int half_k = (64 - bit_length(n)) / 2;
  const std::uint32_t mh = std::uint32_t((n << (2 * half_k)) >> 32);  // M · 2^32, M in [1/4, 1)
  std::uint32_t y = std::uint32_t(kRsqrtSeeds.v[(mh >> 25) - 32]) << 15;  // 1/√M · 2^30 ≤ 2^31
  for (int step = 0; step < 2; ++step) {
    const std::uint64_t y2 = mul_u32(y, y) >> 30;  // Y² · 2^30 ≤ 2^32
    const std::uint32_t my2 = std::uint32_t(mul_u32(mh, y2 > 0xFFFFFFFFu ? 0xFFFFFFFFu : std::uint32_t(y2)) >> 32);
    const std::uint32_t h = (3u << 30) - my2;  // (3 − MY²) · 2^30, about 2^31
    y = std::uint32_t(mul_u32(y, h) >> 31);
  }
  // √M · 2^32 = M · Y · 2^32 = mh · y / 2^30; √n = that / 2^half_k.
  std::uint64_t r = mul_u32(mh, y) >> (30 + half_k);
  if (r > 0xFFFFFFFFu) r = 0xFFFFFFFFu;
  // r += (n − r²)/(2√n), 1/(2√n) = y · 2^(half_k − 63); d pre-shifted so the product fits.
  const std::int64_t d = std::int64_t(n - mul_u32(std::uint32_t(r), std::uint32_t(r)));  // |d| ≪ 2^63
  const std::uint64_t dm = magnitude(d) >> 12;
  const std::uint64_t step = mul_u32(dm < 0xFFFFFFFFu ? std::uint32_t(dm) : 0xFFFFFFFFu, y) >> (51 - half_k);
  r = d >= 0 ? r + step : (step < r ? r - step : 0);
  return isqrt_round_floor(n, isqrt_floor_from(n, r));
}

/// The same root from two 32-bit divides (for cores with UDIV: Cortex-M3/M4), n normalized as
/// above: s = floor(√mh) of the top word by the seed (as √M = M/√M) and two Newton steps
/// s ← (s + mh/s)/2 (2^−7 → 2^−15 → 2^−31, from above), less one where s² > mh; then one
/// digit more, √m ≈ s · 2^16 + (mh − s²) · 2^32 / (2^17 s) (−2 … +1 units), made floor(√m)
/// exactly; √n = √m / 2^half_k rounds from that floor alone when half_k ≥ 1.
ROAM_FIXED_OUT_OF_LINE constexpr std::uint64_t isqrt_rounded_digits(std::uint64_t n) {
  if (n == 0) return 0;
  const int half_k = (64 - bit_length(n)) / 2;
  const std::uint64_t m = n << (2 * half_k);
  const std::uint32_t mh = std::uint32_t(m >> 32), ml = std::uint32_t(m);  // mh in [2^30, 2^32)
  std::uint32_t s = ((mh >> 16) * kRsqrtSeeds.v[(mh >> 25) - 32]) >> 15;  // √mh, 2^−7, < 2^16
  s = (s + mh / s) >> 1;
  s = (s + mh / s) >> 1;  // floor(√mh) or one above, ≤ 2^16
  if (mul_u32(s, s) > mh) --s;
  const std::uint32_t rem = mh - s * s;  // ≤ 2s < 2^17
  const std::uint64_t r = (std::uint64_t(s) << 16) + ((rem << 15) | (ml >> 17)) / s;
  const std::uint32_t f = isqrt_floor_from(m, r);  // floor(√m)
  if (half_k == 0) return isqrt_round_floor(m, f);
  // floor(√m / 2^h + 1/2) = floor((floor(√m) + 2^(h−1)) / 2^h): f's bit h − 1 rounds.
  return (f >> half_k) + ((f >> (half_k - 1)) & 1u);
}

/// √n rounded to nearest (n < 2^64; at most 2^32), exactly: from two divides where the core
/// has a divide instruction, else without one.
inline constexpr std::uint64_t isqrt_rounded(std::uint64_t n) {
#if defined(__ARM_FEATURE_IDIV) && defined(__arm__)
  return isqrt_rounded_digits(n);
#else
  return isqrt_rounded_reciprocal(n);
#endif
}

/// a · b / 2^30 rounded, for Q2.30 values (|a|, |b| < 2).
constexpr std::int32_t mul_q30(std::int32_t a, std::int32_t b) {
  return std::int32_t(round_shift(mul_s32(a, b), 30));
}

}  // namespace fixed_detail

// ---- the type -------------------------------------------------------------------------------

template <typename Storage, int FracBits>
class Fixed {
  static_assert(std::is_same<Storage, std::int32_t>::value,
                "roam::Fixed is implemented for 32-bit storage (64-bit intermediates)");
  static_assert(FracBits >= 4 && FracBits <= 26, "roam::Fixed supports 4 … 26 fraction bits");

  template <typename T>
  using if_integer =
      typename std::enable_if<std::is_integral<T>::value && !std::is_same<T, bool>::value,
                              int>::type;
  template <typename T>
  using if_floating = typename std::enable_if<std::is_floating_point<T>::value, int>::type;

 public:
  using storage_type = Storage;
  static constexpr int fraction_bits = FracBits;
  static constexpr Storage raw_max = std::numeric_limits<Storage>::max();
  static constexpr Storage raw_min = std::numeric_limits<Storage>::min();
  static constexpr Storage raw_one = Storage(1) << FracBits;

  /// Zero.
  constexpr Fixed() = default;

  /// The value raw / 2^FracBits (what generated tables write).
  static constexpr Fixed from_raw(Storage raw) {
    Fixed f;
    f.raw_ = raw;
    return f;
  }
  constexpr Storage raw() const { return raw_; }

  /// An integer, saturated to the range.
  template <typename I, if_integer<I> = 0>
  constexpr explicit Fixed(I v) : raw_(from_integer(v)) {}

  /// A floating value rounded to nearest (ties away from zero), saturated to the range; NaN
  /// gives 0. Both saturation and NaN count as overflows. Meant for literals (constexpr).
  template <typename T, if_floating<T> = 0>
  ROAM_FIXED_ALWAYS_INLINE constexpr explicit Fixed(T v) : raw_(from_floating(v)) {}

  /// Exact (double, long double) or rounded (float) value. Host side only: on an MCU without an
  /// FPU this is a software floating-point operation.
  template <typename T, if_floating<T> = 0>
  constexpr explicit operator T() const {
    return T(raw_) / T(raw_one);
  }

  /// Integer part, truncated toward zero (as a floating-to-integer conversion), saturated to
  /// the target type.
  template <typename I, if_integer<I> = 0>
  constexpr explicit operator I() const {
    const std::int64_t t = std::int64_t(raw_) / raw_one;
    // Compared as unsigned 64-bit: int64(max) of a 64-bit unsigned type would be -1.
    if (t > 0 && std::uint64_t(t) > std::uint64_t(std::numeric_limits<I>::max())) {
      fixed_detail::note_overflow();
      return std::numeric_limits<I>::max();
    }
    if (t < 0 && (std::is_unsigned<I>::value || t < std::int64_t(std::numeric_limits<I>::min()))) {
      fixed_detail::note_overflow();
      return std::numeric_limits<I>::min();
    }
    return I(t);
  }

  /// The end of the range on the side given, counting an overflow (+ and −'s rare path).
  ROAM_FIXED_OUT_OF_LINE static Fixed overflowed(bool positive) {
    fixed_detail::note_overflow();
    return from_raw(positive ? raw_max : raw_min);
  }

  /// The nearest representable value of v, counting an overflow when it is out of range.
  static constexpr Fixed saturate(std::int64_t v) {
    if (v > raw_max) {
      fixed_detail::note_overflow();
      return from_raw(raw_max);
    }
    if (v < raw_min) {
      fixed_detail::note_overflow();
      return from_raw(raw_min);
    }
    return from_raw(Storage(v));
  }

  // -- arithmetic (hidden friends: found by ADL only) --

  friend constexpr Fixed operator+(Fixed a) { return a; }
  friend constexpr Fixed operator-(Fixed a) {
    if (a.raw_ == raw_min) {
      fixed_detail::note_overflow();
      return from_raw(raw_max);
    }
    return from_raw(Storage(-a.raw_));
  }
  // + and −: a 32-bit operation and its overflow flag (two instructions on a Cortex-M) instead
  // of a 64-bit one and two compares; the rare overflow is one out-of-line call.
  friend constexpr Fixed operator+(Fixed a, Fixed b) {
#if defined(__GNUC__) || defined(__clang__)
    Storage r = 0;
    return __builtin_add_overflow(a.raw_, b.raw_, &r) ? overflowed(b.raw_ > 0) : from_raw(r);
#else
    return saturate(std::int64_t(a.raw_) + b.raw_);
#endif
  }
  friend constexpr Fixed operator-(Fixed a, Fixed b) {
#if defined(__GNUC__) || defined(__clang__)
    Storage r = 0;
    return __builtin_sub_overflow(a.raw_, b.raw_, &r) ? overflowed(b.raw_ < 0) : from_raw(r);
#else
    return saturate(std::int64_t(a.raw_) - b.raw_);
#endif
  }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    return saturate(fixed_detail::round_shift(fixed_detail::mul_s32(a.raw_, b.raw_), FracBits));
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    if (b.raw_ == 0) {
      fixed_detail::note_overflow();
      return from_raw(a.raw_ > 0 ? raw_max : (a.raw_ < 0 ? raw_min : Storage(0)));
    }
    // (|a| · 2^F + |b|/2) / |b|, |a| · 2^F ≤ 2^57, exactly, without a 64-bit division.
    const std::uint64_t n = fixed_detail::magnitude(a.raw_) << FracBits;
    const std::uint32_t d = std::uint32_t(fixed_detail::magnitude(b.raw_));
    const std::int64_t q = std::int64_t(fixed_detail::divide_u64_u32(n + d / 2, d));
    return saturate((a.raw_ < 0) != (b.raw_ < 0) ? -q : q);
  }

  constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }

  // -- math (found by ADL from roam::math::* and Eigen's numext) --

  friend constexpr Fixed abs(Fixed a) { return a.raw_ < 0 ? -a : a; }
  /// Always true: a fixed-point value has no infinity or NaN (saturation is flagged instead).
  friend constexpr bool isfinite(Fixed) { return true; }
  friend constexpr bool isnan(Fixed) { return false; }
  friend constexpr bool isinf(Fixed) { return false; }
  /// Correctly rounded (within half an LSB); sqrt of a negative number is 0, counted.
  friend constexpr Fixed sqrt(Fixed a) { return from_raw(sqrt_raw(a.raw_)); }
  /// e^a; saturates (counted) above ln(max), 0 far below zero.
  friend constexpr Fixed exp(Fixed a) {
    return from_raw(exp_raw(a.raw_));
  }
  /// ln a; log of a ≤ 0 is the lowest value, counted.
  friend constexpr Fixed log(Fixed a) {
    if (a.raw_ <= 0) {
      fixed_detail::note_overflow();
      return from_raw(raw_min);
    }
    return from_raw(Storage(fixed_detail::round_shift(log_q58(a.raw_), 58 - FracBits)));
  }
  /// a^b = e^(b ln a) for a > 0 (with ln a kept in Q.30 internally); 0^b is 0 for b > 0, 1 for
  /// b = 0, the largest value (counted) for b < 0; a negative base is a domain error: 0, counted.
  friend constexpr Fixed pow(Fixed a, Fixed b) { return from_raw(pow_raw(a.raw_, b.raw_)); }
  /// a^b for a quantity that is capped at the largest value by definition (Γ far from every
  /// wall): the same as pow, but reaching the cap is the answer, not an overflow, so it is not
  /// counted (domain errors still are).
  friend constexpr Fixed capped_pow(Fixed a, Fixed b) {
    if (a.raw_ <= 0) return pow(a, b);
    const std::uint32_t before = fixed_detail::overflow_count;
    const Storage r = pow_raw(a.raw_, b.raw_);
    if (r == raw_max) fixed_detail::overflow_count = before;
    return from_raw(r);
  }
  friend constexpr Fixed sin(Fixed a) { return from_raw(sin_cos_raw(a.raw_).sin); }
  friend constexpr Fixed cos(Fixed a) { return from_raw(sin_cos_raw(a.raw_).cos); }
  /// Both from one reduction (math::sin_cos): the same values as sin and cos.
  friend constexpr math::SinCos<Fixed> sin_and_cos(Fixed a) {
    const math::SinCos<Storage> r = sin_cos_raw(a.raw_);
    return {from_raw(r.sin), from_raw(r.cos)};
  }
  /// Angle of (x, y) in (−π, π]; atan2(0, 0) = 0, atan2(0, x < 0) = π.
  friend constexpr Fixed atan2(Fixed y, Fixed x) { return from_raw(atan2_raw(y.raw_, x.raw_)); }

 private:
  template <typename I>
  static constexpr Storage from_integer(I v) {
    constexpr std::int64_t max_int = std::int64_t(raw_max) >> FracBits;  // 2^(31−F) − 1
    constexpr std::int64_t min_int = -(max_int + 1);
    if constexpr (std::is_signed<I>::value) {
      if (std::int64_t(v) > max_int) return saturate(std::int64_t(raw_max) + 1).raw_;
      if (std::int64_t(v) < min_int) return saturate(std::int64_t(raw_min) - 1).raw_;
    } else {
      if (std::uint64_t(v) > std::uint64_t(max_int)) return saturate(std::int64_t(raw_max) + 1).raw_;
    }
    return Storage(std::int64_t(v) * raw_one);
  }

  template <typename T>
  ROAM_FIXED_ALWAYS_INLINE static constexpr Storage from_floating(T v) {
    if (!(v == v)) {
      fixed_detail::note_overflow();
      return 0;
    }
    const T scaled = v * T(raw_one);
    if (scaled >= T(4294967296.0L)) return saturate(std::int64_t(raw_max) + 1).raw_;
    if (scaled <= T(-4294967296.0L)) return saturate(std::int64_t(raw_min) - 1).raw_;
    // Half away from zero without adding 0.5 in T, which rounds by itself (ties to even) once
    // |scaled| ≥ 2^(digits − 1) — float inputs ≥ 128 came out one LSB off — and turns
    // 0.49999997 into 1 (found by tests/fuzz/fixed_point). The truncation and the difference
    // are exact.
    const T m = scaled >= T(0) ? scaled : -scaled;
    std::int64_t r = std::int64_t(m);
    if (m - T(r) >= T(0.5)) ++r;
    return saturate(scaled >= T(0) ? r : -r).raw_;
  }

  static constexpr Storage sqrt_raw(Storage a) {
    if (a <= 0) {
      if (a < 0) fixed_detail::note_overflow();
      return 0;
    }
    // √(a / 2^F) · 2^F = √(a · 2^F), a · 2^F < 2^57.
    return Storage(fixed_detail::isqrt_rounded(std::uint64_t(a) << FracBits));
  }

  /// e^x for x = a / 2^30 (|a| up to any int64 that a Q.F value or a product in pow gives).
  ROAM_FIXED_OUT_OF_LINE static constexpr Storage exp_q30(std::int64_t a) {
    using fixed_detail::round_shift;
    if (a > (std::int64_t(22) << 30)) return saturate(std::int64_t(raw_max) + 1).raw_;
    if (a < -(std::int64_t(23) << 30)) return 0;  // e^x < 2^−(F+1): rounds to 0
    // x = k ln 2 + r with |r| ≤ ln2/2 (+ a little from the approximate k); r in Q.58 first
    // (|a| · 2^28 < 2^62.6, |k| ln2 · 2^58 < 2^62.6), then Q.30.
    const std::int64_t k = round_shift(round_shift(a, 10) * fixed_detail::kInvLn2Q30, 50);
    const std::int32_t r = std::int32_t(
        round_shift(fixed_detail::scale_up(a, 28) - k * fixed_detail::kLn2Q58, 28));
    // e^r, Taylor to degree 8 (truncation < 2e−10 for |r| ≤ 0.35), Horner in Q2.30.
    constexpr std::int32_t c[9] = {1073741824, 1073741824, 536870912, 178956971, 44739243,
                                   8947849,    1491308,    213044,    26631};
    std::int32_t p = c[8];
    for (int i = 7; i >= 0; --i) p = c[i] + fixed_detail::mul_q30(p, r);
    // p · 2^k in Q.F.
    const int s = 30 - FracBits - int(k);
    if (s > 0) return s > 62 ? Storage(0) : Storage(round_shift(p, s));
    if (-s >= 32) return saturate(std::int64_t(raw_max) + 1).raw_;
    return saturate(fixed_detail::scale_up(p, -s)).raw_;
  }

  /// e^(a / 2^F), for exp itself: the reduction of exp_q30 from a 32-bit argument (every product
  /// 32 × 32 bits, or 32 × 64 for k ln 2), then a table of e^(j/16), j = −6 … 6, and a degree-4
  /// Taylor polynomial on |t| ≤ 1/32 (truncation < 3e−10): 5 multiplies where exp_q30 has 10.
  /// Internal error below 5e−9 relative; the result is then rounded once.
  ROAM_FIXED_OUT_OF_LINE static constexpr Storage exp_raw(Storage a) {
    using fixed_detail::mul_q30;
    using fixed_detail::round_shift;
    if (a > (std::int64_t(22) << FracBits)) return saturate(std::int64_t(raw_max) + 1).raw_;
    if (a < -(std::int64_t(23) << FracBits)) return 0;  // e^x < 2^−(F+1): rounds to 0
    // x in Q.46 (|x| ≤ 23: < 2^51); k = round(x / ln 2) from x in Q.26 (any k near it will do).
    const std::int64_t x = fixed_detail::scale_up(a, 46 - FracBits);
    const std::int32_t k = std::int32_t(round_shift(fixed_detail::mul_s32(std::int32_t(x >> 20), std::int32_t(fixed_detail::kInvLn2Q30)), 56));
    constexpr std::int64_t ln2_q46 = 48775896626292;  // ln 2 · 2^46, correctly rounded
    const std::int32_t r = std::int32_t(round_shift(x - std::int64_t(k) * ln2_q46, 16));  // Q.30, |r| < 0.35
    const std::int32_t j = std::int32_t(round_shift(r, 26));  // r · 16 rounded, −6 … 6
    const std::int32_t t = r - j * (std::int32_t(1) << 26);   // |t| ≤ 1/32
    std::int32_t p = 44739243;                     // 1/24
    p = 178956971 + mul_q30(p, t);                 // 1/6
    p = 536870912 + mul_q30(p, t);                 // 1/2
    p = fixed_detail::kOneQ30 + mul_q30(p, t);
    p = fixed_detail::kOneQ30 + mul_q30(p, t);     // e^t
    p = mul_q30(p, fixed_detail::kExpSixteenthsQ30[j + 6]);  // e^r, in (0.7, 1.42) · 2^30
    const int s = 30 - FracBits - int(k);
    // p > 0 and below 2^31: rounding right shifts in 32 bits (p / 2^32 < 1/2 rounds to 0).
    if (s > 0) return s >= 32 ? Storage(0) : Storage((std::uint32_t(p) + (std::uint32_t(1) << (s - 1))) >> s);
    if (-s >= 32) return saturate(std::int64_t(raw_max) + 1).raw_;
    return saturate(fixed_detail::scale_up(p, -s)).raw_;
  }

  /// ln(a / 2^F) · 2^58 for a > 0 (|result| < 26 ln 2 · 2^58 < 2^62.2).
  ROAM_FIXED_OUT_OF_LINE static constexpr std::int64_t log_q58(Storage a) {
    using fixed_detail::round_shift;
    // a / 2^F = m · 2^(n − F), m = a / 2^n in [1, 2) held in Q.30 (unsigned: up to 2^31 − 1).
    const int n = fixed_detail::bit_length(std::uint64_t(a)) - 1;
    const std::uint32_t m = std::uint32_t(a) << (30 - n);
    const int i = int((m >> 25) & 31u);
    // u = m · recip_i ≈ 1: ln m = ln u − ln recip_i, ln u = log1p(t), |t| ≤ 0.0154.
    const std::int32_t t = std::int32_t(
        round_shift(fixed_detail::mul_s32(std::int32_t(m), fixed_detail::kLogRecip[i]), 30) - fixed_detail::kOneQ30);
    // log1p(t) = t − t²/2 + t³/3 − t⁴/4 + t⁵/5 (truncation < 2e−12).
    std::int32_t p = 214748365;                      // 1/5
    p = -268435456 + fixed_detail::mul_q30(p, t);    // −1/4
    p = 357913941 + fixed_detail::mul_q30(p, t);     // 1/3
    p = -536870912 + fixed_detail::mul_q30(p, t);    // −1/2
    p = fixed_detail::kOneQ30 + fixed_detail::mul_q30(p, t);
    const std::int32_t log_m = fixed_detail::kLogNegLn[i] + fixed_detail::mul_q30(p, t);
    return std::int64_t(n - FracBits) * fixed_detail::kLn2Q58 + fixed_detail::scale_up(log_m, 28);
  }

  ROAM_FIXED_OUT_OF_LINE static constexpr Storage pow_raw(Storage a, Storage b) {
    if (a <= 0) {
      if (a == 0 && b > 0) return 0;
      if (a == 0 && b == 0) return raw_one;
      fixed_detail::note_overflow();
      return a == 0 ? raw_max : Storage(0);
    }
    if (b == 0) return raw_one;
    const std::int64_t l = fixed_detail::round_shift(log_q58(a), 28);  // ln a in Q.30, < 2^35
    // y ln a in Q.30 = b · l / 2^F. When the product needs more than 62 bits, |y ln a| ≥
    // 2^(61−F) ≥ 2^35: far outside exp's range, whose sign alone decides.
    if (fixed_detail::bit_length(fixed_detail::magnitude(b)) +
            fixed_detail::bit_length(fixed_detail::magnitude(l)) > 62) {
      return (b > 0) == (l > 0) ? saturate(std::int64_t(raw_max) + 1).raw_ : Storage(0);
    }
    return exp_q30(fixed_detail::round_shift(std::int64_t(b) * l, FracBits));
  }

  // sin/cos: x = k π/2 + r, |r| ≤ π/4 (+ a little), r first in Q.Q, Q = min(61 − F, 31 + F):
  // a · 2^(Q−F) < 2^62 and |k| π/2 · 2^Q < 2^62, with π/2 accurate to 2^−(Q+1).
  static constexpr int kTrigQ = (61 - FracBits) < (31 + FracBits) ? 61 - FracBits : 31 + FracBits;

  ROAM_FIXED_OUT_OF_LINE static constexpr math::SinCos<Storage> sin_cos_raw(Storage a) {
    using fixed_detail::mul_q30;
    using fixed_detail::round_shift;
    constexpr std::int64_t half_pi = round_shift(fixed_detail::kHalfPiQ62, 62 - kTrigQ);
    const std::int64_t k = round_shift(fixed_detail::mul_s32(a, std::int32_t(fixed_detail::kTwoOverPiQ30)), 30 + FracBits);
    const std::int32_t r = std::int32_t(round_shift(
        fixed_detail::scale_up(a, kTrigQ - FracBits) - k * half_pi, kTrigQ - 30));
    const std::int32_t r2 = mul_q30(r, r);
    // Taylor: sin to degree 11 (truncation < 1e−11), cos to degree 10 (< 2e−10), Q2.30.
    std::int32_t s = -27;                 // −1/11!
    s = 2959 + mul_q30(s, r2);            // 1/9!
    s = -213044 + mul_q30(s, r2);         // −1/7!
    s = 8947849 + mul_q30(s, r2);         // 1/5!
    s = -178956971 + mul_q30(s, r2);      // −1/3!
    s = fixed_detail::kOneQ30 + mul_q30(s, r2);
    s = mul_q30(s, r);
    std::int32_t c = -296;                // −1/10!
    c = 26631 + mul_q30(c, r2);           // 1/8!
    c = -1491308 + mul_q30(c, r2);        // −1/6!
    c = 44739243 + mul_q30(c, r2);        // 1/4!
    c = -536870912 + mul_q30(c, r2);      // −1/2!
    c = fixed_detail::kOneQ30 + mul_q30(c, r2);
    // |s|, |c| ≤ 2^30: rounded in 32 bits.
    const Storage sr = fixed_detail::round_shift32(s, 30 - FracBits), cr = fixed_detail::round_shift32(c, 30 - FracBits);
    switch (int(((k % 4) + 4) % 4)) {  // cos x = sin(x + π/2)
      case 0: return {sr, cr};
      case 1: return {cr, Storage(-sr)};
      case 2: return {Storage(-sr), Storage(-cr)};
      default: return {Storage(-cr), sr};
    }
  }

  ROAM_FIXED_OUT_OF_LINE static constexpr Storage atan2_raw(Storage ya, Storage xa) {
    using fixed_detail::divide_u64_u32;
    if (ya == 0 && xa == 0) return 0;
    // The first octant: t = lo/hi ∈ [0, 1] in Q.29 (one division), then, with i = round(16 t)
    // and u = t − i/16 (|u| ≤ 1/32), atan t = atan(i/16) + the degree-4 Taylor polynomial in u
    // at i/16 (truncation < 6e−9; Horner in Q.30). Then the octant and the quadrant. (The tangent
    // of the difference, (t − i/16)/(1 + t i/16), cost a second division.)
    std::uint32_t ax = std::uint32_t(fixed_detail::magnitude(xa));
    std::uint32_t ay = std::uint32_t(fixed_detail::magnitude(ya));
    if (ax >= (1u << 30) || ay >= (1u << 30)) {  // keeps lo · 2^29 below 2^59
      ax = (ax + 1) >> 1;
      ay = (ay + 1) >> 1;
    }
    const bool swap = ay > ax;
    const std::uint32_t lo = swap ? ax : ay, hi = swap ? ay : ax;  // hi ≥ 1
    const std::uint32_t t = std::uint32_t(divide_u64_u32((std::uint64_t(lo) << 29) + hi / 2, hi));  // ≤ 2^29
    const std::uint32_t i = (t + (1u << 24)) >> 25;
    const std::int32_t u = (std::int32_t(t) - std::int32_t(i << 25)) * 2;  // Q.30, |u| ≤ 2^25
    using fixed_detail::mul_s32;
    const std::int32_t* c = fixed_detail::kAtanTaylorQ30[i];
    std::int32_t p = c[3];
    p = c[2] + std::int32_t(mul_s32(p, u) >> 30);
    p = c[1] + std::int32_t(mul_s32(p, u) >> 30);
    p = c[0] + std::int32_t(mul_s32(p, u) >> 30);
    std::int64_t z = std::int64_t(fixed_detail::kAtanSixteenthsQ30[i]) + (mul_s32(p, u) >> 30);
    if (swap) z = fixed_detail::kHalfPiQ30 - z;
    if (xa < 0) z = fixed_detail::kPiQ30 - z;
    if (ya < 0) z = -z;
    return Storage(fixed_detail::round_shift(z, 30 - FracBits));
  }

  Storage raw_ = 0;
};

/// Q16.16: range ±32768, resolution 1.5e−5 — the format the core is tested with.
using q16_16 = Fixed<std::int32_t, 16>;
/// Q12.20: range ±2048, resolution 9.5e−7.
using q12_20 = Fixed<std::int32_t, 20>;
/// Q8.24: range ±128, resolution 6e−8.
using q8_24 = Fixed<std::int32_t, 24>;

namespace math {
namespace detail {
/// ‖v‖ for fixed point (math::norm): the exact sum of the squared raw values in 64 bits
/// (saturated), and its correctly rounded integer square root, √(Σ raw²) = ‖v‖ · 2^F — no
/// square rounds away, as it does in Eigen's v.norm() for coefficients below √LSB.
template <typename Storage, int FracBits>
struct NormImpl<Fixed<Storage, FracBits>> {
  template <typename Derived>
  static constexpr Fixed<Storage, FracBits> run(const Eigen::MatrixBase<Derived>& v) {
    std::uint64_t sum = 0;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      const std::uint64_t m = fixed_detail::magnitude(v.coeff(i).raw());
      const std::uint64_t sq = fixed_detail::mul_u32(std::uint32_t(m), std::uint32_t(m));  // ≤ 2^62
      sum = sum > ~std::uint64_t(0) - sq ? ~std::uint64_t(0) : sum + sq;
    }
    return Fixed<Storage, FracBits>::saturate(std::int64_t(fixed_detail::isqrt_rounded(sum)));
  }
};

/// e^(−d / 2^(2F+16)) · 2^F rounded to nearest, the RBF kernel of rbf_sum (d: a squared scaled
/// distance in Q.(2F+16), any value; 12 ≤ F ≤ 20). With z = d·log₂e = n + (i + 1/2)/32 + r,
/// |r| ≤ 1/64: 2^(−(i+1/2)/32) from a table, 2^(−r) = e^(−u), u = r ln 2, as 1 − u + u²/2
/// (|u| < 0.0109: truncation < 2.2e−7 relative), and 2^(−n) in the final rounding shift. Within
/// 0.52 LSB of the exact value (tests/unit/test_fixed_point.cpp); 0 where the value is below
/// half an LSB.
template <int F>
constexpr std::uint32_t rbf_kernel(std::uint64_t d) {
  using fixed_detail::mul_s32;
  using fixed_detail::mul_u32;
  // z in Q.26: d · log₂e · 2^30 / 2^(2F+20), the product split at 32 bits (d·L needs 96).
  constexpr std::uint32_t kLog2eQ30 = 1549082005;
  const std::uint64_t hi = mul_u32(std::uint32_t(d >> 32), kLog2eQ30);
  const std::uint64_t lo = mul_u32(std::uint32_t(d), kLog2eQ30) >> 32;
  const std::uint64_t z = (hi + lo) >> (2 * F - 12);
  const std::uint32_t n = std::uint32_t(z >> 26);
  if (n > std::uint32_t(F)) return 0;  // e^(−d) ≤ 2^(−F−1): rounds to 0
  const std::uint32_t f = std::uint32_t(z) & 0x3FFFFFFu;
  const std::int32_t r = std::int32_t(f & 0x1FFFFFu) - (std::int32_t(1) << 20);  // Q.26, |r| ≤ 1/64
  const std::int32_t u = std::int32_t((mul_s32(r, std::int32_t(fixed_detail::kLn2Q30)) + (std::int64_t(1) << 25)) >> 26);
  const std::uint32_t p = std::uint32_t(fixed_detail::kOneQ30 - u + std::int32_t(mul_s32(u, u) >> 31));  // e^(−u), Q.30
  const int shift = 61 - F + int(n);  // Q.31 · Q.30 → Q.F, and 2^(−n)
  const std::uint64_t k = mul_u32(fixed_detail::kExp2NegMidQ31[f >> 21], p);
  // shift ≥ 33: the rounding bit lies in k's upper word, and rounding that word alone gives the
  // same value (the lower word cannot carry across a multiple of 2^(shift − 32)) — 32-bit
  // shifts instead of 64-bit ones.
  static_assert(61 - F >= 33, "rbf_kernel rounds from the upper word");
  const std::uint32_t k_hi = std::uint32_t(k >> 32);  // < 2^30
  return (k_hi + (std::uint32_t(1) << (shift - 33))) >> (shift - 32);
}

/// rbf_sum for fixed point (math.hpp): each distance in 64 bits from √γ·x − √γ·s (products of
/// the raw values, exact: no saturation of x − s), the terms c_i · e^(−d_i) summed in 64 bits
/// and rounded once at the end (saturated and counted then, as a sum of saturating additions
/// would be). A point with some |√γ (x − s)_j| ≥ 5 adds nothing (e^(−25) is below half an LSB).
/// (Term by term, each term would be rounded four times.)
template <typename Storage, int FracBits, int D>
struct RbfSumImpl<Fixed<Storage, FracBits>, D> {
  using T = Fixed<Storage, FracBits>;
  ROAM_FIXED_OUT_OF_LINE static T run(T bias, T root_gamma, const Vector<T, D>& x, const T* points,
                                      const T* coefficients, std::uint32_t count) {
    if constexpr (FracBits < 12 || FracBits > 20) {
      return rbf_sum_term_by_term(bias, root_gamma, x, points, coefficients, count);
    } else {
      using fixed_detail::mul_s32;
      const std::int32_t g = root_gamma.raw();
      std::int64_t gx[D];
      for (int j = 0; j < D; ++j) gx[j] = mul_s32(g, x[j].raw());
      constexpr std::int64_t far = std::int64_t(5) << (2 * FracBits);  // |√γ (x − s)_j| ≥ 5
      constexpr std::int64_t half = std::int64_t(1) << (FracBits - 9);
      constexpr std::int64_t cap = std::int64_t(1) << 61;
      std::int64_t sum = fixed_detail::scale_up(bias.raw(), FracBits);  // Q.2F
      // Terms are below 2^(31+F) ≤ 2^51: capping at 2^61 every 2^11 terms keeps |sum| < 2^63.
      for (std::uint32_t begin = 0; begin < count;) {
        const std::uint32_t end = count - begin > 2048u ? begin + 2048u : count;
        for (std::uint32_t i = begin; i < end; ++i) {
          const T* s = points + static_cast<std::ptrdiff_t>(i) * D;
          std::uint64_t d2 = 0;  // Q.(2F+16)
          bool near = true;
          for (int j = 0; j < D; ++j) {
            const std::int64_t t = gx[j] - mul_s32(g, s[j].raw());  // √γ (x − s)_j in Q.2F
            if (t >= far || t <= -far) {
              near = false;
              break;
            }
            const std::int32_t a = std::int32_t((t + half) >> (FracBits - 8));  // Q.(F+8), < 5 · 2^(F+8)
            d2 += std::uint64_t(mul_s32(a, a));
          }
          if (near) sum += std::int64_t(coefficients[i].raw()) * std::int64_t(rbf_kernel<FracBits>(d2));
        }
        sum = sum > cap ? cap : (sum < -cap ? -cap : sum);
        begin = end;
      }
      return T::saturate(fixed_detail::round_shift(sum, FracBits));
    }
  }
};

/// math::unit's v / n for fixed point (n > 0, a norm: every |v_i| ≤ n within rounding): each
/// coefficient times one reciprocal y = 2^63/(n·2^s) (n normalized by its leading zeros s;
/// relative error ≤ 2^−30), rounded once, half away from zero — within 0.5 + 2^−14 LSB of the
/// exact quotient, on every core the same integer operations and no division (a unit vector
/// is the most frequent quotient of an evaluation: about ten per learned model with two
/// obstacles, two divisions each).
template <typename Storage, int FracBits, int D>
struct UnitImpl<Fixed<Storage, FracBits>, D> {
  using T = Fixed<Storage, FracBits>;
  ROAM_FIXED_OUT_OF_LINE static Vector<T, D> run(const Vector<T, D>& v, T n) {
    if (!(n.raw() > 0)) return v / n;  // not a norm: ÷'s own saturation
    const std::uint32_t d = std::uint32_t(n.raw());
    const int s = fixed_detail::clz32(d);
    const std::uint32_t y = fixed_detail::reciprocal_q31(d << s);
    // v·2^F/d = v · y · 2^(F + s − 63); the product is below 2^63 (|v| ≤ 2^31, y < 2^32).
    const int shift = 63 - FracBits - s;  // in [16, 47] for Q16.16
    const std::uint64_t half = std::uint64_t(1) << (shift - 1);
    Vector<T, D> q;
    for (int i = 0; i < D; ++i) {
      const std::int32_t a = v[i].raw();
      const std::uint64_t p = fixed_detail::mul_u32(std::uint32_t(fixed_detail::magnitude(a)), y);
      const std::int64_t m = std::int64_t((p + half) >> shift);
      q[i] = T::saturate(a < 0 ? -m : m);
    }
    return q;
  }
};

/// math::detail::doubled_up_to for fixed point: the loop's result in one shift. The loop stops
/// at the least k with max |v_i| · 2^k ≥ h; then max |v_i| · 2^(k−1) < h ≤ max/2, so the shifted
/// coefficients do not overflow (on Cortex-M3 the loop ran ~7 doublings of ~12 instructions
/// for an ellipse's normal).
template <typename Storage, int FracBits, int D>
struct DoubledUpToImpl<Fixed<Storage, FracBits>, D> {
  using T = Fixed<Storage, FracBits>;
  static Vector<T, D> run(const Vector<T, D>& v, T h) {
    if (!nonzero_below(v, h)) return v;  // zero, or long enough already (or h ≤ 0)
    std::uint32_t m = 0;  // the largest magnitude, 0 < m < h
    for (int i = 0; i < D; ++i) {
      const std::uint32_t a = std::uint32_t(fixed_detail::magnitude(v[i].raw()));
      if (a > m) m = a;
    }
    const std::uint32_t hr = std::uint32_t(h.raw());
    int k = fixed_detail::clz32(m) - fixed_detail::clz32(hr);  // ≥ 0: m < hr
    if ((m << k) < hr) ++k;
    const Storage scale = Storage(1) << k;  // k ≤ 30: m ≥ 1, hr < 2^31
    Vector<T, D> out;
    for (int i = 0; i < D; ++i) out[i] = T::from_raw(Storage(v[i].raw() * scale));
    return out;
  }
};

/// math::divide for fixed point: every coefficient's quotient exactly as Fixed's ÷ gives it
/// (correctly rounded, saturated and counted alike), from one reciprocal of the divisor shared
/// by all of them — a multiply and an exact correction each instead of a division each. Not
/// where the CPU divides (Cortex-M3/M4: UDIV), whose ÷ is already cheaper than the shared
/// reciprocal's Newton steps for two or three coefficients (measured: 427 → 481 instructions
/// for a 2D unit vector on the M3, 1,975 → 1,807 on the M0): there the generic v / b stays. The
/// quotients are the same either way.
#if !(defined(__ARM_FEATURE_IDIV) && defined(__arm__))
template <typename Storage, int FracBits, int D>
struct QuotientImpl<Fixed<Storage, FracBits>, D> {
  using T = Fixed<Storage, FracBits>;
  ROAM_FIXED_OUT_OF_LINE static Vector<T, D> run(const Vector<T, D>& v, T b) {
    if (b.raw() == 0) return v / b;  // ÷ 0: each coefficient's own saturation
    const std::uint32_t d = std::uint32_t(fixed_detail::magnitude(b.raw()));
    const int s = fixed_detail::clz32(d);
    const std::uint32_t y = fixed_detail::reciprocal_q31(d << s);
    Vector<T, D> q;
    for (int i = 0; i < D; ++i) {
      const std::int32_t a = v[i].raw();
      const std::uint64_t n = fixed_detail::magnitude(a) << FracBits;
      const std::int64_t m = std::int64_t(fixed_detail::divide_by_reciprocal(n + d / 2, d, s, y));
      q[i] = T::saturate((a < 0) != (b.raw() < 0) ? -m : m);
    }
    return q;
  }
};
#endif
}  // namespace detail
}  // namespace math

namespace fixed_detail {
/// floor(log10(x)) for an integer x ≥ 1.
constexpr int floor_log10(std::int64_t x) {
  int n = 0;
  while (x >= 10) {
    x /= 10;
    ++n;
  }
  return n;
}
}  // namespace fixed_detail

}  // namespace roam

// ---- <limits> ---------------------------------------------------------------------------------
// As for floating types, min() is the smallest positive value (one LSB) and lowest() the most
// negative one: core uses numeric_limits<S>::min() as "tiny positive" and max() as "huge".
namespace std {
template <typename Storage, int FracBits>
class numeric_limits<roam::Fixed<Storage, FracBits>> {
  using T = roam::Fixed<Storage, FracBits>;
  static constexpr std::int64_t int_max = std::int64_t(T::raw_max) >> FracBits;

 public:
  static constexpr bool is_specialized = true;
  static constexpr T min() noexcept { return T::from_raw(1); }
  static constexpr T max() noexcept { return T::from_raw(T::raw_max); }
  static constexpr T lowest() noexcept { return T::from_raw(T::raw_min); }
  static constexpr int digits = std::numeric_limits<Storage>::digits;
  static constexpr int digits10 = std::numeric_limits<Storage>::digits10;
  // Integer digits plus the decimal fraction digits that tell every two values apart.
  static constexpr int max_digits10 =
      roam::fixed_detail::floor_log10(int_max) + 1 + (FracBits * 30103 + 99999) / 100000 + 1;
  static constexpr bool is_signed = true;
  static constexpr bool is_integer = false;
  static constexpr bool is_exact = true;
  static constexpr int radix = 2;
  static constexpr T epsilon() noexcept { return T::from_raw(1); }
  static constexpr T round_error() noexcept { return T::from_raw(Storage(1) << (FracBits - 1)); }
  static constexpr int min_exponent = 1 - FracBits;  // 2^(min_exponent − 1) = one LSB
  static constexpr int min_exponent10 = -((FracBits * 30103) / 100000);
  static constexpr int max_exponent = 31 - FracBits;  // 2^(max_exponent − 1) is representable
  static constexpr int max_exponent10 = roam::fixed_detail::floor_log10(int_max);
  static constexpr bool has_infinity = false;
  static constexpr bool has_quiet_NaN = false;
  static constexpr bool has_signaling_NaN = false;
  static constexpr std::float_denorm_style has_denorm = std::denorm_absent;
  static constexpr bool has_denorm_loss = false;
  static constexpr T infinity() noexcept { return T(); }
  static constexpr T quiet_NaN() noexcept { return T(); }
  static constexpr T signaling_NaN() noexcept { return T(); }
  static constexpr T denorm_min() noexcept { return T::from_raw(1); }
  static constexpr bool is_iec559 = false;
  static constexpr bool is_bounded = true;
  static constexpr bool is_modulo = false;  // saturates
  static constexpr bool traps = false;
  static constexpr bool tinyness_before = false;
  static constexpr std::float_round_style round_style = std::round_to_nearest;
};
}  // namespace std

// ---- Eigen ----------------------------------------------------------------------------------
namespace Eigen {
template <typename Storage, int FracBits>
struct NumTraits<roam::Fixed<Storage, FracBits>> {
  using T = roam::Fixed<Storage, FracBits>;
  typedef T Real;
  typedef T NonInteger;
  typedef T Literal;
  typedef T Nested;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 2,  // add with a saturation check
    MulCost = 4   // 32×32→64 multiply, rounding, saturation check
  };
  static constexpr T epsilon() { return T::from_raw(1); }
  /// About √epsilon / 4 (Q16.16: 2^−10 ≈ 1e−3), the default tolerance of isApprox / isZero.
  static constexpr T dummy_precision() { return T::from_raw(Storage(1) << (FracBits / 2 - 2)); }
  static constexpr T highest() { return std::numeric_limits<T>::max(); }
  static constexpr T lowest() { return std::numeric_limits<T>::lowest(); }
  static constexpr T infinity() { return std::numeric_limits<T>::max(); }
  static constexpr T quiet_NaN() { return T(); }
  static constexpr int digits10() { return std::numeric_limits<T>::digits10; }
  static constexpr int digits() { return std::numeric_limits<T>::digits; }
  static constexpr int min_exponent() { return std::numeric_limits<T>::min_exponent; }
  static constexpr int max_exponent() { return std::numeric_limits<T>::max_exponent; }
};
}  // namespace Eigen

#endif  // ROAM_FIXED_POINT_HPP_INCLUDED
