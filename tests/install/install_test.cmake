# ctest -P script: install roam from the build tree into a fresh prefix, then configure, build
# and run consumer projects that use find_package(roam) from that prefix only. WITH_PORT
# (true when the build has the Linux port): also examples/host_controller. CONSUMER_FLAGS: the
# consumers' compile and link flags (a sanitized roam's, so that they link its libraries).
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} not set")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
if(NOT EXISTS "${prefix}/include/roam/roam.hpp" OR NOT EXISTS "${prefix}/lib/cmake/roam/roamConfig.cmake")
  message(FATAL_ERROR "install tree incomplete")
endif()
# Configures, builds and runs one consumer project against the install; the program must exit
# 0 with output matching `expect`. CONFIGURE: extra configure arguments; RUN: the program's
# arguments.
function(consumer project expect)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "CONFIGURE;RUN")
  get_filename_component(name "${project}" NAME)
  set(dir "${WORK_DIR}/${name}")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/${project}" -B "${dir}"
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${arg_CONFIGURE}
                          "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}"
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "${project}: configure failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build "${dir}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "${project}: build failed: ${rc}")
  endif()
  execute_process(COMMAND "${dir}/${name}" ${arg_RUN} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(rc OR NOT out MATCHES "${expect}")
    message(FATAL_ERROR "${project}: run failed: exit ${rc}; output:\n${out}")
  endif()
  message(STATUS "${project}: ok\n${out}")
endfunction()

# A minimal consumer of roam::core, and examples/learned_model, which learns from its
# demonstrations and compiles the model in with roam_add_model at build time.
consumer(tests/install/consumer "")
consumer(examples/learned_model "")
# The port: examples/host_controller against roam::port, roam::port_linux and roam::port_sim
# of the install, run in its --loopback mode (simulated axes in-process: no CAN needed) on
# virtual time (deterministic: a loaded machine cannot stall it past its watchdogs) to the
# attractor.
if(WITH_PORT)
  if(NOT EXISTS "${prefix}/include/roam/port/drive.hpp" OR NOT EXISTS "${prefix}/include/roam/port/sim/odrive_sim.hpp")
    message(FATAL_ERROR "install tree incomplete: the port headers")
  endif()
  consumer(examples/host_controller "stopped: goal reached"
           CONFIGURE -DHOST_CONTROLLER_FIND_ROAM=ON RUN --loopback --virtual-time)
else()
  message(STATUS "no Linux port in this build: examples/host_controller not built")
endif()
message(STATUS "find_package(roam) from ${prefix}: ok")
