# roam::port — the CAN port: frames, transports, the ODrive CAN Simple codec, the simulated
# drive, the protocol-neutral drive interface and the velocity streamer.
#
#  roam::port_headers  the portable part, header-only (include/roam/port/*.hpp): no OS
#                      headers, no heap, no exceptions — usable on a microcontroller
#  roam::port          + the Linux pieces (include/roam/port/linux/, src/linux/): SocketCAN,
#                      CLOCK_MONOTONIC, SCHED_FIFO/mlockall, SIGINT/SIGTERM
add_library(roam_port_headers INTERFACE)
add_library(roam::port_headers ALIAS roam_port_headers)
target_include_directories(roam_port_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(roam_port_headers INTERFACE cxx_std_17)

if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(roam_port STATIC
    src/linux/socketcan_transport.cpp
    src/linux/monotonic_clock.cpp
    src/linux/realtime.cpp
    src/linux/stop_signals.cpp)
  add_library(roam::port ALIAS roam_port)
  target_link_libraries(roam_port PUBLIC roam_port_headers PRIVATE roam_warnings)
endif()
