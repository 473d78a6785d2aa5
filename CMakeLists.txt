cmake_minimum_required(VERSION 3.25)
project(roam VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Learned, obstacle-avoiding motion by local rotation of dynamical systems, for microcontrollers")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every program of the project lands in build/bin, whatever the generator.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(ROAM_BUILD_TOOLS "Build the host tools (the roam command)" ${PROJECT_IS_TOP_LEVEL})
option(ROAM_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(ROAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(ROAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROAM_BUILD_PORT "Build the CAN port (roam::port, roam::port_linux, roam::port_sim) and its commands" ${PROJECT_IS_TOP_LEVEL})
option(ROAM_FUZZ "Build the libFuzzer targets (needs clang): cmake --preset fuzz" OFF)
include(cmake/RoamPython.cmake)  # ROAM_PYTHON: the Python module, where Python and pybind11 are

# Warnings are part of the contract: the core must compile clean with these on every target.
add_library(roam_warnings INTERFACE)
target_compile_options(roam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow
                       $<$<BOOL:${ROAM_WERROR}>:-Werror>)

if(ROAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Before core: its install interface uses CMAKE_INSTALL_INCLUDEDIR.
include(GNUInstallDirs)
add_subdirectory(core)

# The example scenes of examples/scenes/ built in code, shared by tests and benchmarks.
add_library(roam_example_scenes INTERFACE)
target_include_directories(roam_example_scenes INTERFACE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(roam_example_scenes INTERFACE roam::core)

include(cmake/RoamModel.cmake)
include(cmake/RoamLasaModels.cmake)  # roam_lasa_model(): LASA models learned at build time
include(cmake/RoamDsOptData.cmake)  # the ds-opt robot demonstrations, read from a path
if(ROAM_BUILD_PORT)
  add_subdirectory(port)
endif()
if(ROAM_BUILD_TOOLS)
  add_subdirectory(host_tools)
  add_subdirectory(codegen)
  if(ROAM_PYTHON)
    add_subdirectory(host_tools/python)  # after codegen: it links every host library
  endif()
endif()

if(ROAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ROAM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- install and export: find_package(roam) gives roam::core and (port/) roam::port, -------
# ---- roam::port_linux, roam::port_sim ------------------------------------------------------
include(CMakePackageConfigHelpers)
if(ROAM_BUILD_TOOLS)
  # The exporter comes along so that roam_add_model works from an installed roam.
  install(TARGETS roam_core roam roam-export EXPORT roamTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  install(TARGETS roam_core EXPORT roamTargets)
endif()
install(DIRECTORY core/include/roam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT roamTargets NAMESPACE roam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/roam)
configure_package_config_file(cmake/roamConfig.cmake.in ${PROJECT_BINARY_DIR}/roamConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/roam)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/roamConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/roamConfig.cmake ${PROJECT_BINARY_DIR}/roamConfigVersion.cmake
              cmake/RoamModel.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/roam)
