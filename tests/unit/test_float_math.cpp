// roam/float_math.hpp against double <cmath>: dense sweeps and random samples over each
// function's domain, the error bounds its header states, and C's special cases.
#include <roam/float_math.hpp>
#include <roam/math.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace fm = roam::float_math;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

/// |got − want| in units of the last place of the float nearest want.
double ulps(float got, double want) {
  const float w = std::fabs(static_cast<float>(want));
  double ulp = double(std::nextafter(w, kInf)) - double(w);
  if (!(ulp > 0) || !std::isfinite(ulp)) ulp = double(std::numeric_limits<float>::denorm_min());
  return std::fabs(double(got) - want) / ulp;
}

/// Uniform in [−1, 1), and magnitudes spread over decades.
struct Sampler {
  std::mt19937 engine{20261224u};
  std::uniform_real_distribution<float> unit{-1.0f, 1.0f};
  float uniform() { return unit(engine); }
  float spread(float decades) { return uniform() * std::pow(10.0f, decades * uniform()); }
};

/// Same value and class, with NaN equal to NaN and signed zeros distinguished.
bool same(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b && std::signbit(a) == std::signbit(b);
}
}  // namespace

TEST_CASE("float_math sin, cos: within 2.5 ulp for |x| < 25,700, next to their zeros too") {
  Sampler s;
  double worst_sin = 0, worst_cos = 0, worst_abs = 0;
  for (int i = 0; i < 3000000; ++i) {
    float x = s.spread(4.4f);
    // A third of the samples next to a multiple of π/2, where one of the two passes zero.
    if (i % 3 == 0) x = float(std::round(double(x) / 1.5707963267948966) * 1.5707963267948966) * (1.0f + 1e-6f * s.uniform());
    if (!(std::fabs(x) < 25700.0f)) continue;
    const fm::SinCos sc = fm::sin_cos(x);
    const double ws = std::sin(double(x)), wc = std::cos(double(x));
    worst_sin = std::max(worst_sin, ulps(sc.sin, ws));
    worst_cos = std::max(worst_cos, ulps(sc.cos, wc));
    worst_abs = std::max({worst_abs, std::fabs(double(sc.sin) - ws), std::fabs(double(sc.cos) - wc)});
    REQUIRE(fm::sin(x) == sc.sin);
    REQUIRE(fm::cos(x) == sc.cos);
  }
  MESSAGE("sin ", worst_sin, " ulp, cos ", worst_cos, " ulp, ", worst_abs, " absolute");
  CHECK(worst_sin <= 2.5);
  CHECK(worst_cos <= 2.5);
  CHECK(worst_abs <= 1.2e-7);
  CHECK(worst_sin > 0);  // an approximation of its own, not libm's
  CHECK(same(fm::sin(0.0f), 0.0f));
  CHECK(same(fm::sin(-0.0f), -0.0f));
  CHECK(fm::cos(0.0f) == 1.0f);
}

TEST_CASE("float_math sin, cos: bounded up to 2^23, NaN beyond and for NaN and infinities") {
  Sampler s;
  for (int i = 0; i < 200000; ++i) {
    const float x = s.uniform() * 8388607.0f;
    const fm::SinCos sc = fm::sin_cos(x);
    REQUIRE(std::fabs(sc.sin) <= 1.0f);
    REQUIRE(std::fabs(sc.cos) <= 1.0f);
    REQUIRE(std::fabs(double(sc.sin) * double(sc.sin) + double(sc.cos) * double(sc.cos) - 1.0) < 1e-6);
  }
  for (float x : {8388608.0f, -8388608.0f, 1e30f, kInf, -kInf, kNan}) {
    CAPTURE(x);
    CHECK(std::isnan(fm::sin(x)));
    CHECK(std::isnan(fm::cos(x)));
  }
}

TEST_CASE("float_math atan2: within 3 ulp over every quadrant and magnitude; C's special cases") {
  Sampler s;
  double worst = 0;
  for (int i = 0; i < 3000000; ++i) {
    const float y = s.spread(6.0f), x = s.spread(6.0f);
    worst = std::max(worst, ulps(fm::atan2(y, x), std::atan2(double(y), double(x))));
  }
  MESSAGE("atan2 ", worst, " ulp");
  CHECK(worst <= 3.0);
  CHECK(worst > 0);
  const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e-40f, -3e38f, kInf, -kInf, kNan};
  for (float y : special) {
    for (float x : special) {
      CAPTURE(y);
      CAPTURE(x);
      const float got = fm::atan2(y, x), want = std::atan2(y, x);
      if (std::isnan(want) || want == 0.0f) {
        CHECK(same(got, want));
      } else {
        CHECK(ulps(got, double(want)) <= 3.0);
      }
    }
  }
}

TEST_CASE("float_math exp: within 1.5 ulp over [-87.33, 88.72]; +inf above, 0 below, NaN stays") {
  double worst = 0;
  int count = 0;
  for (float x = -87.33f; x <= 88.72f; x += 1.0f / 2048, ++count) {
    worst = std::max(worst, ulps(fm::exp(x), std::exp(double(x))));
  }
  for (float x = -1e-3f; x <= 1e-3f; x += 1e-7f) worst = std::max(worst, ulps(fm::exp(x), std::exp(double(x))));
  MESSAGE("exp ", worst, " ulp over ", count, " points");
  CHECK(worst <= 1.5);
  CHECK(fm::exp(0.0f) == 1.0f);
  CHECK(fm::exp(88.73f) == kInf);
  CHECK(fm::exp(kInf) == kInf);
  CHECK(fm::exp(-87.34f) == 0.0f);
  CHECK(fm::exp(-kInf) == 0.0f);
  CHECK(std::isnan(fm::exp(kNan)));
}

