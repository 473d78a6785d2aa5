# ctest -P script: cross-builds one firmware image (examples/firmware) against the roam the
# main build installs into PREFIX, with the model and toolchain given, then checks from its
# symbols that nothing of a heap was linked in and that the arithmetic is what the CPU has:
# no soft double on the M4F (float runs on the FPU), no soft float at all on the M3 (Q16.16).
#   -DBUILD_DIR -DSOURCE_DIR -DPREFIX -DIMAGE_DIR -DTOOLCHAIN -DSCALAR -DBOARD -DMODEL -DNM
#   [-DBUILD_TYPE=Release|MinSizeRel] (-O2, the default, or -Os)
foreach(var BUILD_DIR SOURCE_DIR PREFIX IMAGE_DIR TOOLCHAIN SCALAR BOARD MODEL NM)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} not set")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}" RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "installing roam into ${PREFIX} failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/firmware" -B "${IMAGE_DIR}"
                        --toolchain "${TOOLCHAIN}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX}
                        -DROAM_FIRMWARE_MODEL=${MODEL} -DROAM_FIRMWARE_SCALAR=${SCALAR} -DROAM_FIRMWARE_BOARD=${BOARD}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "configuring the firmware failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${IMAGE_DIR}" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the firmware failed: ${rc}")
endif()

set(elf "${IMAGE_DIR}/roam-firmware.elf")
execute_process(COMMAND ${NM} "${elf}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${NM} ${elf} failed")
endif()
set(forbidden malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
    _Znwj _Znaj _ZdlPv _ZdaPv end _end __heap_start __heap_end)
if(SCALAR STREQUAL "float")
  list(APPEND forbidden __aeabi_dadd __aeabi_dmul __aeabi_ddiv __aeabi_dsub __aeabi_f2d __aeabi_d2f)
else()
  list(APPEND forbidden __aeabi_fadd __aeabi_fmul __aeabi_fdiv __aeabi_dadd __aeabi_dmul __aeabi_ddiv
       __aeabi_f2d __aeabi_i2f __aeabi_i2d)
endif()
foreach(symbol IN LISTS forbidden)
  if(symbols MATCHES "[ \n][A-Za-z] (__wrap_)?${symbol}\n")
    message(FATAL_ERROR "${elf} contains ${symbol}: the image must not link it")
  endif()
endforeach()
message(STATUS "${elf}: no heap, no allocation entry points, no unexpected soft floating point")
