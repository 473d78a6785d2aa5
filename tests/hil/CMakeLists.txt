# Hardware-in-loop tests (label hil): real SocketCAN on vcan interfaces, through
# scripts/vcan-run.sh — natively where the running kernel has vcan, otherwise in a small qemu VM
# booting Debian's kernel (which has it). Nothing is skipped: where the harness cannot run, the
# test fails with exit status 125 and says why (scripts/deps.sh hil installs what it needs).
#
# ROAM_HIL_MODE picks the harness mode for every test that does not force one: auto (native if
# possible, else the VM), vm or native.
set(ROAM_HIL_MODE "auto" CACHE STRING "How HIL tests reach vcan: auto, vm or native")
set_property(CACHE ROAM_HIL_MODE PROPERTY STRINGS auto vm native)
if(NOT ROAM_HIL_MODE MATCHES "^(auto|vm|native)$")
  message(FATAL_ERROR "ROAM_HIL_MODE must be auto, vm or native (got '${ROAM_HIL_MODE}')")
endif()

set(ROAM_VCAN_RUN ${PROJECT_SOURCE_DIR}/scripts/vcan-run.sh)
# Seconds a VM may need beyond the command's own limit: boot (3 s on a quiet machine, much more
# on a loaded one), the first run's kernel download and initramfs build, the reset.
set(ROAM_HIL_VM_ALLOWANCE 150)

# roam_add_hil_test(NAME <name> COMMAND <program> [<arg>...]
#                   [IFACES <if>...]          CAN interfaces to create (default vcan0)
#                   [VM | NATIVE]             force a mode (default: ROAM_HIL_MODE)
#                   [TIMEOUT <seconds>]       the command's limit, default 60; exceeding it fails
#                                             the test with 124 (ctest's own TIMEOUT is this plus
#                                             ROAM_HIL_VM_ALLOWANCE)
#                   [WORKING_DIRECTORY <dir>] default: this directory's build directory
#                   [ENVIRONMENT <VAR=value>...] set for the command, in the VM too (the names
#                                             go into ROAM_VM_PASSENV)
#                   [LABELS <label>...]       in addition to hil
#                   [PROPERTIES <prop> <value>...] more test properties
# Registers a ctest test that runs the command as root with the interfaces up, through
# vcan-run.sh; the test passes when the command exits 0 (it runs after every non-HIL test: see
# the end of this file). Programs built by the project are given as $<TARGET_FILE:tgt>; in the
# VM they run from the build tree (the host's file system is visible at the same paths), so
# dynamically linked ones work as they are.
function(roam_add_hil_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "VM;NATIVE" "NAME;TIMEOUT;WORKING_DIRECTORY"
                        "COMMAND;IFACES;ENVIRONMENT;LABELS;PROPERTIES")
  if(NOT arg_NAME OR NOT arg_COMMAND)
    message(FATAL_ERROR "roam_add_hil_test: NAME and COMMAND are required")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "roam_add_hil_test(${arg_NAME}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 60)
  endif()
  if(NOT arg_WORKING_DIRECTORY)
    set(arg_WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()

  set(harness_args)
  foreach(ifc IN LISTS arg_IFACES)
    list(APPEND harness_args --iface ${ifc})
  endforeach()
  if(arg_VM AND arg_NATIVE)
    message(FATAL_ERROR "roam_add_hil_test(${arg_NAME}): VM or NATIVE, not both")
  elseif(arg_VM)
    list(APPEND harness_args --vm)
  elseif(arg_NATIVE)
    list(APPEND harness_args --native)
  elseif(NOT ROAM_HIL_MODE STREQUAL "auto")
    list(APPEND harness_args --${ROAM_HIL_MODE})
  endif()

  add_test(NAME ${arg_NAME}
           COMMAND ${ROAM_VCAN_RUN} ${harness_args} --timeout-s ${arg_TIMEOUT} -- ${arg_COMMAND}
           WORKING_DIRECTORY ${arg_WORKING_DIRECTORY})
  math(EXPR ctest_timeout "${arg_TIMEOUT} + ${ROAM_HIL_VM_ALLOWANCE}")
  set_tests_properties(${arg_NAME} PROPERTIES LABELS "hil;${arg_LABELS}" TIMEOUT ${ctest_timeout})
  if(arg_ENVIRONMENT)
    # The VM passes on only some variables (see vcan-run.sh): name these.
    set(names)
    foreach(assignment IN LISTS arg_ENVIRONMENT)
      string(REGEX MATCH "^[A-Za-z_][A-Za-z0-9_]*" name "${assignment}")
      list(APPEND names ${name})
    endforeach()
    list(JOIN names " " names)
    set_tests_properties(${arg_NAME} PROPERTIES ENVIRONMENT "${arg_ENVIRONMENT};ROAM_VM_PASSENV=${names}")
  endif()
  if(arg_PROPERTIES)
    set_tests_properties(${arg_NAME} PROPERTIES ${arg_PROPERTIES})
  endif()
endfunction()

# ---- the harness itself (release tier: the sanitize tier reruns only what it builds) ---------
if(NOT ROAM_SANITIZE)
  # Real SocketCAN in the VM: vcan0 is a vcan, candump -L logs exactly what cansend sent. Forced
  # into the VM so that the VM path stays tested on hosts that have vcan.
  roam_add_hil_test(NAME hil_vcan_smoke VM TIMEOUT 60
                    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_vcan.sh vcan0)

  # The harness's contract, run as a CMake script around vcan-run.sh --vm: the command's exit
  # status (3), its stdout and stderr apart, the working directory, ROAM_* variables passed in,
  # files written in the VM present on the host, two interfaces, 124 for a command over its
  # limit (also one that ignores SIGTERM), 125 for bad usage.
  add_test(NAME hil_vcan_exit_status
           COMMAND ${CMAKE_COMMAND} -DVCAN_RUN=${ROAM_VCAN_RUN} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/exit_status
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_exit_status.cmake)
  set_tests_properties(hil_vcan_exit_status PROPERTIES LABELS hil TIMEOUT 600)

  # The native mode, where the only kernel with vcan is the VM's: the harness run inside the VM
  # with --native (network and PID namespaces with their own vcan0) runs the smoke test. The
  # ENVIRONMENT proves that roam_add_hil_test gets it into the VM (smoke_vcan.sh checks it).
  roam_add_hil_test(NAME hil_vcan_native_in_vm VM TIMEOUT 120 ENVIRONMENT HIL_SMOKE_ENV=arrived
                    COMMAND ${ROAM_VCAN_RUN} --native --iface vcan0 --timeout-s 60 --
                            ${CMAKE_CURRENT_SOURCE_DIR}/smoke_vcan.sh vcan0 HIL_SMOKE_ENV=arrived)
endif()

# The port's cases: ODrive CAN Simple and CiA 402 drives simulated by `roam drive-sim`, streamed
# to by `roam stream`, on the vcan bus. In the sanitize tier they run the sanitized roam, and
# ROAM_HIL_SANITIZED gives it the room case_lib.sh describes (vcan-run.sh passes ROAM_* on).
if(ROAM_SANITIZE)
  set(ROAM_HIL_CASE_ENV "ROAM_HIL_SANITIZED=1")
else()
  set(ROAM_HIL_CASE_ENV "ROAM_HIL_SANITIZED=0")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/cases.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/cases_cia402.cmake)

