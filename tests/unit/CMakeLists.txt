# Core unit and property tests, in double and float.
add_executable(roam-core-tests
  main.cpp
  test_directional_space.cpp
  test_obstacle.cpp
  test_rotational_avoider.cpp
  test_modulation_avoider.cpp
  test_properties.cpp
  test_reference.cpp
  test_edge_cases.cpp
  test_learned_model.cpp
  test_fixed_point.cpp
  test_float_math.cpp
  test_kinematics.cpp)
target_link_libraries(roam-core-tests PRIVATE roam::core roam_example_scenes doctest::doctest roam_warnings)
target_compile_definitions(roam-core-tests PRIVATE ROAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME core COMMAND roam-core-tests)

# Release tier only (scripts/test.sh runs both): the no-heap test replaces malloc itself, which
# AddressSanitizer also does; the other two check build properties (flags, bit-equal answers),
# and their evaluations are the core tests' own, which the sanitize tier runs.
if(NOT ROAM_SANITIZE)
  # No heap in an evaluation: replacement operator new / malloc count, and Eigen's own check.
  add_executable(roam-no-heap-test test_no_heap.cpp)
  target_link_libraries(roam-no-heap-test PRIVATE roam::core roam_example_scenes doctest::doctest roam_warnings)
  target_compile_definitions(roam-no-heap-test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  add_test(NAME no_heap COMMAND roam-no-heap-test)

  # The core must build with exceptions and RTTI off, as on a microcontroller, and give the same
  # answers bit for bit as a hosted build: roam-freestanding-expected (normal flags) writes its
  # values at build time, the freestanding program compares its own with them.
  add_executable(roam-freestanding-expected freestanding_expected.cpp)
  target_link_libraries(roam-freestanding-expected PRIVATE roam::core roam_example_scenes roam_warnings)
  set(expected ${CMAKE_CURRENT_BINARY_DIR}/freestanding/freestanding_expected.hpp)
  add_custom_command(OUTPUT ${expected}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/freestanding
                     COMMAND roam-freestanding-expected ${expected}
                     DEPENDS roam-freestanding-expected
                     COMMENT "hosted values for the freestanding check" VERBATIM)
  add_executable(roam-freestanding-check freestanding_check.cpp ${expected})
  target_include_directories(roam-freestanding-check PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/freestanding)
  target_link_libraries(roam-freestanding-check PRIVATE roam::core roam_example_scenes roam_warnings)
  target_compile_options(roam-freestanding-check PRIVATE -fno-exceptions -fno-rtti)
  target_compile_definitions(roam-freestanding-check PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO)
  add_test(NAME freestanding_build COMMAND roam-freestanding-check)

  # Fixed point without an FPU: a whole Q16.16 evaluation compiled with GCC's -mgeneral-regs-only,
  # which rejects every floating-point instruction (x86 stand-in for a Cortex-M3 build), at -Os,
  # where the fewest constant literals are folded.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mgeneral-regs-only ROAM_HAVE_GENERAL_REGS_ONLY)
  if(ROAM_HAVE_GENERAL_REGS_ONLY AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_executable(roam-fixed-integer-only fixed_point_integer_only.cpp)
    target_link_libraries(roam-fixed-integer-only PRIVATE roam::core roam_warnings)
    target_compile_options(roam-fixed-integer-only PRIVATE -mgeneral-regs-only -Os)
    add_test(NAME fixed_point_integer_only COMMAND roam-fixed-integer-only)
  endif()
endif()
