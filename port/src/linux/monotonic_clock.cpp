#include "roam/port/linux/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace roam::port {

std::int64_t MonotonicClock::now_us() const {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t(t.tv_sec) * 1'000'000 + std::int64_t(t.tv_nsec) / 1000;
}

bool MonotonicClock::sleep_until_us(std::int64_t deadline_us) {
  if (deadline_us <= 0) return true;
  const timespec t{time_t(deadline_us / 1'000'000), long(deadline_us % 1'000'000) * 1000};
  // clock_nanosleep returns the error number (not -1/errno).
  const int r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr);
  return r != EINTR;
}

}  // namespace roam::port
