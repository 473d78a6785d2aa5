// roam/port/schedule.hpp — the next due time of a periodic transmission (SYNC, heartbeats,
// cyclic feedback): the one scheduler the CANopen master and the simulated drives share.
// Header-only, no heap, no OS headers.
//
//   if (now_us >= next_us) { send(); next_us = roam::port::next_due(next_us, period_us, now_us); }
//
// One period after the previous due time; if that is already past (a stalled loop), one period
// from now: late ticks are dropped, never sent in a burst. The sum saturates at INT64_MAX (a
// huge period, or a clock near the end of its range): never a signed overflow.
#ifndef ROAM_PORT_SCHEDULE_HPP_INCLUDED
#define ROAM_PORT_SCHEDULE_HPP_INCLUDED

#include <cstdint>

namespace roam::port {

/// a + b for b ≥ 0, INT64_MAX instead of an overflow.
constexpr std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  return a > INT64_MAX - b ? INT64_MAX : a + b;
}

/// The due time after `due`, served at `now`, for period > 0; period ≤ 0: `now` (due again at
/// the next call).
constexpr std::int64_t next_due(std::int64_t due, std::int64_t period, std::int64_t now) {
  if (period <= 0) return now;
  due = saturating_add(due, period);
  return due > now ? due : saturating_add(now, period);
}

}  // namespace roam::port

#endif  // ROAM_PORT_SCHEDULE_HPP_INCLUDED
