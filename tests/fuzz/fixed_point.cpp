// fuzz target fixed_point — roam::q16_16 (core/include/roam/fixed_point.hpp) on arbitrary raw
// values, then a whole Q16.16 scene evaluation. Per operation (+, −, ×, ÷, unary −, abs, sqrt,
// exp, log, pow, sin, cos, atan2, conversions from double, float and integers, to integers)
// asserts, against an exact or long-double reference:
//  * no undefined behaviour (UBSan: shifts, signed overflow, conversions);
//  * saturation instead of wrap-around, and the overflow counter counts exactly the saturations,
//    divisions by zero and domain errors (by one per operation);
//  * the Cortex-M3/M4 division and root (from UDIV) equal the host's, bit for bit;
//  * the documented accuracy: +, −, ×, ÷ and conversions exact (round to nearest, ties away from
//    zero); sqrt, exp, log, sin, cos, atan2 within 1 LSB (plus 2.5e-9 relative for exp); pow
//    within 1 LSB plus the error of ln a in Q.30 carried through |b| (2e-9·|b| relative); the
//    3D norm within 0.5 LSB, and the quotients of its unit vector (one reciprocal) within
//    0.5 + 2^-14 LSB of v·2^16/‖v‖.
// The scene evaluation (ROAM, modulation, none; 2D; raw values for every parameter) must not
// trip a sanitizer, and a fault must come with zero velocity; and without a counted overflow,
// ROAM keeps ‖v‖ ≤ (‖f‖ + 2.6·V)(1 + 1%) + 64 LSB. That bound holds because every unit vector
// the core forms in fixed point is unit within 1.5 LSB however short the vector it comes from
// (math::unit: exact doubling, then the exact norm; found here: a normal built from (−1, 2) LSB
// deep inside a 26214 × 15352 ellipse was 11.8% long and ROAM ran 11% faster than f). What 16
// fraction bits still limit is the direction of vectors that really are a few LSB long (x
// within a few LSB of a center, reference point or corner): about 1 LSB / ‖v‖ rad, which does
// not affect the bound.
#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include "core_checks.hpp"
#include "fuzz_support.hpp"

