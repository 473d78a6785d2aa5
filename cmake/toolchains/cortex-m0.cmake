# Cortex-M0/M0+ (ARMv6-M: no FPU, no hardware divide, no 32×32→64 multiply, no CLZ): QEMU's
# microbit board (nRF51822), STM32F0, RP2040 and the like. Q16.16 tables.
#   cmake -S examples/firmware -B build-m0 --toolchain cmake/toolchains/cortex-m0.cmake ...
set(ROAM_ARM_CPU_FLAGS "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
