// The fixed-point scalar (roam/fixed_point.hpp): construction and rounding, saturation and the
// overflow counter, the math functions against double (max errors printed), Eigen operations,
// and the whole core instantiated with Q16.16 — ROAM scenes and a learned model — against the
// same evaluation in double. That the math is integer-only is checked by a separate build
// (fixed_point_integer_only.cpp, compiled without floating-point registers).
#include <doctest/doctest.h>

#include <roam/fixed_point.hpp>

#include "example_scenes.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <ostream>
#include <random>
#include <type_traits>
#include <vector>

namespace roam {
// For doctest's messages only (core has no I/O).
template <typename Storage, int FracBits>
std::ostream& operator<<(std::ostream& os, Fixed<Storage, FracBits> x) {
  return os << double(x) << " (raw " << x.raw() << ")";
}
}  // namespace roam

using roam::q16_16;
using Q = q16_16;

namespace {

constexpr double kLsb = 1.0 / 65536.0;
constexpr double kPi = 3.14159265358979323846;

Q raw(std::int32_t r) { return Q::from_raw(r); }

// Every function must be usable in constant expressions (no hidden state, no floating point
// at run time needed to evaluate them).
static_assert(Q(1.5).raw() == 98304);
static_assert(Q(0.3).raw() == 19661 && Q(-0.3).raw() == -19661);  // 19660.8 rounds to nearest
static_assert(Q(2).raw() == 131072 && Q(-3).raw() == -196608);
static_assert((Q(1.5) * Q(2)).raw() == 3 << 16);
static_assert((Q(1) / Q(3)).raw() == 21845 && (Q(2) / Q(3)).raw() == 43691);
static_assert(sqrt(Q(2)).raw() == 92682);                 // √2 · 2^16 = 92681.90
static_assert(exp(Q(0)).raw() == 65536 && log(Q(1)).raw() == 0);
static_assert(sin(Q(0)).raw() == 0 && cos(Q(0)).raw() == 65536);
static_assert(atan2(Q(1), Q(0)).raw() == 102944);         // π/2 · 2^16 = 102943.71
static_assert(atan2(Q(0), Q(-1)).raw() == 205887);        // π · 2^16 = 205887.42
static_assert(pow(Q(2), Q(3)).raw() == 8 << 16);
static_assert(std::numeric_limits<Q>::max_exponent10 == 4 && std::numeric_limits<Q>::min().raw() == 1);
// The one trait core asks: fixed point for every supported format, not for float, double, int.
static_assert(roam::is_fixed_point_v<Q> && roam::is_fixed_point_v<roam::Fixed<std::int32_t, 4>> &&
              roam::is_fixed_point_v<roam::Fixed<std::int32_t, 26>>);
static_assert(!roam::is_fixed_point_v<float> && !roam::is_fixed_point_v<double> &&
              !roam::is_fixed_point_v<long double> && !roam::is_fixed_point_v<int>);

double err_lsb(Q got, double want) { return std::abs(double(got) - want) / kLsb; }

/// splitmix64: deterministic pseudo-random 64-bit values from a seed.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t operator()() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
  }
};

}  // namespace

TEST_CASE("fixed point: construction, conversion and rounding") {
  roam::reset_fixed_point_overflows();
  CHECK(raw(1).raw() == 1);
  CHECK(double(raw(1)) == kLsb);
  CHECK(double(Q(-32768.0)) == -32768.0);   // the lowest value is exact, not an overflow
  CHECK(Q(0.5 * kLsb).raw() == 1);           // ties away from zero
  CHECK(Q(-0.5 * kLsb).raw() == -1);
  CHECK(Q(0.49 * kLsb).raw() == 0);
  CHECK(Q(1.25f).raw() == 81920);
  CHECK(float(Q(1.25)) == 1.25f);
  CHECK(int(Q(2.7)) == 2);                   // truncation toward zero, as from a float
  CHECK(int(Q(-2.7)) == -2);
  CHECK(static_cast<std::int8_t>(Q(100)) == 100);
  CHECK(roam::fixed_point_overflows() == 0);

  // Saturating conversions, each counted.
  CHECK(Q(40000) == std::numeric_limits<Q>::max());
  CHECK(Q(-40000) == std::numeric_limits<Q>::lowest());
  CHECK(Q(1e10) == std::numeric_limits<Q>::max());
  CHECK(Q(-1e10) == std::numeric_limits<Q>::lowest());
  CHECK(Q(32767.999995) == std::numeric_limits<Q>::max());  // rounds past the top
  CHECK(Q(std::numeric_limits<double>::infinity()) == std::numeric_limits<Q>::max());
  CHECK(Q(std::numeric_limits<double>::quiet_NaN()).raw() == 0);
  CHECK(Q(40000u) == std::numeric_limits<Q>::max());
  CHECK(static_cast<std::int8_t>(Q(300)) == 127);
  CHECK(static_cast<unsigned>(Q(-1)) == 0u);
  CHECK(roam::fixed_point_overflows() == 10);
  roam::reset_fixed_point_overflows();
  CHECK(roam::fixed_point_overflows() == 0);
}

// Every integer type, signed and unsigned, 8 to 64 bits (std::size_t and std::uint64_t were
// SIZE_MAX for every positive value): in range exact, beyond it saturated and counted.
template <typename I>
void check_integer_conversion() {
  CAPTURE(sizeof(I));
  CAPTURE(std::is_signed<I>::value);
  roam::reset_fixed_point_overflows();
  CHECK(static_cast<I>(Q(3)) == I(3));
  CHECK(static_cast<I>(Q(2.7)) == I(2));
  CHECK(static_cast<I>(Q(0)) == I(0));
  CHECK(static_cast<I>(Q(0.9)) == I(0));
  CHECK(static_cast<I>(Q(127)) == I(127));
  CHECK(static_cast<I>(Q(-0.9)) == I(0));  // truncates to 0: no overflow, even unsigned
  CHECK(roam::fixed_point_overflows() == 0);
  const long long top = static_cast<long long>(std::numeric_limits<Q>::max());  // 32767
  if (static_cast<unsigned long long>(std::numeric_limits<I>::max()) >= 32767ull) {
    CHECK(static_cast<long long>(static_cast<I>(std::numeric_limits<Q>::max())) == top);
  } else {
    CHECK(static_cast<I>(std::numeric_limits<Q>::max()) == std::numeric_limits<I>::max());
    CHECK(roam::fixed_point_overflows() == 1);
    roam::reset_fixed_point_overflows();
  }
  if (std::is_signed<I>::value) {
    CHECK(static_cast<long long>(static_cast<I>(Q(-3))) == -3);
    CHECK(static_cast<long long>(static_cast<I>(Q(-2.7))) == -2);
    const bool wide = static_cast<long long>(std::numeric_limits<I>::min()) <= -32768;
    CHECK(static_cast<I>(std::numeric_limits<Q>::lowest()) ==
          (wide ? I(-32768) : std::numeric_limits<I>::min()));
    CHECK(roam::fixed_point_overflows() == (wide ? 0 : 1));
  } else {
    CHECK(static_cast<I>(Q(-3)) == I(0));  // saturated to 0, counted
    CHECK(static_cast<I>(std::numeric_limits<Q>::lowest()) == I(0));
    CHECK(roam::fixed_point_overflows() == 2);
  }
  roam::reset_fixed_point_overflows();
}

TEST_CASE("fixed point: conversion to every integer type") {
  check_integer_conversion<signed char>();
  check_integer_conversion<unsigned char>();
  check_integer_conversion<char>();
  check_integer_conversion<short>();
  check_integer_conversion<unsigned short>();
  check_integer_conversion<int>();
  check_integer_conversion<unsigned>();
  check_integer_conversion<long>();
  check_integer_conversion<unsigned long>();
  check_integer_conversion<long long>();
  check_integer_conversion<unsigned long long>();
  check_integer_conversion<std::int8_t>();
  check_integer_conversion<std::uint8_t>();
  check_integer_conversion<std::int16_t>();
  check_integer_conversion<std::uint16_t>();
  check_integer_conversion<std::int32_t>();
  check_integer_conversion<std::uint32_t>();
  check_integer_conversion<std::int64_t>();
  check_integer_conversion<std::uint64_t>();
  check_integer_conversion<std::size_t>();
  check_integer_conversion<std::ptrdiff_t>();
  check_integer_conversion<char16_t>();
  check_integer_conversion<char32_t>();
  check_integer_conversion<wchar_t>();
  // And at compile time.
  static_assert(static_cast<std::size_t>(Q(3)) == 3u, "size_t");
  static_assert(static_cast<std::uint64_t>(Q(32767)) == 32767u, "uint64");
  static_assert(static_cast<unsigned long long>(Q(-0.5)) == 0u, "truncates to 0, no overflow");
}

