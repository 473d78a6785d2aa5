# Host tools: the `roam` command (scene files in, CSV / PNG out) and `roam_host`, the static
# library behind it, which the host-tool tests link too. Unlike the core, host code may
# allocate and throw: every user-facing error is a roam_host::InputError.
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # GLOBAL: the tests link it too
find_package(ZLIB REQUIRED)  # the LASA loader checks compressed elements itself before matio reads them

# Debian's libopencv-core-dev and libsvm-dev ship no CMake package files: find them directly.
find_path(OPENCV_CORE_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
add_library(roam_opencv_core INTERFACE)
target_include_directories(roam_opencv_core SYSTEM INTERFACE ${OPENCV_CORE_INCLUDE_DIR})
target_link_libraries(roam_opencv_core INTERFACE ${OPENCV_CORE_LIBRARY})
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(roam_libsvm INTERFACE)
target_include_directories(roam_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(roam_libsvm INTERFACE ${LIBSVM_LIBRARY})

add_library(roam_host STATIC
  src/atomic_file.cpp
  src/csv_io.cpp
  src/demonstrations.cpp
  src/json_input.cpp
  src/learner.cpp
  src/metrics.cpp
  src/model_io.cpp
  src/plot.cpp
  src/scene_io.cpp)
target_include_directories(roam_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(roam_host PUBLIC roam::core
                                PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::MATIO ZLIB::ZLIB
                                        roam_opencv_core roam_libsvm roam_warnings)
target_compile_features(roam_host PUBLIC cxx_std_17)

# One file per subcommand (cmd_<name>.cpp); commands.hpp lists them for main.cpp.
add_executable(roam
  src/main.cpp
  src/cli_options.cpp
  src/cmd_export.cpp
  src/cmd_field.cpp
  src/cmd_lasa_bench.cpp
  src/cmd_learn.cpp
  src/cmd_plot.cpp
  src/cmd_rollout.cpp)
target_link_libraries(roam PRIVATE roam_host roam_codegen CLI11::CLI11 roam_warnings)
target_compile_definitions(roam PRIVATE ROAM_VERSION="${PROJECT_VERSION}")
# The CAN commands (drive-sim, stream) come with the port (ROAM_BUILD_PORT, Linux).
if(TARGET roam_port_linux)
  target_sources(roam PRIVATE src/cmd_drive_sim.cpp src/cmd_stream.cpp)
  target_link_libraries(roam PRIVATE roam::port_linux roam::port_sim)
  target_compile_definitions(roam PRIVATE ROAM_HAVE_PORT)
endif()
