# Common part of the Cortex-M toolchain files: GCC arm-none-eabi (Debian's gcc-arm-none-eabi
# with newlib). Include it after setting ROAM_ARM_CPU_FLAGS. Bare metal: no exceptions, no RTTI,
# no thread-safe statics or atexit (nothing to run them), each function and object in its own
# section so that --gc-sections keeps only what the firmware uses.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy)
set(CMAKE_SIZE arm-none-eabi-size)
# Try-compiles cannot link a bare-metal executable without a startup file and linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_roam_arm_common "${ROAM_ARM_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno")
set(CMAKE_C_FLAGS_INIT "${_roam_arm_common}")
set(CMAKE_CXX_FLAGS_INIT
    "${_roam_arm_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${ROAM_ARM_CPU_FLAGS}")
# newlib-nano, no start files (the firmware brings its own vector table and reset handler).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ROAM_ARM_CPU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections")
# -O2: Eigen's fixed-size kernels ran in 2.3× fewer instructions than at -Os for +168 bytes.
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2")
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2")
# MinSizeRel: the size-optimized variant the target tests report beside -O2 (same flags else).
set(CMAKE_C_FLAGS_MINSIZEREL_INIT "-Os")
set(CMAKE_CXX_FLAGS_MINSIZEREL_INIT "-Os")

# Libraries and headers come from the host (Eigen, roam's own package); programs run on the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
