# hil_vcan_exit_status: checks the contract of scripts/vcan-run.sh in its VM mode.
#   cmake -DVCAN_RUN=<scripts/vcan-run.sh> -DWORK_DIR=<scratch dir> -P smoke_exit_status.cmake
# - the command's exit status comes back (3); stdout and stderr arrive apart and nothing else
#   is on them (no kernel or boot noise; the harness's own "roam: vcan-run:" notes aside)
# - the command runs in the caller's directory, with ROAM_* variables and arguments passed
#   intact (spaces, quotes, $, newline), with the --iface interfaces, and what it writes in
#   that directory is on the host afterwards
# - the VM's clock keeps the host's pace (touch on a share sets the host's time: 2 s of sleep
#   in the VM are 2 s on the host), or its timeouts would be wrong
# - 124 for a command over --timeout-s, also for one that ignores SIGTERM (killed 10 s later)
# - 125 for bad usage, before any VM starts
foreach(var VCAN_RUN WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "smoke_exit_status.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# SEND_ERROR: every check runs, the script fails at the end if one did.
function(expect_equal what actual expected)
  if(NOT actual STREQUAL expected)
    message(SEND_ERROR "FAIL: ${what}: got\n[${actual}]\nexpected\n[${expected}]")
  endif()
endfunction()

function(expect_below what seconds limit)
  if(NOT seconds LESS limit)
    message(SEND_ERROR "FAIL: ${what} took ${seconds} s (limit ${limit} s)")
  endif()
endfunction()

# Runs the harness in WORK_DIR; sets rc, out, err (stderr without the harness's own notes) and
# seconds. The arguments are a CMake list: none may contain ';'.
function(run_harness)
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${VCAN_RUN} ${ARGN} WORKING_DIRECTORY ${WORK_DIR}
                  RESULT_VARIABLE result OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  string(TIMESTAMP t1 "%s")
  math(EXPR elapsed "${t1} - ${t0}")
  string(REGEX REPLACE "(^|\n)roam: vcan-run:[^\n]*" "" filtered "${stderr}")
  string(REGEX REPLACE "^\n+" "" filtered "${filtered}")
  message(STATUS "vcan-run.sh ${ARGN}: exit ${result} after ${elapsed} s")
  if(stderr)
    message(STATUS "  stderr: ${stderr}")
  endif()
  set(rc ${result} PARENT_SCOPE)
  set(out "${stdout}" PARENT_SCOPE)
  set(err "${filtered}" PARENT_SCOPE)
  set(seconds ${elapsed} PARENT_SCOPE)
endfunction()

# 1. Status, streams, directory, environment, arguments, interfaces, files written.
set(probe "two words, 'single' \"double\" $HOME \\ back\nsecond line")
set(ENV{ROAM_HIL_PROBE} "${probe}")
set(arg "an argument with 'quotes' and $dollar")
set(script [=[
echo out-line
echo err-line >&2
{
  pwd
  printf '%s\n' "$ROAM_HIL_PROBE"
  printf '%s\n' "$1"
  ip -o link show type vcan | cut -d: -f2 | tr -d ' ' | sort | tr '\n' ' '
  echo
} > written.txt
touch clock0
sleep 2
touch clock1
exit 3
]=])
run_harness(--vm --iface vcan0 --iface vcan1 -- sh -c "${script}" sh "${arg}")
expect_equal("exit status" "${rc}" 3)
expect_equal("stdout" "${out}" "out-line\n")
expect_equal("stderr" "${err}" "err-line\n")
file(REAL_PATH ${WORK_DIR} real_work_dir)
set(written "(no written.txt on the host)")
if(EXISTS ${WORK_DIR}/written.txt)
  file(READ ${WORK_DIR}/written.txt written)
endif()
expect_equal("written.txt (directory, ROAM_HIL_PROBE, argument, interfaces)" "${written}"
             "${real_work_dir}\n${probe}\n${arg}\nvcan0 vcan1 \n")
unset(ENV{ROAM_HIL_PROBE})
file(TIMESTAMP ${WORK_DIR}/clock0 clock0 "%s")
file(TIMESTAMP ${WORK_DIR}/clock1 clock1 "%s")
if(clock0 AND clock1)
  math(EXPR slept "${clock1} - ${clock0}")
else()
  set(slept "(no clock0, clock1 on the host)")
endif()
if(NOT slept GREATER_EQUAL 2 OR slept GREATER 10)
  message(SEND_ERROR "FAIL: 'sleep 2' in the VM took ${slept} s on the host: the VM's clock is off")
endif()

# 2. Over the limit: 124, well before the command would have ended.
run_harness(--vm --timeout-s 2 -- sleep 100)
expect_equal("exit status over --timeout-s" "${rc}" 124)
expect_below("the timeout" ${seconds} 90)

# 3. Over the limit and deaf to SIGTERM (sleep inherits the ignored signal): KILL, still 124.
# (A newline, not ';', between the commands: ';' would split the CMake list.)
run_harness(--vm --timeout-s 2 -- sh -c "trap '' TERM\nsleep 100")
expect_equal("exit status over --timeout-s, SIGTERM ignored" "${rc}" 124)
expect_below("the timeout of a command ignoring SIGTERM" ${seconds} 90)

# 4. Bad usage: 125 at once.
foreach(usage "--timeout-s;soon;--;true" "--iface;bad name;--;true" "--vm" "--frobnicate;--;true")
  run_harness(${usage})
  expect_equal("exit status for bad usage (${usage})" "${rc}" 125)
  expect_below("bad usage (${usage})" ${seconds} 10)
endforeach()

message(STATUS "checked: exit status, streams, environment, arguments, files, timeouts, usage errors")
