# HIL cases of the CiA 402 path (label hil): `roam drive-sim --protocol cia402` and `roam stream
# --protocol cia402` on a real (virtual) CAN bus, with roam_add_hil_case() of cases.cmake.
# link_down and tx_refusal run case_link_down.sh and case_tx_refusal.sh with PROTOCOL=cia402.
# Included at the end of tests/hil/CMakeLists.txt, after cases.cmake.
foreach(hil_case closed_loop obstacle heartbeat_loss reboot sdo_abort sigkill drive_fault bus_noise stop_signals
                 link_down tx_refusal)
  roam_add_hil_case(cia402_${hil_case})
endforeach()
# The arm and teaching cases of cases.cmake (ROAM_HIL_ARM_CASES_CIA402, per tier), on CiA 402 drives.
foreach(hil_case IN LISTS ROAM_HIL_ARM_CASES_CIA402)
  roam_add_hil_case(cia402_${hil_case})
endforeach()
