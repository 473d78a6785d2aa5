# libFuzzer targets (clang only: cmake --preset fuzz). Each <name>.cpp is one target,
# fuzz_<name>, with its seed corpus in corpus/<name>/ (committed, small, synthetic).
#
# ctest (label fuzz) runs every target as a regression: all corpus inputs, then a fixed number
# of mutations from a fixed seed (-runs, -seed: deterministic, unlike -max_total_time). New
# inputs go to a scratch directory in the build tree, crashes to build-fuzz/artifacts/; the
# committed corpus is only read. scripts/fuzz.sh does the long runs.
#
# Instrumentation: the fuzz preset puts -fsanitize=address,undefined,fuzzer-no-link into
# CMAKE_CXX_FLAGS, so the host libraries and roam_codegen are instrumented too (coverage feedback and
# sanitizer checks inside the readers); only the fuzz executables link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ROAM_FUZZ needs clang with libFuzzer (configure with: cmake --preset fuzz)")
endif()

set(ROAM_FUZZ_ARTIFACTS ${PROJECT_BINARY_DIR}/artifacts)
file(MAKE_DIRECTORY ${ROAM_FUZZ_ARTIFACTS})

add_library(roam_fuzz_options INTERFACE)
target_compile_options(roam_fuzz_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(roam_fuzz_options INTERFACE -fsanitize=fuzzer,address,undefined)
target_include_directories(roam_fuzz_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# roam_fuzz_target(<name> RUNS <n> [DICT <file>] LIBS <targets>...)
#   RUNS: executions of the regression test (corpus inputs included), a few seconds' worth.
# Every fuzz program, for the fuzz build preset: it builds these and no other test program.
add_custom_target(roam-fuzz-targets)

function(roam_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "RUNS;DICT" "LIBS")
  add_executable(fuzz_${name} ${name}.cpp)
  add_dependencies(roam-fuzz-targets fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE roam_fuzz_options ${arg_LIBS})
  set(dict "")
  if(arg_DICT)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${arg_DICT})
  endif()
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND}
                   -DFUZZER=$<TARGET_FILE:fuzz_${name}>
                   -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${name}
                   -DARTIFACTS=${ROAM_FUZZ_ARTIFACTS}
                   -DRUNS=${arg_RUNS}
                   -DDICT=${dict}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

roam_fuzz_target(scene_json RUNS 6000 DICT json.dict LIBS roam::schema)
roam_fuzz_target(model_json RUNS 4000 DICT json.dict LIBS roam::schema)
roam_fuzz_target(export_roundtrip RUNS 3000 DICT json.dict LIBS roam_codegen)
roam_fuzz_target(lasa_mat RUNS 2000 DICT mat.dict LIBS roam::demonstrations)
roam_fuzz_target(csv RUNS 6000 DICT csv.dict LIBS roam::demonstrations)
roam_fuzz_target(core_eval RUNS 15000 LIBS roam::core)
roam_fuzz_target(fixed_point RUNS 50000 LIBS roam::core)
# The port's CAN input boundary: codecs, drive adapters and the SDO client (header-only).
roam_fuzz_target(odrive_frames RUNS 20000 LIBS roam::port roam_warnings)
roam_fuzz_target(canopen_frames RUNS 12000 LIBS roam::port roam_warnings)
roam_fuzz_target(sdo_client RUNS 80000 LIBS roam::port roam_warnings)

# The generator of corpus/lasa_mat/ (synthetic MAT-files; the LASA data may not be
# redistributed). Run by hand when the layout changes: make_mat_seeds DIR, then -merge=1.
add_executable(make_mat_seeds make_mat_seeds.cpp)
target_link_libraries(make_mat_seeds PRIVATE PkgConfig::MATIO)