TEST_CASE("fixed point: saturating arithmetic and the overflow counter") {
  const Q top = std::numeric_limits<Q>::max();
  const Q bottom = std::numeric_limits<Q>::lowest();
  roam::reset_fixed_point_overflows();

  CHECK((top - raw(1)) + raw(1) == top);
  CHECK((Q(1.5) + Q(2.25)).raw() == Q(3.75).raw());
  CHECK((Q(1.5) - Q(2.25)).raw() == Q(-0.75).raw());
  CHECK((-Q(2)).raw() == Q(-2).raw());
  CHECK(roam::fixed_point_overflows() == 0);

  CHECK(top + raw(1) == top);
  CHECK(bottom - raw(1) == bottom);
  CHECK(Q(20000) + Q(20000) == top);
  CHECK(Q(-20000) - Q(20000) == bottom);
  CHECK(-bottom == top);
  CHECK(abs(bottom) == top);
  CHECK(roam::fixed_point_overflows() == 6);

  // Multiplication: round to nearest, ties away from zero, so (−a)·b = −(a·b).
  roam::reset_fixed_point_overflows();
  CHECK((raw(1) * Q(0.5)).raw() == 1);
  CHECK((raw(-1) * Q(0.5)).raw() == -1);
  CHECK((raw(3) * Q(0.25)).raw() == 1);  // 0.75 LSB
  CHECK((raw(1) * Q(0.25)).raw() == 0);  // 0.25 LSB
  for (std::int32_t a = -70001; a <= 70001; a += 997) {
    for (std::int32_t b = -300007; b <= 300007; b += 7919) {
      const Q p = raw(a) * raw(b);
      REQUIRE(((-raw(a)) * raw(b)) == -p);
      REQUIRE(std::abs(double(p) - double(raw(a)) * double(raw(b))) <= 0.5 * kLsb);
    }
  }
  CHECK(roam::fixed_point_overflows() == 0);
  CHECK(Q(200) * Q(200) == top);
  CHECK(Q(200) * Q(-200) == bottom);
  CHECK(roam::fixed_point_overflows() == 2);

  // Division: round to nearest, ties away from zero; by zero saturates (0/0 is 0), counted.
  roam::reset_fixed_point_overflows();
  CHECK((Q(-2) / Q(3)).raw() == -43691);
  CHECK((Q(2) / Q(-3)).raw() == -43691);
  CHECK((raw(1) / Q(2)).raw() == 1);  // 0.5 LSB
  CHECK((raw(-1) / Q(2)).raw() == -1);
  CHECK((Q(7.5) / Q(2.5)).raw() == Q(3).raw());
  for (std::int32_t a = -900001; a <= 900001; a += 9973) {
    for (std::int32_t b = 1; b <= 2000000; b = b * 3 + 1) {
      if (std::abs(double(a) / double(b)) >= 32767) continue;  // saturates
      REQUIRE(std::abs(double(raw(a) / raw(b)) - double(raw(a)) / double(raw(b))) <= 0.5 * kLsb);
    }
  }
  CHECK(roam::fixed_point_overflows() == 0);
  CHECK(Q(1) / Q(0) == top);
  CHECK(Q(-1) / Q(0) == bottom);
  CHECK((Q(0) / Q(0)).raw() == 0);
  CHECK(Q(1000) / Q(0.01) == top);
  CHECK(Q(-1000) / Q(0.01) == bottom);
  CHECK(roam::fixed_point_overflows() == 5);

  // Compound assignments and comparisons.
  Q x(1);
  x += Q(0.5);
  CHECK(x == Q(1.5));
  x -= Q(2);
  CHECK(x == Q(-0.5));
  x *= Q(-4);
  CHECK(x == Q(2));
  x /= Q(8);
  CHECK(x == Q(0.25));
  CHECK(Q(1) < Q(2));
  CHECK(Q(-1) <= Q(-1));
  CHECK(Q(3) > Q(-3));
  CHECK(Q(3) >= Q(3));
  CHECK(Q(3) != Q(-3));

  // The counter saturates instead of wrapping back to "no overflow".
  roam::fixed_detail::overflow_count = 0xFFFFFFFEu;
  (void)(top + top);
  (void)(top + top);
  (void)(top + top);
  CHECK(roam::fixed_point_overflows() == 0xFFFFFFFFu);
  roam::reset_fixed_point_overflows();
}

namespace {

struct MathErrors {
  double sqrt = 0, exp = 0, log = 0, sin = 0, cos = 0, atan2 = 0, pow = 0;
  double exp_rel = 0, pow_rel = 0;  // beyond half an LSB, relative, for results above 1
};

// Errors against double evaluated at the exact value of the fixed-point input, in LSB. exp and
// pow work in Q2.30 internally: for results above 1 their error is measured relative to the
// result, beyond the half LSB of the final rounding.
template <typename F>
MathErrors measure_math() {
  const double lsb = std::ldexp(1.0, -F::fraction_bits);
  const double top = double(std::numeric_limits<F>::max());
  MathErrors e;
  auto lsbs = [lsb](F got, double want) { return std::abs(double(got) - want) / lsb; };
  // sqrt, log: every order of magnitude of the raw value, 1 … 2^31.
  for (int i = 0; i <= 20000; ++i) {
    const F x = F::from_raw(std::int32_t(std::min(2147483647.0, std::exp(i * 21.4875 / 20000.0))));
    e.sqrt = std::max(e.sqrt, lsbs(sqrt(x), std::sqrt(double(x))));
    e.log = std::max(e.log, lsbs(log(x), std::log(double(x))));
  }
  for (double v = -25; v < 11; v += 1.3e-3) {
    const F x(std::min(v, top));
    const double want = std::exp(double(x));
    if (want >= top - lsb) continue;
    const double err = std::abs(double(exp(x)) - want);
    if (want <= 1) e.exp = std::max(e.exp, err / lsb);
    else e.exp_rel = std::max(e.exp_rel, (err - 0.5 * lsb) / want);
  }
  for (double v = -40; v < 40; v += 1.7e-3) {
    const F x(v);
    e.sin = std::max(e.sin, lsbs(sin(x), std::sin(double(x))));
    e.cos = std::max(e.cos, lsbs(cos(x), std::cos(double(x))));
  }
  for (double v : {100.0, 1000.5, 20000.25, 32767.9, -32767.9, -12345.678}) {
    if (std::abs(v) >= top) continue;
    const F x(v);
    e.sin = std::max(e.sin, lsbs(sin(x), std::sin(double(x))));
    e.cos = std::max(e.cos, lsbs(cos(x), std::cos(double(x))));
  }
  // atan2: full circles at several radii (the axes and diagonals are on the circles), plus the
  // extreme raw magnitudes.
  for (double radius : {3 * lsb, 1e-3, 0.7, 1.0, 50.0, 1e4}) {
    if (radius >= top) continue;
    for (int i = 0; i < 3600; ++i) {
      const double a = i * 2 * kPi / 3600;
      const F y(radius * std::sin(a)), x(radius * std::cos(a));
      if (x.raw() == 0 && y.raw() == 0) continue;
      e.atan2 = std::max(e.atan2, lsbs(atan2(y, x), std::atan2(double(y), double(x))));
    }
  }
  const std::int32_t extremes[] = {1, -1, 2147483647, -2147483647 - 1, 65536, -65536, 0};
  for (std::int32_t ry : extremes) {
    for (std::int32_t rx : extremes) {
      if (rx == 0 && ry == 0) continue;
      const F y = F::from_raw(ry), x = F::from_raw(rx);
      e.atan2 = std::max(e.atan2, lsbs(atan2(y, x), std::atan2(double(y), double(x))));
    }
  }
  for (double xb = 0.01; xb < 40; xb *= 1.02) {
    for (double yb = -4; yb <= 4; yb += 0.0625) {
      const F x(std::min(xb, top / 2)), y(yb);
      const double want = std::pow(double(x), double(y));
      if (want >= top - lsb) continue;
      const double err = std::abs(double(pow(x, y)) - want);
      if (want <= 1) e.pow = std::max(e.pow, err / lsb);
      else e.pow_rel = std::max(e.pow_rel, (err - 0.5 * lsb) / want);
    }
  }
  return e;
}

void print(const char* name, const MathErrors& e) {
  std::printf("fixed %s max error [LSB]: sqrt %.3f exp %.3f log %.3f sin %.3f cos %.3f atan2 %.3f "
              "pow %.3f; above 1: exp %.1e, pow %.1e relative\n",
              name, e.sqrt, e.exp, e.log, e.sin, e.cos, e.atan2, e.pow, e.exp_rel, e.pow_rel);
}

}  // namespace

