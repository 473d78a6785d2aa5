// Stack painting: fill the unused stack below the caller with a pattern, run the code, then
// find the deepest word that changed. Measures what a call really used, including library
// calls that -fstack-usage cannot see through.
#ifndef ROAM_FIRMWARE_STACK_METER_HPP
#define ROAM_FIRMWARE_STACK_METER_HPP

#include <cstdint>

extern "C" std::uint32_t __stack_limit[];

namespace board {

class StackMeter {
 public:
  static constexpr std::uint32_t kPattern = 0xA5C3E1F0u;

  /// Paints from the bottom of the stack to just below the current stack pointer.
  __attribute__((noinline)) void paint() {
    top_ = current_sp() - 16;  // keep clear of this frame
    for (volatile std::uint32_t* p = __stack_limit; p < top_; ++p) *p = kPattern;
  }
  /// Bytes used below the painted top since paint().
  std::uint32_t used_bytes() const {
    const std::uint32_t* p = __stack_limit;
    while (p < top_ && *p == kPattern) ++p;
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(top_) - reinterpret_cast<std::uintptr_t>(p));
  }

 private:
  static std::uint32_t* current_sp() {
    std::uint32_t* sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    return sp;
  }
  std::uint32_t* top_ = __stack_limit;
};

}  // namespace board

#endif
