# HIL cases of the CiA 402 path (label hil): `roam drive-sim --protocol cia402` and `roam stream
# --protocol cia402` on a real (virtual) CAN bus through scripts/vcan-run.sh — natively where
# the kernel has vcan, else in the VM. Each case keeps a `candump -L` log and its outputs in
# build/hil-artifacts/<case>.*. Included at the end of tests/hil/CMakeLists.txt.
set(roam_hil_artifacts ${PROJECT_BINARY_DIR}/hil-artifacts)
foreach(hil_case closed_loop obstacle heartbeat_loss reboot sdo_abort sigkill drive_fault bus_noise stop_signals)
  add_test(NAME hil_cia402_${hil_case}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh --timeout-s 120 --
                   ${CMAKE_CURRENT_LIST_DIR}/case_cia402_${hil_case}.sh $<TARGET_FILE_DIR:roam>
                   ${roam_hil_artifacts} ${PROJECT_SOURCE_DIR})
  # Serial: the cases measure timing (heartbeat loss within 300 ms, the consumer) on 2 cores.
  set_tests_properties(hil_cia402_${hil_case} PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 300
                       ENVIRONMENT "${ROAM_HIL_CASE_ENV}")
endforeach()

# The interface going down mid-stream (bus-off, exit 3 within the setpoint timeout), and every
# send refused for 1 s (tx-failure; the send buffer's size): case_link_down.sh, case_tx_refusal.sh.
foreach(hil_case link_down tx_refusal)
  add_test(NAME hil_cia402_${hil_case}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh --timeout-s 120 --
                   ${CMAKE_CURRENT_LIST_DIR}/case_cia402_${hil_case}.sh $<TARGET_FILE_DIR:roam>
                   ${roam_hil_artifacts} ${PROJECT_SOURCE_DIR})
  set_tests_properties(hil_cia402_${hil_case} PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 300
                       ENVIRONMENT "${ROAM_HIL_CASE_ENV}")
endforeach()