// Division and square root avoid 64-bit division and the bit-by-bit root (a reciprocal or
// reciprocal square root from a seed table and Newton steps, or 16-bit digits from 32-bit
// divides, then an exact correction): their
// results must be those of the exact integer operations, bit for bit — every divisor near each
// power of two and a dense pseudo-random sweep, every squared integer and its neighbours.
namespace {
std::uint64_t exact_isqrt_rounded(std::uint64_t n) {
  if (n == 0) return 0;
  std::uint64_t r = std::uint64_t(std::sqrt(double(n)));
  while (r > 0xFFFFFFFFu || r * r > n) --r;
  while (r < 0xFFFFFFFFu && (r + 1) * (r + 1) <= n) ++r;
  return n - r * r > r ? r + 1 : r;
}
}  // namespace

TEST_CASE("fixed point: division and square root equal the exact integer results; exp at every input") {
  // Both ways of taking the root: without a divide (Cortex-M0, the host) and from two 32-bit
  // divides (Cortex-M3/M4); a mismatch of either counts.
  auto isqrt_rounded = [](std::uint64_t n) {
    const std::uint64_t a = roam::fixed_detail::isqrt_rounded_reciprocal(n);
    return a == roam::fixed_detail::isqrt_rounded_digits(n) ? a : ~std::uint64_t(0);
  };
  // Both ways of dividing: by the reciprocal (Cortex-M0, the host) and by 16-bit digits with a
  // 32-bit divide (Cortex-M3/M4); a mismatch of either counts.
  auto divide_u64_u32 = [](std::uint64_t n, std::uint32_t d) {
    const std::uint64_t a = roam::fixed_detail::divide_u64_u32_reciprocal(n, d);
    return a == roam::fixed_detail::divide_u64_u32_digits(n, d) ? a : ~std::uint64_t(0);
  };
  SplitMix64 next{0x9E3779B97F4A7C15u};
  auto want_div = [](std::uint64_t n, std::uint64_t d) {
    const std::uint64_t q = n / d;
    return q >= (std::uint64_t(1) << 32) ? std::uint64_t(1) << 32 : q;
  };
  long mismatches = 0;
  // Divisors at and around every power of two (the seed intervals' edges), every numerator
  // class: 0, below, equal, multiples, the largest Q16.16 numerator, quotients near 2^32.
  for (int e = 0; e <= 31; ++e) {
    for (std::int64_t off = -40; off <= 40; ++off) {
      const std::int64_t db = (std::int64_t(1) << e) + off;
      if (db < 1 || db > (std::int64_t(1) << 31)) continue;
      const std::uint64_t d = std::uint64_t(db);
      for (std::uint64_t n : {std::uint64_t(0), d - 1, d, d * 12345 + d / 2, (std::uint64_t(1) << 47) + d / 2,
                              (std::uint64_t(1) << 57), (d << 31) - 1, (d << 31), (d << 32) - 1, (d << 32)}) {
        if (n > (std::uint64_t(1) << 58)) continue;
        if (divide_u64_u32(n, std::uint32_t(d)) != want_div(n, d)) ++mismatches;
      }
    }
  }
  // Every divisor below 2^16 at a random numerator, and 2·10^6 random pairs (Q16.16 operands).
  for (std::uint64_t d = 1; d < 65536; ++d) {
    const std::uint64_t n = next() >> 7;
    if (divide_u64_u32(n, std::uint32_t(d)) != want_div(n, d)) ++mismatches;
    // and at numerators whose quotient fits (the digits' short cut for small divisors)
    const std::uint64_t fits = next() % (d << 32);
    if (divide_u64_u32(fits, std::uint32_t(d)) != want_div(fits, d)) ++mismatches;
  }
  for (int i = 0; i < 2000000; ++i) {
    const std::uint64_t a = next();
    const std::uint64_t d = ((a & 0xFFFFFFFFu) >> (a >> 59)) % (std::uint64_t(1) << 31) + 1;
    const std::uint64_t n = ((next() >> 33) >> ((a >> 32) % 31)) << 16;
    if (divide_u64_u32(n + d / 2, std::uint32_t(d)) != want_div(n + d / 2, d)) ++mismatches;
  }
  CHECK(mismatches == 0);
  // The Q16.16 operator on top: every 2^−16 … 2^15 magnitude pair of powers and neighbours.
  for (int i = 0; i <= 31; ++i) {
    for (int j = 0; j <= 31; ++j) {
      for (int sa : {-1, 0, 1}) {
        const std::int64_t a = (std::int64_t(1) << i) - 1 + sa, b = (std::int64_t(1) << j) + sa;
        if (a < 0 || a > 2147483647 || b < 1 || b > 2147483647) continue;
        const std::uint64_t n = (std::uint64_t(a) << 16) + std::uint64_t(b) / 2;
        const std::uint64_t q = n / std::uint64_t(b);
        auto clamp = [](std::int64_t v) {
          return std::int32_t(v > 2147483647 ? 2147483647 : v < -2147483648LL ? -2147483648LL : v);
        };
        CHECK((Q::from_raw(std::int32_t(a)) / Q::from_raw(std::int32_t(b))).raw() == clamp(std::int64_t(q)));
        CHECK((Q::from_raw(std::int32_t(-a)) / Q::from_raw(std::int32_t(b))).raw() == clamp(-std::int64_t(q)));
      }
    }
  }
  // Square roots: every n below 2^22, squares and their neighbours at every magnitude, random
  // 64-bit values at every bit length, and the top of the range.
  mismatches = 0;
  for (std::uint64_t n = 0; n < (std::uint64_t(1) << 22); ++n) {
    if (isqrt_rounded(n) != exact_isqrt_rounded(n)) ++mismatches;
  }
  for (int i = 0; i < 3000000; ++i) {
    const std::uint64_t a = next();
    std::uint64_t n = a >> (next() % 64);
    if (i % 3 == 0) {
      const std::uint64_t r = n >> 32;
      n = r * r + (a & 3) - 1 - ((a >> 2) & 1) * r;  // r², its neighbours, and r² − r (the rounding edge)
    }
    if (isqrt_rounded(n) != exact_isqrt_rounded(n)) ++mismatches;
  }
  for (std::uint64_t n = ~std::uint64_t(0); n > ~std::uint64_t(0) - 100000; --n) {
    if (isqrt_rounded(n) != exact_isqrt_rounded(n)) ++mismatches;
  }
  CHECK(mismatches == 0);
  CHECK(isqrt_rounded(~std::uint64_t(0)) == (std::uint64_t(1) << 32));
  // exp at every Q16.16 input from −23 to ln(2^15): within 0.5 LSB + 1e−4 LSB of e^x, and
  // 5e−9 relative above 1 (where the internal error shows in the last bit).
  double exp_lsb = 0, exp_rel = 0;
  for (std::int32_t r = -23 * 65536; r <= 681390; ++r) {
    const double x = r / 65536.0, want = std::exp(x), err = std::abs(double(exp(Q::from_raw(r))) - want);
    if (want <= 1) exp_lsb = std::max(exp_lsb, err / kLsb);
    else exp_rel = std::max(exp_rel, (err - 0.5 * kLsb) / want);
  }
  std::printf("fixed q16.16 exp, every input: %.6f LSB, above 1: %.1e relative\n", exp_lsb, exp_rel);
  CHECK(exp_lsb <= 0.5001);
  CHECK(exp_rel <= 5e-9);
  // The 32 × 32 → 64 products that a Cortex-M0 forms from 16-bit halves.
  mismatches = 0;
  const std::int32_t edges[] = {0, 1, -1, 65535, 65536, -65536, 2147483647, -2147483647 - 1};
  for (std::int32_t a : edges) {
    for (std::int32_t b : edges) {
      if (roam::fixed_detail::mul_s32_by_unsigned(a, b) != std::int64_t(a) * b) ++mismatches;
    }
  }
  for (int i = 0; i < 1000000; ++i) {
    const std::uint64_t r = next();
    const std::uint32_t a = std::uint32_t(r), b = std::uint32_t(r >> 32);
    if (roam::fixed_detail::mul_u32_by_halves(a, b) != std::uint64_t(a) * b) ++mismatches;
    if (roam::fixed_detail::mul_s32_by_unsigned(std::int32_t(a), std::int32_t(b)) !=
        std::int64_t(std::int32_t(a)) * std::int32_t(b)) {
      ++mismatches;
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("fixed point: math functions against double") {
  roam::reset_fixed_point_overflows();
  const MathErrors e = measure_math<Q>();
  print("q16.16", e);
  // Measured: 0.50 LSB for every function (the final rounding of a result good to ~1e−9);
  // exp and pow above 1: 3e−9 and 5e−9 relative.
  CHECK(e.sqrt <= 0.5);
  CHECK(e.log <= 0.51);
  CHECK(e.exp <= 0.51);
  CHECK(e.sin <= 0.51);
  CHECK(e.cos <= 0.51);
  CHECK(e.atan2 <= 0.51);  // 7.7e−6 rad (a table of atan(i/16) and a degree-4 Taylor polynomial there, in Q.30)
  CHECK(e.pow <= 0.51);
  CHECK(e.exp_rel <= 1e-8);
  CHECK(e.pow_rel <= 2e-8);
  CHECK(roam::fixed_point_overflows() == 0);

  // The other formats share the code.
  const MathErrors e20 = measure_math<roam::q12_20>();
  const MathErrors e24 = measure_math<roam::q8_24>();
  print("q12.20", e20);
  print("q8.24", e24);
  for (const MathErrors& m : {e20, e24}) {
    CHECK(m.sqrt <= 0.5);
    CHECK(std::max({m.log, m.exp, m.sin, m.cos, m.pow}) <= 0.75);
    CHECK(m.atan2 <= 1.0);
    CHECK(std::max(m.exp_rel, m.pow_rel) <= 2e-8);
  }
  roam::reset_fixed_point_overflows();
}

TEST_CASE("fixed point: math at the edges of the range and of the domains") {
  const Q top = std::numeric_limits<Q>::max();
  roam::reset_fixed_point_overflows();
  CHECK(err_lsb(exp(Q(10.39)), std::exp(double(Q(10.39)))) <= 2.0);
  CHECK(exp(Q(-11.2)).raw() == 1);  // 0.9 LSB
  CHECK(exp(Q(-12)).raw() == 0);    // below half an LSB: 0, not an overflow
  CHECK(exp(Q(-30000)).raw() == 0);
  CHECK(exp(std::numeric_limits<Q>::lowest()).raw() == 0);
  CHECK(err_lsb(sqrt(top), std::sqrt(double(top))) <= 0.5);
  CHECK(atan2(Q(0), Q(0)).raw() == 0);
  CHECK(atan2(Q(0), Q(5)).raw() == 0);
  CHECK(atan2(Q(-1), Q(0)).raw() == -102944);
  CHECK(err_lsb(atan2(-raw(1), Q(-1)), std::atan2(-kLsb, -1.0)) <= 0.5);  // just below the negative axis
  CHECK(pow(Q(0), Q(2)).raw() == 0);
  CHECK(pow(Q(0), Q(0)).raw() == 65536);
  CHECK(pow(Q(5), Q(0)).raw() == 65536);
  CHECK(pow(Q(1), Q(1000)).raw() == 65536);
  CHECK(pow(Q(0.5), Q(1000)).raw() == 0);
  CHECK(roam::fixed_point_overflows() == 0);
  CHECK(exp(Q(10.4)) == top);
  CHECK(exp(Q(20000)) == top);
  CHECK(log(Q(0)) == std::numeric_limits<Q>::lowest());
  CHECK(log(Q(-1)) == std::numeric_limits<Q>::lowest());
  CHECK(sqrt(Q(-1)).raw() == 0);
  CHECK(pow(Q(2), Q(20)) == top);
  CHECK(pow(Q(1000), Q(1000)) == top);
  CHECK(pow(Q(0), Q(-1)) == top);
  CHECK(pow(Q(-2), Q(2)).raw() == 0);
  CHECK(roam::fixed_point_overflows() == 9);
  // capped_pow: the cap is the answer (Γ far from every wall), not an overflow; domain errors are.
  CHECK(capped_pow(Q(2), Q(20)) == top);
  CHECK(capped_pow(Q(1000), Q(1000)) == top);
  CHECK(capped_pow(Q(2), Q(3)).raw() == 8 << 16);
  CHECK(roam::fixed_point_overflows() == 9);
  CHECK(capped_pow(Q(-2), Q(2)).raw() == 0);
  CHECK(roam::fixed_point_overflows() == 10);
  CHECK(roam::math::pow_capped(2.0, 2000.0) == std::numeric_limits<double>::max());
  CHECK(std::isnan(roam::math::pow_capped(std::nan(""), 2.0)));
  CHECK(isfinite(top));
  CHECK_FALSE(isnan(top));
  CHECK(abs(Q(-2.5)) == Q(2.5));
  roam::reset_fixed_point_overflows();
}

TEST_CASE("fixed point: the generated constant tables are correctly rounded") {
  for (int i = 0; i < 32; ++i) {
    const double r = roam::fixed_detail::kLogRecip[i];
    CHECK(std::abs(r - std::ldexp(1.0 / (1.0 + (i + 0.5) / 32.0), 30)) <= 0.5);
    CHECK(std::abs(roam::fixed_detail::kLogNegLn[i] - std::ldexp(-std::log(std::ldexp(r, -30)), 30)) <= 0.51);
  }
  for (int i = 0; i <= 16; ++i) {
    CHECK(std::abs(roam::fixed_detail::kAtanSixteenthsQ30[i] - std::ldexp(std::atan(i / 16.0), 30)) <= 0.51);
  }
  for (int i = 0; i < 32; ++i) {
    CHECK(std::abs(double(roam::fixed_detail::kExp2NegMidQ31[i]) - std::ldexp(std::exp2(-(i + 0.5) / 32), 31)) <= 0.51);
  }
  CHECK(std::abs(double(roam::fixed_detail::kHalfPiQ30) - std::ldexp(kPi / 2, 30)) <= 0.5);
  CHECK(std::abs(double(roam::fixed_detail::kPiQ30) - std::ldexp(kPi, 30)) <= 0.5);
  CHECK(std::abs(double(roam::fixed_detail::kLn2Q30) - std::ldexp(std::log(2.0), 30)) <= 0.5);
  CHECK(std::abs(double(roam::fixed_detail::kInvLn2Q30) - std::ldexp(1 / std::log(2.0), 30)) <= 0.5);
  CHECK(std::abs(double(roam::fixed_detail::kTwoOverPiQ30) - std::ldexp(2 / kPi, 30)) <= 0.5);
  CHECK(std::abs(std::ldexp(double(roam::fixed_detail::kLn2Q58), -58) - std::log(2.0)) <= 1e-16);
  CHECK(std::abs(std::ldexp(double(roam::fixed_detail::kHalfPiQ62), -62) - kPi / 2) <= 1e-16);
}

TEST_CASE("fixed point: Eigen operations") {
  using V2 = roam::Vector<Q, 2>;
  using V3 = roam::Vector<Q, 3>;
  using M2 = roam::Matrix<Q, 2>;
  using M3 = roam::Matrix<Q, 3>;
  roam::reset_fixed_point_overflows();
  const V3 a(Q(1), Q(-2), Q(2));
  const V3 b(Q(0.5), Q(0.25), Q(-1));
  CHECK(a.norm() == Q(3));
  CHECK(a.squaredNorm() == Q(9));
  CHECK(roam::math::norm(a) == Q(3));
  CHECK(a.dot(b) == Q(-2));
  CHECK(err_lsb(a.normalized()[1], -2.0 / 3.0) <= 1.0);
  CHECK(a.cross(b) == V3(Q(1.5), Q(2), Q(1.25)));
  CHECK(a.cwiseProduct(b) == V3(Q(0.5), Q(-0.5), Q(-2)));
  CHECK(a.cwiseQuotient(b) == V3(Q(2), Q(-8), Q(-2)));
  CHECK(a.cwiseMax(Q(0)) == V3(Q(1), Q(0), Q(2)));
  CHECK(a.cwiseAbs().maxCoeff() == Q(2));
  CHECK(V3::Zero().isZero(Q(0)));
  CHECK_FALSE(V3::Unit(1).isZero(Q(0)));
  CHECK(V2(Q(3), Q(4)).norm() == Q(5));

  // Short vectors: Eigen's norm squares each coefficient in Q16.16, and squares below one LSB
  // vanish; math::norm sums the exact squares in 64 bits.
  const V2 tiny(raw(3), raw(4));
  CHECK(tiny.norm().raw() == 0);
  CHECK(roam::math::norm(tiny).raw() == 5);
  const V2 small(Q(0.003), Q(-0.001));
  CHECK(err_lsb(roam::math::norm(small), std::hypot(double(small[0]), double(small[1]))) <= 0.5);
  // … and it does not overflow where the squares would: ‖(300, 400)‖ = 500.
  CHECK(V2(Q(300), Q(400)).norm() != Q(500));
  CHECK(roam::math::norm(V2(Q(300), Q(400))) == Q(500));
  CHECK(roam::math::norm(V3::Constant(std::numeric_limits<Q>::max())) == std::numeric_limits<Q>::max());
  roam::reset_fixed_point_overflows();

  M2 r = roam::rotation_2d(Q(0.5));
  CHECK(err_lsb(r(0, 0), std::cos(double(Q(0.5)))) <= 0.5);
  const V2 v = r * V2(Q(1), Q(0));
  CHECK(err_lsb(v[1], std::sin(double(Q(0.5)))) <= 0.5);
  CHECK(err_lsb((r.transpose() * r)(0, 0), 1.0) <= 2.0);
  CHECK(err_lsb((r * r)(1, 0), std::sin(1.0)) <= 3.0);

  M3 m;
  m << Q(2), Q(1), Q(0), Q(1), Q(3), Q(1), Q(0), Q(1), Q(4);
  CHECK(m.determinant() == Q(18));
  const V3 rhs(Q(1), Q(2), Q(3));
  const V3 x = m.partialPivLu().solve(rhs);
  const Eigen::Matrix3d md = m.cast<double>();
  const Eigen::Vector3d xd = md.partialPivLu().solve(rhs.cast<double>());
  for (int i = 0; i < 3; ++i) CHECK(err_lsb(x[i], xd[i]) <= 4.0);
  CHECK(((m * x) - rhs).cwiseAbs().maxCoeff().raw() <= 8);
  const M2 m2 = (M2() << Q(0), Q(2), Q(1), Q(1)).finished();  // needs a row swap
  CHECK(m2.determinant() == Q(-2));
  CHECK(m2.partialPivLu().determinant() == Q(-2));
  const V2 y = m2.partialPivLu().solve(V2(Q(2), Q(3)));
  CHECK(y == V2(Q(2), Q(1)));
  CHECK(roam::fixed_point_overflows() == 0);
}

namespace {

template <int D>
double angle(const roam::Vector<double, D>& a, const roam::Vector<double, D>& b) {
  return std::atan2((a.normalized() - a.normalized().dot(b.normalized()) * b.normalized()).norm(),
                    a.normalized().dot(b.normalized()));
}

struct Comparison {
  int points = 0, ill_conditioned = 0;
  double angle = 0, speed = 0;
};

// The velocity in Q16.16 against double at the same (exactly representable) position, over the
// free-space points of a grid: Γ ≥ 1 for every obstacle and a double speed ≥ 0.05 (the direction
// is meaningless at the attractor). Points where the double field itself is ill-conditioned —
// its direction or relative speed changes by more than 20 per unit length (finite differences,
// h = 1e−3): the saddle line behind an obstacle, where ROAM is discontinuous by design, and the
// switch of the sticky-surface rule between two obstacles — are counted and skipped: there an
// error of a few LSB in an intermediate Γ or normal legitimately changes the answer.
template <typename Eval, int D>
Comparison compare_grid(const Eval& eval, const roam::Vector<double, D>& lo,
                        const roam::Vector<double, D>& hi, int n) {
  Comparison c;
  const int nz = D == 3 ? n : 1;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < nz; ++k) {
        const int idx[3] = {i, j, k};
        roam::Vector<Q, D> xq;
        for (int a = 0; a < D; ++a) xq[a] = Q(lo[a] + (hi[a] - lo[a]) * idx[a] / (n - 1));
        const roam::Vector<double, D> x = xq.template cast<double>();
        bool free = true;
        roam::Vector<double, D> vd;
        roam::Vector<Q, D> vq;
        if (!eval(x, xq, &vd, &vq, &free) || !free) continue;
        const double speed = vd.norm();
        if (speed < 0.05) continue;
        double sensitivity = 0;
        for (int a = 0; a < D; ++a) {
          for (double h : {-1e-3, 1e-3}) {
            roam::Vector<double, D> xp = x;
            xp[a] += h;
            roam::Vector<double, D> vp;
            bool unused = true;
            eval(xp, xq, &vp, nullptr, &unused);
            sensitivity = std::max({sensitivity, angle<D>(vp, vd) / 1e-3,
                                    std::abs(vp.norm() / speed - 1) / 1e-3});
          }
        }
        if (sensitivity > 20) {
          ++c.ill_conditioned;
          continue;
        }
        const roam::Vector<double, D> v = vq.template cast<double>();
        ++c.points;
        c.angle = std::max(c.angle, angle<D>(v, vd));
        c.speed = std::max(c.speed, std::abs(v.norm() / speed - 1));
      }
    }
  }
  return c;
}

template <int D, int N>
Comparison compare_scene(const char* name, const roam::Scene<double, D, N>& sd,
                         const roam::Scene<Q, D, N>& sq, double lo, double hi, int n) {
  roam::reset_fixed_point_overflows();
  auto eval = [&](const roam::Vector<double, D>& x, const roam::Vector<Q, D>& xq,
                  roam::Vector<double, D>* vd, roam::Vector<Q, D>* vq, bool* free) {
    *free = roam_test::min_gamma(sd, x) >= 1.0;
    const auto rd = roam::evaluate(sd, x);
    *vd = rd.velocity;
    if (vq) {
      const auto rq = roam::evaluate(sq, xq);
      REQUIRE(rq.ok());
      *vq = rq.velocity;
    }
    return rd.ok();
  };
  const Comparison c = compare_grid<decltype(eval), D>(
      eval, roam::Vector<double, D>::Constant(lo), roam::Vector<double, D>::Constant(hi), n);
  std::printf("fixed q16.16 %-15s %5d points (%d ill-conditioned skipped): worst direction %.2e rad, "
              "worst speed %.2e, overflows %u\n",
              name, c.points, c.ill_conditioned, c.angle, c.speed, roam::fixed_point_overflows());
  CHECK(c.points > 1000);
  CHECK(c.ill_conditioned * 100 < c.points);
  // Saturations happen only within ~3e−5 of a surface, where the importance weight 1/(Γ − 1)
  // exceeds the range (harmless: it is normalized against much smaller ones).
  CHECK(roam::fixed_point_overflows() < 10);
  return c;
}

}  // namespace

