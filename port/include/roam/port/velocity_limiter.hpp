// roam/port/velocity_limiter.hpp — saturation and slew limit of one velocity command
// (docs/can.md S8). Header-only, no heap, no exceptions; float or double.
//
//   roam::port::VelocityLimiter<double> lim(2.0, 20.0);   // |v| ≤ 2 turn/s, |dv/dt| ≤ 20 turn/s²
//   bool fault = false;
//   const double v = lim.limit(target_turns_per_s, 0.002, &fault);   // dt = one 500 Hz cycle
//
// Contracts (for every input: NaN, ±Inf, huge, negative or zero dt):
//  - the output is finite, |out| ≤ max_vel, and |out − previous| ≤ max_accel·dt;
//  - a non-finite target is taken as 0 and sets *fault (the caller latches it);
//  - a non-finite or non-positive dt holds the previous output;
//  - limits outside (0, kMaxLimit] make the limiter unconfigured: it outputs 0 and faults.
#ifndef ROAM_PORT_VELOCITY_LIMITER_HPP_INCLUDED
#define ROAM_PORT_VELOCITY_LIMITER_HPP_INCLUDED

#include <cmath>

namespace roam::port {

template <typename S>
class VelocityLimiter {
 public:
  /// Larger limits are refused: they would let max_vel − (−max_vel) overflow a float.
  static constexpr S kMaxLimit = S(1e9);

  VelocityLimiter() = default;
  VelocityLimiter(S max_vel, S max_accel) { configure(max_vel, max_accel); }

  /// False (and unconfigured) unless both limits are finite and in (0, kMaxLimit].
  bool configure(S max_vel, S max_accel) {
    ok_ = valid(max_vel) && valid(max_accel);
    max_vel_ = ok_ ? max_vel : S(0);
    max_accel_ = ok_ ? max_accel : S(0);
    last_ = S(0);
    return ok_;
  }
  bool configured() const { return ok_; }
  S max_vel() const { return max_vel_; }
  S max_accel() const { return max_accel_; }

  S limit(S target, S dt_s, bool* fault) {
    if (!ok_) {
      *fault = true;
      last_ = S(0);
      return last_;
    }
    if (!std::isfinite(target)) {
      *fault = true;
      target = S(0);
    }
    target = clamp(target, max_vel_);
    if (!(dt_s > S(0)) || !std::isfinite(dt_s)) return last_;
    // |target − last_| ≤ 2·max_vel: a step above that limits nothing, and capping it keeps
    // max_accel·dt finite for any dt.
    const S max_step = dt_s >= S(2) * max_vel_ / max_accel_ ? S(2) * max_vel_ : max_accel_ * dt_s;
    last_ = clamp(last_ + clamp(target - last_, max_step), max_vel_);
    return last_;
  }

  /// The previous output (0 after construction or reset).
  S last() const { return last_; }
  /// Restarts from `current` (clamped; non-finite → 0), e.g. the measured velocity at arming.
  void reset(S current = S(0)) { last_ = std::isfinite(current) ? clamp(current, max_vel_) : S(0); }

 private:
  static bool valid(S v) { return std::isfinite(v) && v > S(0) && v <= kMaxLimit; }
  static S clamp(S v, S bound) { return v > bound ? bound : (v < -bound ? -bound : v); }

  S max_vel_ = S(0);
  S max_accel_ = S(0);
  S last_ = S(0);
  bool ok_ = false;
};

}  // namespace roam::port

#endif  // ROAM_PORT_VELOCITY_LIMITER_HPP_INCLUDED
