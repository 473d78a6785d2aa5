// Saturation and slew limits: for any input (NaN, Inf, huge, bad dt) the command is finite and
// within the limits.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "roam/port/velocity_limiter.hpp"

using roam::port::VelocityLimiter;

namespace {
template <typename S>
S pick(std::mt19937& rng) {
  static const S special[] = {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                              -std::numeric_limits<S>::infinity(), std::numeric_limits<S>::max(),
                              std::numeric_limits<S>::lowest(), std::numeric_limits<S>::denorm_min(),
                              S(0), S(-0.0), S(1e30), S(-1e30)};
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_int_distribution<int> which(0, 9);
  std::uniform_real_distribution<double> small(-10, 10);
  std::uniform_real_distribution<double> expo(-30, 30);
  switch (kind(rng)) {
    case 0: return special[which(rng)];
    case 1: return S(small(rng));
    case 2: return S(std::pow(10.0, expo(rng)) * (small(rng) > 0 ? 1 : -1));
    default: return S(small(rng) * 0.1);
  }
}

template <typename S>
void property(S max_vel, S max_accel, unsigned seed) {
  std::mt19937 rng(seed);
  VelocityLimiter<S> lim(max_vel, max_accel);
  REQUIRE(lim.configured());
  S prev = S(0);
  for (int i = 0; i < 100000; ++i) {
    const S target = pick<S>(rng);
    const S dt = i % 3 ? S(0.002) : pick<S>(rng);
    bool fault = false;
    const S out = lim.limit(target, dt, &fault);
    REQUIRE(std::isfinite(out));
    REQUIRE(std::fabs(out) <= max_vel);
    REQUIRE(fault == !std::isfinite(target));
    if (dt > S(0) && std::isfinite(dt)) {
      // the slew bound (with rounding slack relative to the values involved)
      const S step = std::fabs(out - prev);
      REQUIRE(step <= max_accel * dt + S(1e-5) * max_vel);
    } else {
      REQUIRE(out == prev);
    }
    prev = out;
  }
}
}  // namespace

TEST_CASE("limiter: finite, saturated, slew-limited for every input (double)") {
  property<double>(2.0, 20.0, 1);
  property<double>(1e6, 1e9, 2);
  property<double>(1e-3, 1e-2, 3);
}

TEST_CASE("limiter: the same in float") {
  property<float>(2.f, 20.f, 4);
  property<float>(1e6f, 1e9f, 5);
}

TEST_CASE("limiter: reaches a constant target at the slew rate, then holds it") {
  VelocityLimiter<double> lim(2.0, 10.0);
  bool fault = false;
  int steps = 0;
  while (lim.last() < 1.5 && steps < 10000) {
    lim.limit(1.5, 0.01, &fault);
    ++steps;
  }
  CHECK(steps == 15);  // 0.1 turn/s per 10 ms step
  CHECK(lim.limit(1.5, 0.01, &fault) == 1.5);
  CHECK(lim.limit(100.0, 10.0, &fault) == 2.0);  // saturated
  CHECK_FALSE(fault);
  CHECK(lim.limit(std::nan(""), 0.01, &fault) == doctest::Approx(1.9));  // NaN → toward 0
  CHECK(fault);
}

TEST_CASE("limiter: bad limits leave it unconfigured, outputting zero") {
  const double bad[] = {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e300};
  for (const double b : bad) {
    VelocityLimiter<double> a(b, 1.0), c(1.0, b);
    CHECK_FALSE(a.configured());
    CHECK_FALSE(c.configured());
    bool fault = false;
    CHECK(a.limit(1.0, 0.1, &fault) == 0.0);
    CHECK(fault);
  }
  VelocityLimiter<double> none;
  bool fault = false;
  CHECK(none.limit(1.0, 0.1, &fault) == 0.0);
  CHECK(fault);
}