TEST_CASE("fixed point: ROAM in Q16.16 matches double over free space") {
  // Measured, worst direction / relative speed: ellipse 3.0e−4 / 3.4e−4, ellipse+box
  // 2.7e−4 / 2.7e−4, ellipsoid 3.8e−4 / 3.6e−4, boundary 3.2e−4 / 2.5e−4, wide radius
  // 5.1e−4 / 2.7e−4, mixed 3D 8.9e−4 / 1.9e−4. (hull_3d is left out: where the velocity points
  // almost straight away from the hull wall, ĉ is within 0.02 rad of −b0, the direction of
  // log_b0(ĉ) amplifies LSB errors of b0 and ĉ by 1/sin ∠(b0, ĉ) ≈ 100, and the result is off by
  // up to 3e−3 rad although the double field is smooth there: a conditioning limit of the
  // rotation tree anchored at b0, not of the scalar.)
  const Comparison e = compare_scene("ellipse_2d", roam_test::ellipse_2d<double>(),
                                     roam_test::ellipse_2d<Q>(), -4, 6, 121);
  const Comparison eb = compare_scene("ellipse_box_2d", roam_test::ellipse_box_2d<double>(),
                                      roam_test::ellipse_box_2d<Q>(), -4, 6, 121);
  const Comparison e3 = compare_scene("ellipsoid_3d", roam_test::ellipsoid_3d<double>(),
                                      roam_test::ellipsoid_3d<Q>(), -3, 4, 22);
  const Comparison bd = compare_scene("boundary_2d", roam_test::boundary_2d<double>(),
                                      roam_test::boundary_2d<Q>(), -5, 5, 121);
  const Comparison wr = compare_scene("wide_radius_2d", roam_test::wide_radius_2d<double>(),
                                      roam_test::wide_radius_2d<Q>(), -4, 6, 121);
  const Comparison mx = compare_scene("mixed_3d", roam_test::mixed_3d<double>(),
                                      roam_test::mixed_3d<Q>(), -3, 4, 22);
  for (const Comparison& c : {e, eb, e3, bd, wr, mx}) {
    CHECK(c.angle < 2e-3);
    CHECK(c.speed < 1e-2);
  }
}

