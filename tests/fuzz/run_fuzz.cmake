# One fuzz regression run (ctest entry fuzz_<name>): every input of the committed corpus, then
# mutations up to RUNS executions from a fixed seed. New inputs land in SCRATCH, emptied first
# so that every run starts from the same state; the committed corpus is never written.
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH} ${ARTIFACTS})
set(args -seed=1 -runs=${RUNS} -timeout=30 -print_final_stats=1 -artifact_prefix=${ARTIFACTS}/)
if(DICT)
  list(APPEND args -dict=${DICT})
endif()
# Without address-space randomization where setarch can turn it off: libFuzzer hashes code
# addresses into its comparison tables, so ASLR is one more way for two runs to differ.
set(launcher "")
find_program(SETARCH setarch)
if(SETARCH)
  execute_process(COMMAND uname -m OUTPUT_VARIABLE machine OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${SETARCH} ${machine} -R true RESULT_VARIABLE setarch_rc)
  if(setarch_rc EQUAL 0)
    set(launcher ${SETARCH} ${machine} -R)
  endif()
endif()
execute_process(COMMAND ${launcher} ${FUZZER} ${args} ${SCRATCH} ${CORPUS} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (exit ${rc}); the failing input is in ${ARTIFACTS}/")
endif()
