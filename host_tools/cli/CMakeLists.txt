# The `roam` command: one file per subcommand (cmd_<name>.cpp); commands.hpp lists them for
# main.cpp. Each command calls the stage libraries; `roam export` is roam_codegen's.
find_package(CLI11 REQUIRED)
add_executable(roam
  src/main.cpp
  src/cli_options.cpp
  src/bench_support.cpp
  src/cmd_export.cpp
  src/cmd_field.cpp
  src/cmd_lasa_bench.cpp
  src/cmd_learn.cpp
  src/cmd_learn_bench.cpp
  src/cmd_plot.cpp
  src/cmd_robot.cpp
  src/cmd_rollout.cpp
  src/cmd_synth.cpp)
target_link_libraries(roam PRIVATE roam::schema roam::demonstrations roam::learning roam::plot
                                   roam_codegen CLI11::CLI11 roam_warnings)
target_compile_definitions(roam PRIVATE ROAM_VERSION="${PROJECT_VERSION}")
# The CAN commands (drive-sim, stream, record) come with the port (ROAM_BUILD_PORT, Linux).
if(TARGET roam_port_linux)
  target_sources(roam PRIVATE src/cmd_drive_sim.cpp src/cmd_record.cpp src/cmd_stream.cpp)
  target_link_libraries(roam PRIVATE roam::port_linux roam::port_sim)
  target_compile_definitions(roam PRIVATE ROAM_HAVE_PORT)
endif()
