# The CAN port: frames, transports, the ODrive CAN Simple and CANopen/CiA 402 codecs, the
# protocol-neutral drive interface and its adapters, the velocity streamer; the simulated
# drives beside it. Installed and exported with find_package(roam):
#
#  roam::port        the portable part, header-only (include/roam/port/*.hpp): no OS headers,
#                    no heap, no exceptions — what a firmware includes
#  roam::port_linux  + the Linux pieces (include/roam/port/linux/, src/linux/): SocketCAN,
#                    CLOCK_MONOTONIC, SCHED_FIFO/mlockall, SIGINT/SIGTERM
#  roam::port_sim    the simulated ODrive axes and CiA 402 drives (sim/include/roam/port/sim/):
#                    the drive side of tests, `roam drive-sim` and loopback demos, header-only
add_library(roam_port INTERFACE)
add_library(roam::port ALIAS roam_port)
set_target_properties(roam_port PROPERTIES EXPORT_NAME port)
target_include_directories(roam_port INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(roam_port INTERFACE cxx_std_17)

add_library(roam_port_sim INTERFACE)
add_library(roam::port_sim ALIAS roam_port_sim)
set_target_properties(roam_port_sim PROPERTIES EXPORT_NAME port_sim)
target_include_directories(roam_port_sim INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sim/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(roam_port_sim INTERFACE roam_port)

install(TARGETS roam_port roam_port_sim EXPORT roamTargets)
install(DIRECTORY include/roam sim/include/roam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(roam_port_linux STATIC
    src/linux/socketcan_transport.cpp
    src/linux/monotonic_clock.cpp
    src/linux/realtime.cpp
    src/linux/stop_signals.cpp)
  add_library(roam::port_linux ALIAS roam_port_linux)
  set_target_properties(roam_port_linux PROPERTIES EXPORT_NAME port_linux POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(roam_port_linux PUBLIC roam_port PRIVATE $<BUILD_INTERFACE:roam_warnings>)
  install(TARGETS roam_port_linux EXPORT roamTargets)
endif()
