// Vector table and reset handler for the mps2 boards under QEMU (which, unlike the ELF entry,
// uses the table at address 0: initial stack pointer, then the reset vector). The reset
// handler enables the FPU when there is one (before any floating-point instruction), copies
// .data, zeroes .bss, runs the constructors and exits through semihosting with the application's status.
// Every fault prints its name and exits with status 3, so a crash is a failed run, not a hang.
#include <cstdint>

#include "semihosting.hpp"

extern "C" {
extern std::uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern std::uint32_t __stack_top[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
}

int firmware_main();  // the application (main.cpp); C++ does not let code call main()

namespace {

[[noreturn]] void fault(const char* name) {
  semihosting::write("roam-firmware: FAULT ");
  semihosting::write(name);
  semihosting::write("\n");
  semihosting::exit(3);
}

}  // namespace

extern "C" {

// The copy and clear loops stay loops: GCC would make them memcpy and memset calls, and
// memcpy (308 B, used nowhere else) would be linked for a dozen bytes of .data.
[[noreturn]] __attribute__((optimize("no-tree-loop-distribute-patterns"))) void Reset_Handler() {
#if defined(__ARM_FP)
  // CPACR: full access to CP10 and CP11 (the FPU); the barriers make it take effect now.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
#endif
  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;
  for (void (**ctor)() = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();
  semihosting::exit(firmware_main());
}

[[noreturn]] void NMI_Handler() { fault("NMI"); }
[[noreturn]] void HardFault_Handler() { fault("HardFault"); }
[[noreturn]] void MemManage_Handler() { fault("MemManage"); }
[[noreturn]] void BusFault_Handler() { fault("BusFault"); }
[[noreturn]] void UsageFault_Handler() { fault("UsageFault"); }
[[noreturn]] void Unexpected_Handler() { fault("unexpected interrupt"); }

// Cortex-M core vectors; the firmware uses no peripheral interrupts (SysTick is polled).
__attribute__((section(".isr_vector"), used)) const void* const vector_table[16] = {
    __stack_top,
    reinterpret_cast<const void*>(&Reset_Handler),
    reinterpret_cast<const void*>(&NMI_Handler),
    reinterpret_cast<const void*>(&HardFault_Handler),
    reinterpret_cast<const void*>(&MemManage_Handler),
    reinterpret_cast<const void*>(&BusFault_Handler),
    reinterpret_cast<const void*>(&UsageFault_Handler),
    nullptr, nullptr, nullptr, nullptr,
    reinterpret_cast<const void*>(&Unexpected_Handler),  // SVCall
    reinterpret_cast<const void*>(&Unexpected_Handler),  // DebugMonitor
    nullptr,
    reinterpret_cast<const void*>(&Unexpected_Handler),  // PendSV
    reinterpret_cast<const void*>(&Unexpected_Handler),  // SysTick (not enabled as an interrupt)
};

}  // extern "C"
