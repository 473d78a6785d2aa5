# HIL cases of the SocketCAN port (label hil): `roam drive-sim` and `roam stream` on a real
# (virtual) CAN bus through scripts/vcan-run.sh — natively where the kernel has vcan, else in
# the VM. Each case keeps a `candump -L` log and its outputs in build/hil-artifacts/<case>.*.
# Included at the end of tests/hil/CMakeLists.txt, before cases_cia402.cmake.
add_executable(roam-hil-min-gamma ${CMAKE_CURRENT_LIST_DIR}/case_min_gamma.cpp)
target_link_libraries(roam-hil-min-gamma PRIVATE roam::schema roam_warnings)
# Arms: the log checker (FK and link geometry of a `roam stream --robot` log, independent of
# the streamer) and the demonstrations the teach-and-repeat cases play.
add_executable(roam-hil-check-arm ${CMAKE_CURRENT_LIST_DIR}/check_arm_log.cpp)
target_link_libraries(roam-hil-check-arm PRIVATE roam::schema roam_warnings)
add_executable(roam-make-arm-demos ${CMAKE_CURRENT_LIST_DIR}/make_arm_demos.cpp)
target_link_libraries(roam-make-arm-demos PRIVATE roam::demonstrations roam::schema roam_warnings)

set(roam_hil_artifacts ${PROJECT_BINARY_DIR}/hil-artifacts)

# roam_add_hil_case(<name>): the test hil_<name>, running tests/hil/case_<name>.sh in
# scripts/vcan-run.sh. After every non-HIL test, beside at most one other HIL test (the end of
# tests/hil/CMakeLists.txt orders every HIL test so): the cases measure timing (heartbeat loss
# within 300 ms, the watchdogs, stops within the setpoint timeout).
function(roam_add_hil_case name)
  add_test(NAME hil_${name}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh --timeout-s 120 --
                   ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/case_${name}.sh $<TARGET_FILE_DIR:roam>
                   ${roam_hil_artifacts} ${PROJECT_SOURCE_DIR})
  set_tests_properties(hil_${name} PROPERTIES LABELS hil TIMEOUT 300
                       ENVIRONMENT "${ROAM_HIL_CASE_ENV}")
endfunction()

# ODrive CAN Simple. link_down: the interface going down mid-stream (bus-off, exit 3 within
# the setpoint timeout); tx_refusal: every send refused for 1 s (tx-failure; the send buffer's
# size).
foreach(hil_case closed_loop obstacle heartbeat_loss sigkill_watchdog bus_noise odrive_no_watchdog
                 odrive_watchdog_proof stop_signals link_down tx_refusal)
  roam_add_hil_case(${hil_case})
endforeach()
# Arms (roam stream --robot): a planar arm around an obstacle, the link-collision stop, teach
# and repeat end to end. Kinesthetic teaching: roam drive-sim --play as the hand, roam record,
# roam learn --csv.
# The release tier runs them all on both protocols. The sanitize tier (2-4 times slower) runs
# each new code path once, to keep the whole suite within its time: the arm stream (link check,
# link-collision latch) and the whole teaching loop (play, record, learn, stream) on ODrive —
# the stream and the recorder's splitter are protocol-neutral, and the protocols' own sanitized
# paths run in the cases above — plus both recorders' readers under their faults.
if(ROAM_SANITIZE)
  set(ROAM_HIL_ARM_CASES arm_link_collision teach_repeat record_faults)
  set(ROAM_HIL_ARM_CASES_CIA402 record_faults)
else()
  set(ROAM_HIL_ARM_CASES arm_scene arm_ur5_scene arm_link_collision teach_repeat teach_repeat_ur5 record record_robot
                         record_faults)
  set(ROAM_HIL_ARM_CASES_CIA402 ${ROAM_HIL_ARM_CASES})
endif()
foreach(hil_case IN LISTS ROAM_HIL_ARM_CASES)
  roam_add_hil_case(${hil_case})
endforeach()
