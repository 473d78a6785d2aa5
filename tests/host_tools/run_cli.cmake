# Runs one `roam` command and checks what it did; any mismatch is a FATAL_ERROR, which makes
# cmake -P exit non-zero and the ctest entry fail.
#   ROAM               the roam executable
#   ARGS               its arguments, separated by "|"
#   EXIT_CODE          the expected exit code
#   STDERR             (optional) a regular expression stderr must match
#   STDOUT             (optional) a regular expression stdout must match
#   OUTPUT             (optional) the file the command writes (deleted before the run)
#   OUTPUT_KIND        csv (default): OUTPUT_FIRST_LINE and OUTPUT_LINES are checked;
#                      png: non-empty with the PNG signature; absent: must not exist afterwards;
#                      file: exists and is not empty (e.g. a model file)
#   DIFFERS_FROM       (optional) a file OUTPUT must differ from (e.g. the same command's output
#                      without an obstacle)
#   MEMORY_LIMIT_MB    (optional) the address space roam may use (ulimit -v), for the tests
#                      that an input is read in bounded memory (not under ASan, which reserves
#                      terabytes of shadow memory)
#   WRAPPER            (optional) a program and its arguments, separated by "|", that runs
#                      roam (e.g. deny_sigaction, which makes installing a signal handler fail)
string(REPLACE "|" ";" args "${ARGS}")
if(OUTPUT)
  file(REMOVE "${OUTPUT}")  # a file left by an earlier run must not pass the test
endif()

set(limit "")
if(MEMORY_LIMIT_MB)
  math(EXPR limit_kb "${MEMORY_LIMIT_MB} * 1024")
  set(limit sh -c "ulimit -v ${limit_kb} && exec \"$0\" \"$@\"")
endif()
string(REPLACE "|" ";" wrapper "${WRAPPER}")
execute_process(COMMAND ${limit} ${wrapper} "${ROAM}" ${args}
                RESULT_VARIABLE exit_code
                OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message(STATUS "roam ${args}\n  exit code ${exit_code}\n  stderr: ${err}")

if(NOT "${exit_code}" STREQUAL "${EXIT_CODE}")
  message(FATAL_ERROR "exit code ${exit_code}, expected ${EXIT_CODE}")
endif()
if(STDERR AND NOT err MATCHES "${STDERR}")
  message(FATAL_ERROR "stderr does not match: ${STDERR}")
endif()
if(STDOUT AND NOT out MATCHES "${STDOUT}")
  message(FATAL_ERROR "stdout does not match: ${STDOUT}\n  stdout: ${out}")
endif()

if(OUTPUT)
  if(OUTPUT_KIND STREQUAL "absent")
    if(EXISTS "${OUTPUT}")
      message(FATAL_ERROR "${OUTPUT} was written although the command failed")
    endif()
  elseif(NOT EXISTS "${OUTPUT}")
    message(FATAL_ERROR "${OUTPUT} was not written")
  elseif(OUTPUT_KIND STREQUAL "file")
    file(SIZE "${OUTPUT}" size)
    if(size EQUAL 0)
      message(FATAL_ERROR "${OUTPUT} is empty")
    endif()
  elseif(OUTPUT_KIND STREQUAL "png")
    file(SIZE "${OUTPUT}" size)
    file(READ "${OUTPUT}" signature LIMIT 8 HEX)
    if(size LESS 100 OR NOT signature STREQUAL "89504e470d0a1a0a")
      message(FATAL_ERROR "${OUTPUT} is not a PNG (size ${size}, first bytes ${signature})")
    endif()
  else()
    file(STRINGS "${OUTPUT}" lines)
    list(LENGTH lines line_count)
    list(GET lines 0 first_line)
    if(NOT first_line STREQUAL "${OUTPUT_FIRST_LINE}")
      message(FATAL_ERROR "first line \"${first_line}\", expected \"${OUTPUT_FIRST_LINE}\"")
    endif()
    if(NOT line_count EQUAL OUTPUT_LINES)
      message(FATAL_ERROR "${line_count} lines, expected ${OUTPUT_LINES}")
    endif()
  endif()
endif()

if(DIFFERS_FROM)
  if(NOT EXISTS "${DIFFERS_FROM}")
    message(FATAL_ERROR "${DIFFERS_FROM} (to compare with) does not exist")
  endif()
  file(READ "${OUTPUT}" produced)
  file(READ "${DIFFERS_FROM}" baseline)
  if(produced STREQUAL baseline)
    message(FATAL_ERROR "${OUTPUT} is the same as ${DIFFERS_FROM}")
  endif()
endif()
