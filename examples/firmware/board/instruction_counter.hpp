// Instructions spent in a piece of code, from the SysTick timer (DWT->CYCCNT is not modelled by
// QEMU). Run QEMU with `-icount shift=0`: every instruction then takes 1 ns of virtual time, and
// SysTick runs at the board's core clock (ROAM_FIRMWARE_CLOCK_MHZ: the mps2 boards 25 MHz, 40
// instructions a tick; the micro:bit's nRF51 16 MHz, 62.5) — deterministic, but instructions,
// not cycles (QEMU charges a VSQRT like an ADD). On real hardware the same code counts core
// clock ticks: make instructions() return its argument and read the result as cycles.
#ifndef ROAM_FIRMWARE_INSTRUCTION_COUNTER_HPP
#define ROAM_FIRMWARE_INSTRUCTION_COUNTER_HPP

#include <cstdint>

#include "divide.hpp"

#ifndef ROAM_FIRMWARE_CLOCK_MHZ
#define ROAM_FIRMWARE_CLOCK_MHZ 25
#endif

namespace board {

class InstructionCounter {
 public:
  /// Instructions in `ticks` SysTick ticks: 1 ns of virtual time per instruction.
  static std::uint64_t instructions(std::uint64_t ticks) { return divide(ticks * 1000u, kClockMhz).quotient; }
  /// The mean of `ticks` over `count` calls, in instructions (0 when count is 0).
  static std::uint64_t mean_instructions(std::uint64_t ticks, std::uint32_t count) {
    return count == 0 ? 0 : divide(instructions(ticks), count).quotient;
  }

  /// Starts SysTick free-running over its whole 24-bit range, polled (no interrupt).
  static void start() {
    syst_rvr() = 0x00FFFFFFu;
    syst_cvr() = 0;
    syst_csr() = 0x5u;  // ENABLE, CLKSOURCE = processor clock, no TICKINT
  }
  /// The counter now. The memory clobbers keep loads and stores on their side of the read: GCC
  /// at -Os once moved the stack meter's scan (~29,000 instructions, plain loads) above the
  /// closing read of a measurement, into the measured window.
  static std::uint32_t now() {
    __asm volatile("" ::: "memory");
    const std::uint32_t v = syst_cvr();
    __asm volatile("" ::: "memory");
    return v;
  }
  /// Ticks from `begin` to `end` (SysTick counts down; one wrap of 2^24 ticks at most).
  static std::uint32_t ticks(std::uint32_t begin, std::uint32_t end) { return (begin - end) & 0x00FFFFFFu; }

 private:
  static constexpr std::uint32_t kClockMhz = ROAM_FIRMWARE_CLOCK_MHZ;
  static volatile std::uint32_t& syst_csr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E010u); }
  static volatile std::uint32_t& syst_rvr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E014u); }
  static volatile std::uint32_t& syst_cvr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E018u); }
};

}  // namespace board

#endif
