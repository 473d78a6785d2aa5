// 64-bit by 32-bit unsigned division for the harness's counters and decimals, shift and
// subtract, one out-of-line copy. The C library's __aeabi_uldivmod it replaces is ~830 bytes on
// a Cortex-M3 — 2.5% of a 32 KiB image — and roam's core never divides 64-bit numbers; the
// harness only prints them, outside every timed region, so speed does not matter here.
#ifndef ROAM_FIRMWARE_DIVIDE_HPP
#define ROAM_FIRMWARE_DIVIDE_HPP

#include <cstdint>

namespace board {

struct Quotient {
  std::uint64_t quotient;
  std::uint32_t remainder;
};

/// `n / d` and `n % d`; `d` must not be 0 (every caller divides by a constant).
[[gnu::noinline]] inline Quotient divide(std::uint64_t n, std::uint32_t d) {
  std::uint64_t q = 0, r = 0;  // r < 2·d ≤ 2^33 throughout
  for (int i = 63; i >= 0; --i) {
    r = (r << 1) | ((n >> i) & 1u);
    if (r >= d) {
      r -= d;
      q |= std::uint64_t(1) << i;
    }
  }
  return {q, static_cast<std::uint32_t>(r)};
}

}  // namespace board

#endif
