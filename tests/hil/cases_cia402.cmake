# HIL cases of the CiA 402 path (label hil): `roam drive-sim --protocol cia402` and `roam stream
# --protocol cia402` on a real (virtual) CAN bus, with roam_add_hil_case() of cases.cmake.
# link_down and tx_refusal run case_link_down.sh and case_tx_refusal.sh with PROTOCOL=cia402.
# Included at the end of tests/hil/CMakeLists.txt, after cases.cmake.
foreach(hil_case closed_loop obstacle heartbeat_loss reboot sdo_abort sigkill drive_fault bus_noise stop_signals
                 link_down tx_refusal arm_scene arm_ur5_scene arm_link_collision teach_repeat teach_repeat_ur5)
  roam_add_hil_case(cia402_${hil_case})
endforeach()
# Kinesthetic teaching: roam drive-sim --play as the hand, roam record, roam learn --csv.
foreach(hil_case record record_robot record_faults)
  roam_add_hil_case(cia402_${hil_case})
endforeach()