# The soak (tests/hil/soak_run.sh; scripts/soak.sh runs it for minutes, on demand) for 20 s per
# protocol, so that it keeps working: the streamer runs the whole time under a cangen flood
# without a fault, a drop, or growing memory.
foreach(protocol odrive cia402)
  add_test(NAME hil_soak_${protocol}
           COMMAND ${ROAM_VCAN_RUN} --timeout-s 120 --
                   ${CMAKE_CURRENT_SOURCE_DIR}/soak_run.sh $<TARGET_FILE_DIR:roam>
                   ${PROJECT_BINARY_DIR}/hil-artifacts ${PROJECT_SOURCE_DIR} ${protocol} 20)
  set_tests_properties(hil_soak_${protocol} PROPERTIES LABELS hil TIMEOUT 300
                       ENVIRONMENT "${ROAM_HIL_CASE_ENV}")
endforeach()

# Every test here runs after every other test of the run (this directory comes last in
# tests/CMakeLists.txt). ctest runs two tests at a time (the presets' jobs): two of these side
# by side are two VMs of about a core each on the two cores, which the cases' timing allows
# for; a VM beside a build (the install test, the target images, the LASA models) would get
# less than a core, and a VM emulates its CPU: it stalls, drives, bus and streamer alike.
# DEPENDS only orders: a failed test does not hold these back, and a run that selects only some
# (ctest -L hil) ignores the rest.
function(roam_collect_tests dir out)
  get_property(found DIRECTORY ${dir} PROPERTY TESTS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    if(NOT sub STREQUAL CMAKE_CURRENT_SOURCE_DIR)
      roam_collect_tests(${sub} sub_found)
      list(APPEND found ${sub_found})
    endif()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
roam_collect_tests(${PROJECT_SOURCE_DIR}/tests roam_other_tests)
get_property(roam_hil_tests DIRECTORY PROPERTY TESTS)
if(roam_other_tests)
  set_tests_properties(${roam_hil_tests} PROPERTIES DEPENDS "${roam_other_tests}")
endif()
