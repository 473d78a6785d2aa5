// ARM semihosting: the debugger (here QEMU, `-semihosting-config enable=on,target=native`)
// performs the call at `bkpt 0xab`. Only two calls are used: SYS_WRITE0 for text and
// SYS_EXIT_EXTENDED for an exit status (plain SYS_EXIT only says success or failure).
// No printf: newlib's pulls in malloc, and the firmware proves it has no heap.
#ifndef ROAM_FIRMWARE_SEMIHOSTING_HPP
#define ROAM_FIRMWARE_SEMIHOSTING_HPP

#include <cstdint>

namespace semihosting {

inline int call(int op, const void* arg) {
  register int r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/// Writes a NUL-terminated string to the host's console.
inline void write(const char* text) { call(0x04, text); }

/// Ends the program with `status` (ADP_Stopped_ApplicationExit).
[[noreturn]] inline void exit(int status) {
  const std::uint32_t block[2] = {0x20026u, static_cast<std::uint32_t>(status)};
  call(0x20, block);
  for (;;) {
  }
}

}  // namespace semihosting

#endif
