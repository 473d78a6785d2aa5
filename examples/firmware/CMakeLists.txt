# roam firmware for QEMU's mps2 boards: cross-compile with a toolchain file from roam's
# cmake/toolchains/, against an installed (or build-tree) roam whose exporter (roam-export)
# writes the tables of the model and scenes at build time.
#
#   cmake -S examples/firmware -B build-m4f --toolchain cmake/toolchains/cortex-m4f.cmake \
#         -DCMAKE_PREFIX_PATH=<roam prefix> -DROAM_FIRMWARE_MODEL=angle.json \
#         -DROAM_FIRMWARE_SCALAR=float -DROAM_FIRMWARE_BOARD=mps2-an386
#   cmake --build build-m4f
#   qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -icount shift=0 \
#     -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi \
#     -kernel build-m4f/roam-firmware.elf
cmake_minimum_required(VERSION 3.25)
project(roam_firmware LANGUAGES C CXX)

set(ROAM_FIRMWARE_MODEL "" CACHE FILEPATH "The learned model file (roam learn) to compile in")
set(ROAM_FIRMWARE_OBSTACLES "${CMAKE_CURRENT_SOURCE_DIR}/../scenes/angle_obstacle.json" CACHE FILEPATH
    "Scene whose obstacles the control step avoids (its dynamics are unused: the model is the dynamics)")
set(ROAM_FIRMWARE_ELLIPSE "${CMAKE_CURRENT_SOURCE_DIR}/../scenes/ellipse_2d.json" CACHE FILEPATH
    "One-ellipse scene for the single-obstacle ROAM figure")
set(ROAM_FIRMWARE_SCALAR "float" CACHE STRING "float (FPU) or q16.16 (no FPU)")
set(ROAM_FIRMWARE_BOARD "mps2-an386" CACHE STRING
    "The QEMU board the image is for: mps2-an386 (M4F), mps2-an385 (M3) or microbit (M0)")
if(NOT ROAM_FIRMWARE_MODEL)
  message(FATAL_ERROR "ROAM_FIRMWARE_MODEL: give the model file to compile in (roam learn … --out model.json)")
endif()

# The board's memory map and core clock (SysTick counts it: instructions per tick).
if(ROAM_FIRMWARE_BOARD STREQUAL "microbit")
  set(linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/microbit.ld)
  set(clock_mhz 16)
else()
  set(linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/mps2.ld)
  set(clock_mhz 25)
endif()

find_package(roam 0.1 REQUIRED)

add_executable(roam-firmware main.cpp arm_bench.cpp board/startup.cpp)
set_target_properties(roam-firmware PROPERTIES SUFFIX ".elf")
target_include_directories(roam-firmware PRIVATE board)
target_compile_features(roam-firmware PRIVATE cxx_std_17)
set_target_properties(roam-firmware PROPERTIES CXX_EXTENSIONS OFF)
target_compile_definitions(roam-firmware PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO EIGEN_DONT_VECTORIZE
                           ROAM_FIRMWARE_BOARD="${ROAM_FIRMWARE_BOARD}" ROAM_FIRMWARE_CLOCK_MHZ=${clock_mhz})
target_compile_options(roam-firmware PRIVATE -Wall -Wextra -Wpedantic -Wdouble-promotion -fstack-usage)
roam_add_model(roam-firmware MODEL ${ROAM_FIRMWARE_MODEL} SCALAR ${ROAM_FIRMWARE_SCALAR} NAME firmware_model)
roam_add_scene(roam-firmware SCENE ${ROAM_FIRMWARE_OBSTACLES} SCALAR ${ROAM_FIRMWARE_SCALAR} NAME firmware_obstacles)
roam_add_scene(roam-firmware SCENE ${ROAM_FIRMWARE_ELLIPSE} SCALAR ${ROAM_FIRMWARE_SCALAR} NAME firmware_ellipse)

# No heap, proven at link time: every allocation entry point is wrapped to a symbol nobody
# defines, so any use of one fails the link; the linker script has no heap either.
set(no_heap malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
    _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t)
foreach(symbol IN LISTS no_heap)
  target_link_options(roam-firmware PRIVATE -Wl,--wrap=${symbol})
endforeach()
target_link_options(roam-firmware PRIVATE -T${linker_script}
                    -Wl,-Map=$<TARGET_FILE_DIR:roam-firmware>/roam-firmware.map -Wl,--print-memory-usage)
set_target_properties(roam-firmware PROPERTIES LINK_DEPENDS ${linker_script})
target_link_libraries(roam-firmware PRIVATE roam::core m)
