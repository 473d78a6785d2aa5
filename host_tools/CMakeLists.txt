# Host tools: the `roam` command (scene files in, CSV / PNG out) and `roam_host`, the static
# library behind it, which the host-tool tests link too. Unlike the core, host code may
# allocate and throw: every user-facing error is a roam_host::InputError.
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(roam_host STATIC
  src/atomic_file.cpp
  src/csv_io.cpp
  src/json_input.cpp
  src/plot.cpp
  src/scene_io.cpp)
target_include_directories(roam_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(roam_host PUBLIC roam::core
                                PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO roam_warnings)
target_compile_features(roam_host PUBLIC cxx_std_17)

# One file per subcommand (cmd_<name>.cpp); commands.hpp lists them for main.cpp.
add_executable(roam
  src/main.cpp
  src/cli_options.cpp
  src/cmd_field.cpp
  src/cmd_plot.cpp)
target_link_libraries(roam PRIVATE roam_host CLI11::CLI11 roam_warnings)
target_compile_definitions(roam PRIVATE ROAM_VERSION="${PROJECT_VERSION}")
