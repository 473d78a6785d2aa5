// roam/port/clock.hpp — the time source of the port (an interface), and ManualClock, a clock
// that moves only when told (tests, simulations: deterministic, no sleeping).
//
//   roam::port::ManualClock clock;          // starts at 0 µs
//   clock.advance_us(2000);
//   streamer.step(clock.now_us());
//
// Contracts: now_us() is monotonic (never goes back) in microseconds from an arbitrary epoch.
// sleep_until_us(t) returns at or after t, or early (returning false) when interrupted (a
// signal): the caller re-checks its stop flag and the time.
#ifndef ROAM_PORT_CLOCK_HPP_INCLUDED
#define ROAM_PORT_CLOCK_HPP_INCLUDED

#include <cstdint>

namespace roam::port {

class Clock {
 public:
  virtual std::int64_t now_us() const = 0;
  virtual bool sleep_until_us(std::int64_t deadline_us) = 0;

 protected:
  ~Clock() = default;
};

/// Time moves by advance_us/set_us, or by sleep_until_us (which jumps to the deadline and
/// calls the optional hook first, so a simulation can run "while the caller sleeps"; a hook
/// that advances the clock past the deadline oversleeps: the time is never set back).
class ManualClock final : public Clock {
 public:
  using SleepHook = void (*)(void* context, std::int64_t from_us, std::int64_t to_us);

  explicit ManualClock(std::int64_t start_us = 0) : now_us_(start_us) {}
  std::int64_t now_us() const override { return now_us_; }
  bool sleep_until_us(std::int64_t deadline_us) override {
    if (deadline_us > now_us_) {
      if (hook_ != nullptr) hook_(hook_context_, now_us_, deadline_us);
      if (now_us_ < deadline_us) now_us_ = deadline_us;  // a hook may have moved past it
    }
    return true;
  }
  void advance_us(std::int64_t dt_us) { if (dt_us > 0) now_us_ += dt_us; }
  void set_us(std::int64_t t_us) { if (t_us > now_us_) now_us_ = t_us; }
  void set_sleep_hook(SleepHook hook, void* context) { hook_ = hook; hook_context_ = context; }

 private:
  std::int64_t now_us_;
  SleepHook hook_ = nullptr;
  void* hook_context_ = nullptr;
};

}  // namespace roam::port

#endif  // ROAM_PORT_CLOCK_HPP_INCLUDED