// The RBF kernel's float exponential (exp without its checks) over its whole domain, every
// x = −k/4096 above −87, and its edges.
TEST_CASE("kernel_exp: float within 1.5e-7 relative of double over [-87, 0], edges exact") {
  double worst = 0;
  for (int k = 0; k < 87 * 4096; ++k) {
    const float x = -float(k) / 4096.0f;
    const double want = std::exp(double(x));
    worst = std::max(worst, std::abs(double(roam::math::kernel_exp(x)) - want) / want);
    REQUIRE(roam::math::kernel_exp(x) == fm::exp(x));
  }
  CHECK(worst < 1.5e-7);
  CHECK(worst > 0);
  CHECK(roam::math::kernel_exp(0.0f) == 1.0f);
  CHECK(roam::math::kernel_exp(-87.0f) == 0.0f);
  CHECK(roam::math::kernel_exp(-1e30f) == 0.0f);
  CHECK(roam::math::kernel_exp(-kInf) == 0.0f);
  CHECK(std::isnan(roam::math::kernel_exp(kNan)));
  CHECK(roam::math::kernel_exp(2.0f) == 1.0f);  // x > 0 is outside the kernel's range: as 0
  CHECK(roam::math::kernel_exp(-1.5) == std::exp(-1.5));  // double: libm's
}

TEST_CASE("float_math log: within 2 ulp for every exponent, denormals too; C's special cases") {
  Sampler s;
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const float x = std::ldexp(1.0f + 0.5f * (s.uniform() + 1.0f), int(150 * s.uniform()));
    if (!(x > 0) || !std::isfinite(x)) continue;
    worst = std::max(worst, ulps(fm::log(x), std::log(double(x))));
  }
  // Every 64th float in [√½, √2 · 2), where m and the exponent's parts meet.
  for (float x = 0.70710677f; x < 2.9f; x = std::nextafter(x, kInf) + 0.0f) {
    worst = std::max(worst, ulps(fm::log(x), std::log(double(x))));
    for (int k = 0; k < 63; ++k) x = std::nextafter(x, kInf);
  }
  MESSAGE("log ", worst, " ulp");
  CHECK(worst <= 2.0);
  CHECK(fm::log(1.0f) == 0.0f);
  CHECK(fm::log(0.0f) == -kInf);
  CHECK(fm::log(-0.0f) == -kInf);
  CHECK(std::isnan(fm::log(-1.0f)));
  CHECK(std::isnan(fm::log(-kInf)));
  CHECK(std::isnan(fm::log(kNan)));
  CHECK(fm::log(kInf) == kInf);
  CHECK(ulps(fm::log(std::numeric_limits<float>::denorm_min()), std::log(double(std::numeric_limits<float>::denorm_min()))) <= 2.0);
}

TEST_CASE("float_math pow: within 2 + 2.5·|y ln x| ulp; C's special cases") {
  Sampler s;
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const float x = std::ldexp(1.0f + 0.5f * (s.uniform() + 1.0f), int(20 * s.uniform()));
    const float y = 8.0f * s.uniform();
    const double want = std::pow(double(x), double(y));
    if (!(want < 3e38) || !(want > 1.2e-38)) continue;
    const double growth = std::fabs(double(y) * std::log(double(x)));
    worst = std::max(worst, (ulps(fm::pow(x, y), want) - 2.0) / std::max(growth, 1e-9));
  }
  MESSAGE("pow: (error − 2 ulp) / |y ln x| at most ", worst);
  CHECK(worst <= 2.5);
  const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, -2.0f, 0.5f, -0.5f, 3.0f, -3.0f, 2.5f, kInf, -kInf, kNan};
  for (float x : special) {
    for (float y : special) {
      CAPTURE(x);
      CAPTURE(y);
      const float got = fm::pow(x, y), want = std::pow(x, y);
      if (std::isnan(want) || std::isinf(want) || want == 0.0f || want == 1.0f) {
        CHECK(same(got, want));
      } else {
        CHECK(ulps(got, double(want)) <= 4.0);
      }
    }
  }
}

TEST_CASE("roam::math takes float_math for float, <cmath> for double") {
  CHECK(roam::math::sin(0.5f) == fm::sin(0.5f));
  CHECK(roam::math::cos(0.5f) == fm::cos(0.5f));
  CHECK(roam::math::exp(0.5f) == fm::exp(0.5f));
  CHECK(roam::math::log(0.5f) == fm::log(0.5f));
  CHECK(roam::math::atan2(0.5f, -0.25f) == fm::atan2(0.5f, -0.25f));
  CHECK(roam::math::pow(0.5f, 1.5f) == fm::pow(0.5f, 1.5f));
  CHECK(roam::math::pow_capped(1e20f, 3.0f) == std::numeric_limits<float>::max());
  CHECK(roam::math::sin(0.5) == std::sin(0.5));
  CHECK(roam::math::atan2(0.5, -0.25) == std::atan2(0.5, -0.25));
  CHECK(roam::math::pow(0.5, 1.5) == std::pow(0.5, 1.5));
}
