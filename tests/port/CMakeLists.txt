# Port unit tests (label port): codec, loopback bus, limiter, cycle statistics, error-frame
# decoding, the ODrive adapter and the streamer against simulated axes — all on the in-process
# loopback bus with a manual clock: fast, deterministic, no sockets, no sleeping.
add_executable(roam-port-tests
  main.cpp
  test_odrive_codec.cpp
  test_loopback_and_stats.cpp
  test_velocity_limiter.cpp
  test_odrive_drive.cpp
  test_streamer.cpp
  test_canopen_codec.cpp
  test_cia402_drive.cpp
  test_failsafe.cpp
  test_fuzz_regressions.cpp
  test_stop_and_tx.cpp
  test_feedback_reader.cpp)
target_link_libraries(roam-port-tests PRIVATE roam::port_linux roam::port_sim roam::core doctest::doctest roam_warnings)
add_test(NAME port_unit COMMAND roam-port-tests)
set_tests_properties(port_unit PROPERTIES LABELS port)

# The portable headers as on a microcontroller: no exceptions, no RTTI, no OS library.
add_executable(roam-port-freestanding freestanding_check.cpp)
target_link_libraries(roam-port-freestanding PRIVATE roam::port roam::port_sim roam_warnings)
target_compile_options(roam-port-freestanding PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME port_freestanding COMMAND roam-port-freestanding)
set_tests_properties(port_freestanding PROPERTIES LABELS port)

# No heap after start-up: the streamer with either protocol, through arming, garbage, a
# latched fault and re-arm. It replaces malloc, as AddressSanitizer does: release tier only.
if(NOT ROAM_SANITIZE)
  add_executable(roam-port-no-heap test_no_heap.cpp)
  target_link_libraries(roam-port-no-heap PRIVATE roam::port_linux roam::port_sim roam::core roam_example_scenes doctest::doctest roam_warnings)
  add_test(NAME port_no_heap COMMAND roam-port-no-heap)
  set_tests_properties(port_no_heap PROPERTIES LABELS port)
endif()