namespace {

// A hand-made learned model: three clusters on a bent line (root 0 ← 1 ← 2), non-trivial
// normalization, support vectors on every regressor.
template <typename S>
struct SmallModel {
  std::vector<S> mean{S(1), S(2)}, scale{S(2), S(0.5)}, attractor{S(-0.5), S(0)};
  std::vector<S> centers{S(0), S(0), S(1.5), S(0.5), S(3), S(0)};
  std::vector<S> local{S(-0.5), S(0), S(0.7), S(0.22), S(2.2), S(0.28)};
  std::vector<std::int32_t> parent{-1, 0, 1};
  std::vector<std::uint32_t> sv_begin{0, 2, 3, 5, 6, 7, 9};
  std::vector<S> sv{S(0.2), S(0.3), S(-0.4), S(-0.2), S(0.1), S(0.1), S(1.2), S(0.8), S(1.8),
                    S(0.1), S(1.5), S(0.4), S(3.1), S(-0.2), S(2.8), S(0.5), S(3.3), S(0.2)};
  std::vector<S> coef{S(0.3), S(-0.2), S(0.5), S(-0.25), S(0.15), S(0.4), S(0.2), S(-0.3), S(0.35)};
  std::vector<S> bias{S(0.05), S(1.0), S(-0.1), S(1.2), S(0.0), S(0.8)};
  std::vector<S> gamma{S(1.0), S(0.5), S(2.0), S(1.0), S(1.5), S(0.8)};

