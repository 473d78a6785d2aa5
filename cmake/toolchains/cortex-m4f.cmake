# Cortex-M4F, hard float (single precision FPU): QEMU's mps2-an386 board, STM32F4 and the like.
#   cmake -S examples/firmware -B build-m4f --toolchain cmake/toolchains/cortex-m4f.cmake ...
set(ROAM_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
