// roam/port/linux/monotonic_clock.hpp — roam::port::Clock on CLOCK_MONOTONIC, sleeping with
// clock_nanosleep(TIMER_ABSTIME) (absolute deadlines: no drift, the cheapest expiry path —
// docs/can.md S14). Linux only.
//
//   roam::port::MonotonicClock clock;
//   std::int64_t next = clock.now_us();
//   for (;;) { work(); next += 2000; clock.sleep_until_us(next); }
//
// sleep_until_us returns false when a signal interrupted the sleep (the caller re-checks its
// stop flag), true at or after the deadline.
#ifndef ROAM_PORT_LINUX_MONOTONIC_CLOCK_HPP_INCLUDED
#define ROAM_PORT_LINUX_MONOTONIC_CLOCK_HPP_INCLUDED

#include <cstdint>

#include "roam/port/clock.hpp"

namespace roam::port {

class MonotonicClock final : public Clock {
 public:
  std::int64_t now_us() const override;
  bool sleep_until_us(std::int64_t deadline_us) override;
};

}  // namespace roam::port

#endif  // ROAM_PORT_LINUX_MONOTONIC_CLOCK_HPP_INCLUDED
