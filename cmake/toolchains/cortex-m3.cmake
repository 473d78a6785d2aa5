# Cortex-M3, no FPU (fixed point, or soft float): QEMU's mps2-an385 board, STM32F1 and the like.
#   cmake -S examples/firmware -B build-m3 --toolchain cmake/toolchains/cortex-m3.cmake ...
set(ROAM_ARM_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
