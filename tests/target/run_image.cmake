# ctest -P script: runs one firmware image in qemu-system-arm with -icount shift=0 (instruction
# counts from SysTick), under a time-out, keeps its log, and has roam-target-check compare every
# printed velocity with the host's evaluation of the same tables and write the image's figures.
#   -DQEMU -DBOARD -DIMAGE_DIR -DIMAGE -DSCALAR -DMODEL -DCHECK -DSIZE_TOOL -DOUT_DIR
foreach(var QEMU BOARD IMAGE_DIR IMAGE SCALAR MODEL CHECK SIZE_TOOL OUT_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} not set")
  endif()
endforeach()
set(elf "${IMAGE_DIR}/roam-firmware.elf")
set(log "${OUT_DIR}/${IMAGE}.log")
file(MAKE_DIRECTORY "${OUT_DIR}")
execute_process(COMMAND ${QEMU} -M ${BOARD} -nographic -monitor none -serial none -icount shift=0
                        -chardev file,id=semi,path=${log} -semihosting-config enable=on,target=native,chardev=semi
                        -kernel ${elf}
                TIMEOUT 300 RESULT_VARIABLE rc)
if(NOT rc STREQUAL "0")
  file(READ "${log}" tail)
  string(LENGTH "${tail}" n)
  if(n GREATER 2000)
    math(EXPR from "${n} - 2000")
    string(SUBSTRING "${tail}" ${from} 2000 tail)
  endif()
  message(FATAL_ERROR "${IMAGE}: QEMU exited with '${rc}' (a fault, a failed rollout or the time-out); log ${log}:\n${tail}")
endif()
# text, data, bss of the image (Berkeley format: the second line).
execute_process(COMMAND ${SIZE_TOOL} "${elf}" OUTPUT_VARIABLE size_out RESULT_VARIABLE rc)
string(REGEX MATCH "\n[ \t]*([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" _ "${size_out}")
if(rc OR NOT CMAKE_MATCH_3)
  message(FATAL_ERROR "${SIZE_TOOL} ${elf} failed: ${size_out}")
endif()
execute_process(COMMAND ${CHECK} --log ${log} --scalar ${SCALAR} --image ${IMAGE} --model ${MODEL}
                        --size ${CMAKE_MATCH_1},${CMAKE_MATCH_2},${CMAKE_MATCH_3} --json ${OUT_DIR}/${IMAGE}.json
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${IMAGE}: the target's output does not match the host's (roam-target-check: ${rc})")
endif()