  roam::LearnedModel<S, 2> view() const {
    roam::LearnedModel<S, 2> m;
    m.cluster_count = 3;
    m.position_mean = mean.data();
    m.position_scale = scale.data();
    m.attractor = attractor.data();
    m.centers = centers.data();
    m.parent = parent.data();
    m.local_attractor = local.data();
    m.region_radius = S(2);
    m.shell_width = S(1);
    m.gamma_power = S(2);
    m.max_deviation = S(1.2);
    m.min_speed = S(0.2);
    m.max_speed = S(2);
    m.fade_radius = S(0.3);
    m.sv_begin = sv_begin.data();
    m.support_vectors = sv.data();
    m.sv_coefficients = coef.data();
    m.svr_bias = bias.data();
    m.svr_gamma = gamma.data();
    return m;
  }
};

}  // namespace

TEST_CASE("fixed point: a learned model in Q16.16 matches double") {
  const SmallModel<double> tables_d;
  const SmallModel<Q> tables_q;
  const roam::LearnedModel<double, 2> md = tables_d.view();
  const roam::LearnedModel<Q, 2> mq = tables_q.view();
  REQUIRE(roam::model_is_valid(md));
  REQUIRE(roam::model_is_valid(mq));
  roam::reset_fixed_point_overflows();
  auto eval = [&](const roam::Vector<double, 2>& x, const roam::Vector<Q, 2>& xq,
                  roam::Vector<double, 2>* vd, roam::Vector<Q, 2>* vq, bool*) {
    const auto rd = roam::evaluate_learned(md, x);
    *vd = rd.velocity;
    if (vq) {
      const auto rq = roam::evaluate_learned(mq, xq);
      REQUIRE(rq.ok());
      *vq = rq.velocity;
    }
    return rd.ok();
  };
  const Comparison c = compare_grid<decltype(eval), 2>(eval, roam::Vector<double, 2>(-4, 0),
                                                       roam::Vector<double, 2>(10, 4), 141);
  std::printf("fixed q16.16 learned model   %5d points (%d ill-conditioned skipped): worst direction "
              "%.2e rad, worst speed %.2e, overflows %u\n",
              c.points, c.ill_conditioned, c.angle, c.speed, roam::fixed_point_overflows());
  CHECK(c.points > 5000);
  CHECK(c.angle < 2e-3);
  CHECK(c.speed < 1e-2);
  CHECK(roam::fixed_point_overflows() == 0);  // Γ near a center is capped, not an overflow

  // The same cluster (Voronoi cell) wherever the two nearest centers are not tied.
  int mismatches = 0;
  for (int i = 0; i <= 140; ++i) {
    for (int j = 0; j <= 140; ++j) {
      const roam::Vector<Q, 2> xq(Q(-4 + 0.1 * i), Q(j / 35.0));
      const roam::Vector<double, 2> x = xq.cast<double>();
      const roam::Vector<double, 2> xn(x[0] / 2 - 0.5, x[1] / 0.5 - 4);
      double d2[3];
      for (int k = 0; k < 3; ++k) {
        d2[k] = (xn - roam::Vector<double, 2>(tables_d.centers[2 * k], tables_d.centers[2 * k + 1])).squaredNorm();
      }
      std::sort(d2, d2 + 3);
      if (d2[1] - d2[0] < 1e-3) continue;
      mismatches += roam::evaluate_learned(mq, xq).cluster != roam::evaluate_learned(md, x).cluster;
    }
  }
  CHECK(mismatches == 0);
  roam::reset_fixed_point_overflows();
}

TEST_CASE("fixed point: saturated positions give bounded velocities and are flagged") {
  const Q top = std::numeric_limits<Q>::max();
  const Q bottom = std::numeric_limits<Q>::lowest();
  auto scene = roam_test::ellipse_box_2d<Q>();
  const roam::Vector<Q, 2> extremes[] = {{top, top},       {bottom, bottom}, {top, bottom},
                                         {bottom, Q(0)},    {Q(32000), Q(-31000)}};
  for (const roam::Method method : {roam::Method::rotation, roam::Method::modulation}) {
    scene.method = method;
    for (const roam::Vector<Q, 2>& x : extremes) {
      roam::reset_fixed_point_overflows();
      const auto r = roam::evaluate(scene, x);
      const roam::Vector<double, 2> f = scene.dynamics.evaluate(x).cast<double>();
      const roam::Vector<double, 2> v = r.velocity.cast<double>();
      INFO("x = ", double(x[0]), ", ", double(x[1]), " v = ", v[0], ", ", v[1]);
      CHECK(r.ok());                               // no NaN to fault on: finite by construction
      CHECK(roam::fixed_point_overflows() > 0);    // but the saturation is flagged
      CHECK(v.norm() > 1e4);                       // still heading home, at a saturated speed
      CHECK(angle<2>(v, f) < 0.8);
    }
  }
  // Far, but in range: no overflow at all (the norms of the obstacle code are 64-bit).
  roam::reset_fixed_point_overflows();
  scene.method = roam::Method::rotation;
  const auto far = roam::evaluate(scene, roam::Vector<Q, 2>(Q(-100), Q(200)));
  CHECK(far.ok());
  CHECK(roam::fixed_point_overflows() == 0);

  auto scene3 = roam_test::ellipsoid_3d<Q>();
  roam::reset_fixed_point_overflows();
  const auto r3 = roam::evaluate(scene3, roam::Vector<Q, 3>(top, bottom, top));
  CHECK(r3.ok());
  CHECK(roam::fixed_point_overflows() > 0);
  CHECK(r3.velocity.cast<double>().norm() > 1e4);

  const SmallModel<Q> tables;
  const auto model = tables.view();
  roam::reset_fixed_point_overflows();
  const auto l = roam::evaluate_learned(model, roam::Vector<Q, 2>(top, bottom));
  CHECK(l.ok());
  CHECK(l.velocity.cast<double>().norm() <= double(model.max_speed) + 1e-3);
  CHECK(roam::fixed_point_overflows() > 0);
  roam::reset_fixed_point_overflows();
}