namespace {

using Q = roam::q16_16;
constexpr std::int64_t kMax = std::numeric_limits<std::int32_t>::max();
constexpr std::int64_t kMin = std::numeric_limits<std::int32_t>::min();
constexpr long double kOne = 65536.0L;

std::string raw_text(std::int64_t a) { return std::to_string(a) + " (" + std::to_string(double(a) / 65536.0) + ")"; }

std::int64_t saturated(std::int64_t v) { return v > kMax ? kMax : (v < kMin ? kMin : v); }

// v / 2^s rounded to nearest, ties away from zero (the type's rounding), exactly.
std::int64_t round_div_pow2(std::int64_t v, int s) {
  const std::int64_t m = v < 0 ? -v : v;
  const std::int64_t q = (m + (std::int64_t(1) << (s - 1))) >> s;
  return v < 0 ? -q : q;
}

struct Counted {
  std::int64_t raw;
  std::uint32_t overflows;
};

template <typename F>
Counted counted(F op) {
  roam::reset_fixed_point_overflows();
  const Q r = op();
  return {r.raw(), roam::fixed_point_overflows()};
}

void expect_exact(const char* op, std::int64_t a, std::int64_t b, std::int64_t exact, const Counted& got,
                  bool domain_error = false) {
  const std::int64_t want = saturated(exact);
  const std::uint32_t overflows = (want != exact || domain_error) ? 1u : 0u;
  ROAM_FUZZ_CHECK(got.raw == want && got.overflows == overflows,
                  std::string(op) + "(" + raw_text(a) + ", " + raw_text(b) + ") = " + raw_text(got.raw) +
                      " with " + std::to_string(got.overflows) + " overflows; expected " + raw_text(want) +
                      " with " + std::to_string(overflows));
}

// `ref` in raw units (value · 2^16); `tolerance` in raw units. Near the range ends either a
// saturated (counted) or an unsaturated result is accepted.
void expect_close(const char* op, std::int64_t a, std::int64_t b, long double ref, long double tolerance,
                  const Counted& got) {
  const std::string what = std::string(op) + "(" + raw_text(a) + ", " + raw_text(b) + ") = " +
                           raw_text(got.raw) + " (" + std::to_string(got.overflows) +
                           " overflows), reference " + std::to_string(double(ref / kOne));
  ROAM_FUZZ_CHECK(got.overflows <= 1, what + ": counted more than once");
  if (ref > kMax + tolerance || ref < kMin - tolerance) {
    ROAM_FUZZ_CHECK(got.raw == (ref > 0 ? kMax : kMin) && got.overflows == 1, what + ": not saturated");
    return;
  }
  const bool near_end = ref > kMax - tolerance || ref < kMin + tolerance;
  if (near_end && got.overflows == 1) {
    ROAM_FUZZ_CHECK(got.raw == (ref > 0 ? kMax : kMin), what + ": counted but not saturated");
    return;
  }
  ROAM_FUZZ_CHECK(got.overflows == 0, what + ": counted an overflow in range");
  ROAM_FUZZ_CHECK(std::abs(static_cast<long double>(got.raw) - ref) <= tolerance, what + ": inaccurate");
}

void scalar_ops(roam_fuzz::ByteReader& in) {
  for (int n = 0; n < 8 && !in.empty(); ++n) {
    const std::uint8_t op = in.byte();
    const std::int64_t a = in.raw<std::int32_t>();
    const std::int64_t b = in.raw<std::int32_t>();
    const Q qa = Q::from_raw(std::int32_t(a)), qb = Q::from_raw(std::int32_t(b));
    const long double va = a / kOne, vb = b / kOne;
    switch (op % 16) {
      case 0:
        expect_exact("+", a, b, a + b, counted([&] { return qa + qb; }));
        break;
      case 1:
        expect_exact("-", a, b, a - b, counted([&] { return qa - qb; }));
        break;
      case 2:
        expect_exact("*", a, b, round_div_pow2(a * b, 16), counted([&] { return qa * qb; }));
        break;
      case 3: {
        const Counted got = counted([&] { return qa / qb; });
        if (b == 0) {
          expect_exact("/", a, b, a > 0 ? kMax : (a < 0 ? kMin : 0), got, true);
        } else {
          const std::int64_t n = (a < 0 ? -a : a) << 16, d = b < 0 ? -b : b;
          const std::int64_t q = (n + d / 2) / d;  // the magnitude rounded to nearest, ties up
          expect_exact("/", a, b, (a < 0) != (b < 0) ? -q : q, got);
          // The Cortex-M3/M4 way (16-bit digits from UDIV) gives the host's quotient.
          using namespace roam::fixed_detail;
          const std::uint64_t un = std::uint64_t(n + d / 2);
          ROAM_FUZZ_CHECK(divide_u64_u32_digits(un, std::uint32_t(d)) == divide_u64_u32_reciprocal(un, std::uint32_t(d)),
                          "divide_u64_u32_digits(" + std::to_string(un) + ", " + std::to_string(d) + ") differs");
        }
        break;
      }
      case 4:
        expect_exact("neg", a, 0, -a, counted([&] { return -qa; }));
        expect_exact("abs", a, 0, a < 0 ? -a : a, counted([&] { return abs(qa); }));
        break;
      case 5:
        if (a < 0) {
          expect_exact("sqrt", a, 0, 0, counted([&] { return sqrt(qa); }), true);
        } else {
          expect_close("sqrt", a, 0, std::sqrt(static_cast<long double>(a) * kOne), 0.5L + 1e-6L,
                       counted([&] { return sqrt(qa); }));
          // The Cortex-M3/M4 root (two UDIVs) gives the host's, here and on a full 64-bit input.
          using namespace roam::fixed_detail;
          for (const std::uint64_t v : {std::uint64_t(a) << 16, (std::uint64_t(a) << 32) | std::uint64_t(std::uint32_t(b))}) {
            ROAM_FUZZ_CHECK(isqrt_rounded_digits(v) == isqrt_rounded_reciprocal(v),
                            "isqrt_rounded_digits(" + std::to_string(v) + ") differs");
          }
        }
        break;
      case 6:
        // The documented bound (fixed_point.hpp): 0.5 LSB + 2.2e-9 relative, measured at every
        // input by tests/unit/test_fixed_point.cpp (1e-9 here was tighter than that: exp(10.3047)
        // is 1.5e-9 off).
        expect_close("exp", a, 0, std::exp(va) * kOne, 1.0L + 2.5e-9L * std::exp(va) * kOne,
                     counted([&] { return exp(qa); }));
        break;
      case 7:
        if (a <= 0) {
          expect_exact("log", a, 0, kMin, counted([&] { return log(qa); }), true);
        } else {
          expect_close("log", a, 0, std::log(va) * kOne, 1.0L, counted([&] { return log(qa); }));
        }
        break;
      case 8: {
        const Counted got = counted([&] { return pow(qa, qb); });
        if (a < 0) {
          expect_exact("pow", a, b, 0, got, true);
        } else if (a == 0) {
          if (b > 0) expect_exact("pow", a, b, 0, got);
          if (b == 0) expect_exact("pow", a, b, 65536, got);
          if (b < 0) expect_exact("pow", a, b, kMax, got, true);
        } else if (b == 0) {
          expect_exact("pow", a, b, 65536, got);
        } else {
          const long double ref = std::pow(va, vb) * kOne;
          // ln a is carried in Q.30 (±~1e-9 with the log's own error) and multiplied by b, so
          // the relative error grows with |b|: up to 3.4e-5 at |b| = 32768 (found by this
          // target; the header now says so: 5e-9 for |b| ≤ 4, 1e-8 + 2e-9·|b| in general).
          const long double rel = 1e-8L + std::abs(vb) * 2e-9L;
          expect_close("pow", a, b, ref, 1.0L + rel * ref, got);
        }
        break;
      }
      case 9:
        expect_close("sin", a, 0, std::sin(va) * kOne, 1.0L, counted([&] { return sin(qa); }));
        break;
      case 10:
        expect_close("cos", a, 0, std::cos(va) * kOne, 1.0L, counted([&] { return cos(qa); }));
        break;
      case 11:
        expect_close("atan2", a, b, (a == 0 && b == 0) ? 0.0L : std::atan2(va, vb) * kOne, 1.0L,
                     counted([&] { return atan2(qa, qb); }));
        break;
      case 12: {
        // From double: raw bits, so NaN, ±Inf, denormals and huge values appear.
        std::uint64_t bits = std::uint64_t(a) << 32 | std::uint32_t(b);
        double v;
        std::memcpy(&v, &bits, sizeof v);
        const Counted got = counted([&] { return Q(v); });
        if (std::isnan(v)) {
          expect_exact("from double", a, b, 0, got, true);
        } else {
          const long double scaled = static_cast<long double>(v) * kOne;
          const long double r = std::round(scaled);  // ties away from zero
          expect_exact("from double", a, b,
                       r > 4e18L ? kMax + 1 : (r < -4e18L ? kMin - 1 : static_cast<std::int64_t>(r)), got);
        }
        float fv;
        const std::uint32_t fbits = std::uint32_t(a);
        std::memcpy(&fv, &fbits, sizeof fv);
        const Counted fgot = counted([&] { return Q(fv); });
        if (std::isnan(fv)) {
          expect_exact("from float", a, 0, 0, fgot, true);
        } else {
          const long double r = std::round(static_cast<long double>(fv) * kOne);
          expect_exact("from float", a, 0,
                       r > 4e18L ? kMax + 1 : (r < -4e18L ? kMin - 1 : static_cast<std::int64_t>(r)), fgot);
        }
        break;
      }
      case 13: {
        // From integers (saturating) and back to integers (truncating, saturating).
        const std::int64_t i = a * 65536 + b;  // any int64 magnitude up to 2^47
        const Counted got = counted([&] { return Q(i); });
        expect_exact("from int64", i, 0, i > 32767 ? kMax + 1 : (i < -32768 ? kMin - 1 : i * 65536), got);
        roam::reset_fixed_point_overflows();
        const std::int64_t t = a / 65536;  // truncation toward zero, as C++ division
        const auto i8 = static_cast<std::int8_t>(qa);
        const std::int64_t want8 = t > 127 ? 127 : (t < -128 ? -128 : t);
        ROAM_FUZZ_CHECK(i8 == want8 && roam::fixed_point_overflows() == (want8 != t ? 1u : 0u),
                        "to int8 of " + raw_text(a));
        roam::reset_fixed_point_overflows();
        const auto u8 = static_cast<std::uint8_t>(qa);
        const std::int64_t wantu = t > 255 ? 255 : (t < 0 ? 0 : t);
        ROAM_FUZZ_CHECK(u8 == wantu && roam::fixed_point_overflows() == (wantu != t ? 1u : 0u),
                        "to uint8 of " + raw_text(a));
        roam::reset_fixed_point_overflows();
        ROAM_FUZZ_CHECK(static_cast<std::int32_t>(qa) == t && roam::fixed_point_overflows() == 0,
                        "to int32 of " + raw_text(a));
        ROAM_FUZZ_CHECK(static_cast<double>(qa) == double(a) / 65536.0, "to double of " + raw_text(a));
        break;
      }
      case 14: {
        // Compound assignments are the operators.
        Q x = qa;
        roam::reset_fixed_point_overflows();
        x += qb;
        x -= qb;
        x *= qb;
        if (b != 0) x /= qb;
        const std::uint32_t overflows = roam::fixed_point_overflows();
        Q y = qa;
        roam::reset_fixed_point_overflows();
        y = y + qb;
        y = y - qb;
        y = y * qb;
        if (b != 0) y = y / qb;
        ROAM_FUZZ_CHECK(x == y && overflows == roam::fixed_point_overflows(), "compound assignment differs");
        break;
      }
      default: {
        // The norm: exact squares of the raw values, correctly rounded square root.
        roam::Vector<Q, 3> v(qa, qb, Q::from_raw(std::int32_t(a ^ b)));
        roam::reset_fixed_point_overflows();
        const Q n = roam::math::norm(v);
        long double sum = 0;
        for (int k = 0; k < 3; ++k) sum += static_cast<long double>(v[k].raw()) * v[k].raw();
        const long double ref = std::sqrt(sum);
        const Counted got{n.raw(), roam::fixed_point_overflows()};
        expect_close("norm", a, b, ref, 0.5L + 1e-6L, got);
        // The unit vector's quotients (math::unit: one reciprocal of the norm): each within
        // 0.5 + 2^−14 LSB of v·2^16/n, for any norm the type holds.
        if (n.raw() > 0 && n.raw() < kMax) {
          const roam::Vector<Q, 3> u = roam::math::detail::UnitImpl<Q, 3>::run(v, n);
          for (int k = 0; k < 3; ++k) {
            const long double exact = static_cast<long double>(v[k].raw()) * kOne / n.raw();
            ROAM_FUZZ_CHECK(std::abs(static_cast<long double>(u[k].raw()) - exact) <= 0.5L + 1.0L / 16384,
                            "unit(" + raw_text(v[k].raw()) + " / " + raw_text(n.raw()) + ") = " + raw_text(u[k].raw()));
          }
        }
        break;
      }
    }
  }
}

// A 2D Q16.16 scene from raw values: every parameter any 32-bit pattern.
void scene_evaluation(roam_fuzz::ByteReader& in) {
  roam::Scene<Q, 2, 3> scene;
  const auto q = [&] { return Q::from_raw(in.raw<std::int32_t>()); };
  const auto v2 = [&] {
    const Q x = q();
    return roam::Vector<Q, 2>(x, q());
  };
  const int count = in.byte() % 4;
  for (int i = 0; i < count; ++i) {
    const std::uint8_t flags = in.byte();
    roam::Obstacle<Q, 2> o;
    o.shape = flags & 1u ? roam::Shape::box : roam::Shape::ellipse;
    o.boundary = flags & 2u;
    o.center = v2();
    o.semi_axes = v2();
    o.rotation = roam::rotation_2d(q());
    if (flags & 4u) o.margin = q();
    if (flags & 8u) o.reference_point = v2();
    if (flags & 16u) o.velocity = v2();
    scene.obstacles.push_back(o);
  }
  const std::uint8_t pflags = in.byte();
  if (pflags & 1u) scene.roam.convergence_radius = q();
  if (pflags & 2u) scene.roam.smoothness = q();
  scene.roam.sticky_surface = pflags & 4u;
  scene.dynamics.attractor = v2();
  if (pflags & 8u) scene.dynamics.gain = q();
  if (pflags & 16u) scene.dynamics.max_speed = q();
  const roam::Vector<Q, 2> x = v2();
  for (const roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    scene.method = m;
    roam::reset_fixed_point_overflows();
    const roam::Vector<Q, 2> f = scene.dynamics.evaluate(x);
    const roam::Result<Q, 2> r = roam::evaluate(scene, x);
    const bool clean = roam::fixed_point_overflows() == 0;
    if (!r.ok()) ROAM_FUZZ_CHECK(r.velocity.isZero(Q(0)), "fixed point: fault without zero velocity");
    if (!clean || m != roam::Method::rotation) continue;
    const auto ld = [](const roam::Vector<Q, 2>& v) {
      return std::hypot(static_cast<long double>(double(v[0])), static_cast<long double>(double(v[1])));
    };
    long double V = 0;
    for (const auto& o : scene.obstacles) V = std::fmax(V, ld(o.velocity));
    // 1%: unit vectors built from vectors only a few hundred LSB long (the normal deep inside
    // a large ellipse) are off by that much in Q16.16.
    const long double bound = (ld(f) + 2.6L * V) * (1 + 1e-2L) + 64.0L / kOne;
    ROAM_FUZZ_CHECK(ld(r.velocity) <= bound,
                    "fixed point ROAM: |v| = " + std::to_string(double(ld(r.velocity))) + " above " +
                        std::to_string(double(bound)) + " without any counted overflow");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  roam_fuzz::ByteReader in(data, size);
  if (in.byte() & 1u) {
    scene_evaluation(in);
  } else {
    scalar_ops(in);
  }
  return 0;
}