namespace {

template <typename S>
roam::Scene<S, 2, 3> huge_ellipse_scene() {
  // tests/fuzz/corpus/fixed_point/roam-short-normal-11pct-fast, decoded: one ellipse of semi-axes
  // 26214 × 15352 centred 0.63 from x = 0 (deep inside: Γ < 1), smoothness 26214, sticky.
  const auto v = [](std::int32_t r) { return S(double(r) / 65536.0); };  // exact in both
  roam::Scene<S, 2, 3> scene;
  roam::Obstacle<S, 2> o;
  o.center = roam::Vector<S, 2>(v(32760), v(24672));
  o.semi_axes = roam::Vector<S, 2>(v(1717977872), v(1006108672));
  o.rotation = roam::rotation_2d(v(1717986858));
  scene.obstacles.push_back(o);
  scene.roam.smoothness = v(1717986918);
  scene.roam.sticky_surface = true;
  scene.dynamics.attractor = roam::Vector<S, 2>(v(102), v(-143963069));
  return scene;
}

double length(const roam::Vector<Q, 2>& u) { return std::hypot(double(u[0]), double(u[1])); }

}  // namespace

TEST_CASE("fixed point: unit vectors of vectors a few LSB long are unit") {
  // ‖(2, 1) LSB‖ = √5 LSB rounds to 2 LSB: dividing by it gave (1, 0.5), 11.8% long. The
  // fuzz target fixed_point found ROAM 11% faster than f from such a normal (the scene below).
  roam::reset_fixed_point_overflows();
  const roam::Vector<Q, 2> tiny(raw(2), raw(1));
  const roam::Vector<Q, 2> u = roam::math::unit(tiny, roam::math::norm(tiny));
  CHECK(std::abs(length(u) - 1) <= 2 * kLsb);
  CHECK(std::abs(double(u[0]) - 2 / std::sqrt(5.0)) <= kLsb);
  CHECK(std::abs(double(u[1]) - 1 / std::sqrt(5.0)) <= kLsb);
  // Float and double: exactly the quotient, bit for bit.
  const roam::Vector<double, 2> d(3e-300, 1e-300);
  CHECK(roam::math::unit(d, roam::math::safe_norm(d)) == d / roam::math::safe_norm(d));

  // A box normal 2 × 1 LSB outside a corner, a reference direction (2, 1) LSB from the reference
  // point: both were (1, 0.5).
  roam::Obstacle<Q, 2> box;
  box.shape = roam::Shape::box;
  roam::Surface<Q, 2> s = roam::surface_at(box, roam::Vector<Q, 2>(raw(65536 + 2), raw(65536 + 1)));
  CHECK(std::abs(length(s.normal) - 1) <= 2 * kLsb);
  CHECK(std::abs(double(s.normal[1]) - 1 / std::sqrt(5.0)) <= kLsb);
  s = roam::surface_at(box, roam::Vector<Q, 2>(raw(-2), raw(-1)));
  CHECK(std::abs(length(s.reference_direction) - 1) <= 2 * kLsb);
  CHECK(std::abs(double(s.reference_direction[1]) - 1 / std::sqrt(5.0)) <= kLsb);

  // A thin ellipse seen from afar: x_o ⊘ a ⊘ (a / max a) saturated (a counted overflow on an
  // ordinary position); the normal is now formed with ratios ≤ 1.
  roam::Obstacle<Q, 2> thin;
  thin.semi_axes = roam::Vector<Q, 2>(Q(1), Q(0.01));
  roam::Obstacle<double, 2> thin_d;
  thin_d.semi_axes = roam::Vector<double, 2>(1, double(Q(0.01)));
  s = roam::surface_at(thin, roam::Vector<Q, 2>(Q(3), Q(20)));
  const roam::Vector<double, 2> nd = roam::surface_at(thin_d, roam::Vector<double, 2>(3, 20)).normal;
  CHECK(std::abs(double(s.normal[0]) - nd[0]) <= 2 * kLsb);
  CHECK(std::abs(double(s.normal[1]) - nd[1]) <= 2 * kLsb);
  CHECK(roam::fixed_point_overflows() == 0);
}

TEST_CASE("fixed point: unit vectors by one reciprocal are within 0.5 + 2^-14 LSB of v / n") {
  // math::unit multiplies by one reciprocal of the norm instead of dividing each coefficient:
  // against the exact quotient v·2^16/n (in long double) every coefficient is within half an
  // LSB plus the reciprocal's 2^−30 relative error, over norms from 1 LSB to the top of the
  // range, and the unit length keeps its bound.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> bits(0, 31);
  int compared = 0, off_exact = 0;
  double worst = 0, worst_length = 0;
  const auto check = [&](std::int32_t a, std::int32_t b) {
    const roam::Vector<Q, 2> v(raw(a), raw(b));
    const Q n = roam::math::norm(v);
    if (!(n.raw() > 0)) return;
    const roam::Vector<Q, 2> u = roam::math::detail::UnitImpl<Q, 2>::run(v, n);
    for (int i = 0; i < 2; ++i) {
      const long double exact = (long double)(v[i].raw()) * 65536.0L / (long double)(n.raw());
      const double e = double(std::fabs((long double)(u[i].raw()) - exact));
      worst = std::max(worst, e);
      if (u[i] != v[i] / n) ++off_exact;  // the correctly rounded quotient differs (a near tie)
    }
    // (A norm that saturated is no norm: the length bound holds below the top of the range.)
    if (n.raw() < 2147483647 && roam::math::detail::doubled_up_to(v, Q(0.5)) == v) worst_length = std::max(worst_length, std::abs(length(roam::math::unit(v, n)) - 1));
    ++compared;
  };
  for (int i = 0; i < 400000; ++i) {
    const auto draw = [&] {
      const int k = bits(rng);
      const std::int64_t m = std::int64_t(rng() >> (64 - k - 1));  // magnitude below 2^(k+1)
      return std::int32_t(std::max<std::int64_t>(-2147483647, std::min<std::int64_t>(2147483647, (rng() & 1) ? -m : m)));
    };
    check(draw(), draw());
  }
  for (std::int32_t a : {1, 2, 3, 65535, 65536, 65537, 1 << 30, 2147483647, -2147483647})
    for (std::int32_t b : {0, 1, -1, 7, 65536, -2147483647}) check(a, b);
  CHECK(compared > 390000);
  CHECK(worst <= 0.5 + 1.0 / 16384);
  CHECK(worst_length <= 1.5 * kLsb);
  CHECK(off_exact <= compared / 10000);  // near ties only
  MESSAGE("unit by reciprocal: " << compared << " vectors, worst " << worst << " LSB from v·2^16/n, "
                                 << off_exact << " coefficients not the correctly rounded quotient");
}

TEST_CASE("fixed point: doubling a vector up to a threshold in one shift is the doubling loop") {
  // math::detail::doubled_up_to (the normal of an ellipse, short unit vectors, the difference
  // of two tangents in ROAM's far intersection) shifts once instead of doubling in a loop: the same vector, for
  // every magnitude and sign and the thresholds core uses, and v itself where the loop does
  // nothing (zero, already long enough, h ≤ 0).
  roam::reset_fixed_point_overflows();
  const auto loop = [](roam::Vector<Q, 3> v, Q h) {
    for (int i = 0; i < 31 && roam::math::detail::nonzero_below(v, h); ++i) v += v;
    return v;
  };
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> bits(0, 31);
  const auto draw = [&] {
    const int k = bits(rng);
    const std::int64_t m = std::int64_t(rng() >> (64 - k - 1));  // magnitude below 2^(k+1)
    return std::int32_t(std::max<std::int64_t>(-2147483647, std::min<std::int64_t>(2147483647, (rng() & 1) ? -m : m)));
  };
  const Q thresholds[] = {Q(0.25), Q(0.5), std::numeric_limits<Q>::max() / Q(128), raw(1), raw(2),
                          raw(3), raw(1 << 30), Q(0), Q(-1)};
  int compared = 0, doubled = 0;
  for (int i = 0; i < 200000; ++i) {
    const roam::Vector<Q, 3> v(raw(draw()), raw(draw()), raw(i % 3 == 0 ? 0 : draw()));
    for (const Q h : thresholds) {
      const roam::Vector<Q, 3> expected = loop(v, h);
      REQUIRE(roam::math::detail::doubled_up_to(v, h) == expected);
      doubled += expected != v;
      ++compared;
    }
  }
  for (std::int32_t a : {0, 1, -1, 2, 3, -3, 32767, -32768, 65535, 1 << 24, -(1 << 24), 1 << 29})
    for (const Q h : thresholds) {
      const roam::Vector<Q, 3> v(raw(a), raw(-a / 2), Q(0));
      CHECK(roam::math::detail::doubled_up_to(v, h) == loop(v, h));
    }
  CHECK(doubled > compared / 10);  // the shift was exercised (19%), not only the early return
  CHECK(roam::fixed_point_overflows() == 0);
}

TEST_CASE("fixed point: ROAM deep inside a huge ellipse keeps the speed and matches double") {
  // Found by tests/fuzz/fixed_point: |v| = 2455.97 for |f| = 2196.70
  // without any counted overflow. x_o ⊘ a was (−1, 1) LSB, the normal (−1.104, 0.175): 21° off
  // and 11.8% long, so ROAM turned f by 9° and lengthened it by that much. Double leaves f as it is.
  const auto sq = huge_ellipse_scene<Q>();
  const auto sd = huge_ellipse_scene<double>();
  const roam::Vector<Q, 2> x(Q(0), Q(0));
  roam::reset_fixed_point_overflows();
  const roam::Surface<Q, 2> s = roam::surface_at(sq.obstacles[0], x);
  const roam::Vector<double, 2> nd = roam::surface_at(sd.obstacles[0], roam::Vector<double, 2>(0, 0)).normal;
  CHECK(std::abs(length(s.normal) - 1) <= 2 * kLsb);
  CHECK(angle<2>(s.normal.cast<double>(), nd) < 1e-4);
  const auto rq = roam::evaluate(sq, x);
  const auto rd = roam::evaluate(sd, roam::Vector<double, 2>(0, 0));
  CHECK(rq.ok());
  CHECK(roam::fixed_point_overflows() == 0);
  const roam::Vector<double, 2> vq = rq.velocity.cast<double>();
  const double f = sq.dynamics.evaluate(x).cast<double>().norm();
  CHECK(vq.norm() <= f * (1 + 1e-4));
  CHECK(angle<2>(vq, rd.velocity) < 1e-4);
  CHECK(std::abs(vq.norm() / rd.velocity.norm() - 1) < 1e-4);
}

TEST_CASE("fixed point: the RBF sum and its kernel exponential against double") {
  SplitMix64 next{0x2545F4914F6CDD1Du};
  // The kernel e^(−d / 2^48) · 2^16 at every Q16.16 exponent in [0, 24) (d = raw · 2^32) and at
  // two million random d up to 80 (three coordinates of 5), against double.
  double worst = 0;
  auto check = [&](std::uint64_t d) {
    const double want = std::exp(-std::ldexp(double(d), -48)) * 65536.0;
    const double err = std::abs(double(roam::math::detail::rbf_kernel<16>(d)) - want);
    worst = std::max(worst, err);
    return err;
  };
  int bad = 0;
  for (std::uint64_t y = 0; y < (std::uint64_t(24) << 16); ++y) bad += check(y << 32) > 0.52;
  for (int i = 0; i < 2000000; ++i) bad += check(next() % (std::uint64_t(80) << 48)) > 0.52;
  bad += check(~std::uint64_t(0)) > 0.52;
  std::printf("fixed q16.16 rbf kernel      worst %.4f LSB\n", worst);
  CHECK(bad == 0);
  CHECK(roam::math::detail::rbf_kernel<16>(0) == 65536u);

  // The sum: random regressions (1–60 points, √γ up to 8, coefficients up to ±4, positions in a
  // box of ±3 around x) against the same formula in double on the same Q16.16 inputs: within
  // 0.55 LSB per unit of Σ|c_i|, plus the final rounding.
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1p-53; };
  double worst_sum = 0;
  roam::reset_fixed_point_overflows();
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + int(next() % 60);
    std::vector<Q> points(static_cast<std::size_t>(2 * n)), coefficients(static_cast<std::size_t>(n));
    const roam::Vector<Q, 2> x(Q(uniform(-20, 20)), Q(uniform(-20, 20)));
    const Q root_gamma = Q(uniform(0, 8));
    const Q bias = Q(uniform(-2, 2));
    double want = double(bias), budget = 0.5;
    for (int i = 0; i < n; ++i) {
      points[std::size_t(2 * i)] = Q(double(x[0]) + uniform(-3, 3));
      points[std::size_t(2 * i + 1)] = Q(double(x[1]) + uniform(-3, 3));
      coefficients[std::size_t(i)] = Q(uniform(-4, 4));
      const double dx = double(root_gamma) * (double(x[0]) - double(points[std::size_t(2 * i)]));
      const double dy = double(root_gamma) * (double(x[1]) - double(points[std::size_t(2 * i + 1)]));
      want += double(coefficients[std::size_t(i)]) * std::exp(-(dx * dx + dy * dy));
      budget += 0.55 * std::abs(double(coefficients[std::size_t(i)]));
    }
    const Q got = roam::math::rbf_sum<Q, 2>(bias, root_gamma, x, points.data(), coefficients.data(), std::uint32_t(n));
    const double err = err_lsb(got, want);
    worst_sum = std::max(worst_sum, err / budget);
    if (err > budget) {
      FAIL_CHECK("rbf_sum off by " << err << " LSB (budget " << budget << ") in trial " << trial);
      break;
    }
  }
  std::printf("fixed q16.16 rbf sum         worst %.3f of its error budget\n", worst_sum);
  CHECK(roam::fixed_point_overflows() == 0);

  // No point, far points, the range's corners: the bias; nothing saturates unseen.
  const Q far_point[2] = {Q(30000), Q(-30000)};
  const Q one[1] = {Q(1)};
  const roam::Vector<Q, 2> corner(Q::from_raw(std::numeric_limits<std::int32_t>::min()), Q::from_raw(std::numeric_limits<std::int32_t>::max()));
  CHECK(roam::math::rbf_sum<Q, 2>(Q(0.25), Q(3), corner, far_point, one, 0) == Q(0.25));
  CHECK(roam::math::rbf_sum<Q, 2>(Q(0.25), Q(3), corner, far_point, one, 1) == Q(0.25));
  CHECK(roam::math::rbf_sum<Q, 2>(Q(0.25), Q::from_raw(std::numeric_limits<std::int32_t>::max()),
                                  roam::Vector<Q, 2>(Q(1), Q(1)), far_point, one, 1) == Q(0.25));
  CHECK(roam::fixed_point_overflows() == 0);
  // A sum beyond the range saturates, and counts, once.
  std::vector<Q> same(200, Q(0)), big(100, Q(30000));
  CHECK(roam::math::rbf_sum<Q, 2>(Q(0), Q(1), roam::Vector<Q, 2>(Q(0), Q(0)), same.data(), big.data(), 100) ==
        std::numeric_limits<Q>::max());
  CHECK(roam::fixed_point_overflows() == 1);
  roam::reset_fixed_point_overflows();
}

TEST_CASE("fixed point: math::divide gives ÷'s quotients, saturations and counts") {
  SplitMix64 next{0x5DEECE66Du};
  const std::int32_t lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
  const std::int32_t special[] = {0, 1, -1, 2, 65535, 65536, -65536, 65537, hi, lo, lo + 1, 1 << 30, -(1 << 30)};
  auto pick = [&](int i) {
    // Specials, short values (a few LSB), and random bit patterns at random scales.
    if (i % 4 == 0) return special[next() % (sizeof special / sizeof special[0])];
    if (i % 4 == 1) return std::int32_t(next() % 64) - 32;
    return std::int32_t(std::uint32_t(next()) >> (next() % 31));
  };
  int mismatches = 0;
  for (int i = 0; i < 400000; ++i) {
    auto negated = [](std::int32_t r) { return r == std::numeric_limits<std::int32_t>::min() ? r : -r; };
    const roam::Vector<Q, 3> v(raw(pick(i)), raw(pick(i + 1)), raw(negated(pick(i + 2))));
    const Q b = raw((next() & 1) ? pick(i + 3) : negated(pick(i + 3)));
    roam::reset_fixed_point_overflows();
    const roam::Vector<Q, 3> want = v / b;
    const std::uint32_t want_count = roam::fixed_point_overflows();
    roam::reset_fixed_point_overflows();
    const roam::Vector<Q, 3> got = roam::math::divide(v, b);
    if (got != want || roam::fixed_point_overflows() != want_count) {
      if (mismatches++ < 3) {
        MESSAGE("v " << v[0].raw() << " " << v[1].raw() << " " << v[2].raw() << " / " << b.raw() << ": got "
                     << got[0].raw() << " " << got[1].raw() << " " << got[2].raw() << ", want " << want[0].raw()
                     << " " << want[1].raw() << " " << want[2].raw() << " (counts " << roam::fixed_point_overflows()
                     << " vs " << want_count << ")");
      }
    }
  }
  roam::reset_fixed_point_overflows();
  CHECK(mismatches == 0);
}
