# ctest -P script: install roam from the build tree into a fresh prefix, then configure, build
# and run consumer projects that use find_package(roam) from that prefix only. WITH_PORT
# (true when the build has the Linux port): also examples/host_controller.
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
# Two consumers: a minimal one of roam::core, and examples/learned_model, which learns from
# its demonstrations and compiles the model in with roam_add_model at build time.
foreach(project IN ITEMS tests/install/consumer examples/learned_model)
  get_filename_component(name "${project}" NAME)
  set(dir "${WORK_DIR}/${name}")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/${project}" -B "${dir}"
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "${project}: configure failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build "${dir}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "${project}: build failed: ${rc}")
  endif()
  execute_process(COMMAND "${dir}/${name}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "${project}: run failed: ${rc}")
  endif()
endforeach()
# The port: examples/host_controller against roam::port, roam::port_linux and roam::port_sim
# of the install, run in its --loopback mode (simulated axes in-process: no CAN needed) to
# the attractor.
if(WITH_PORT)
  set(dir "${WORK_DIR}/host_controller")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/host_controller" -B "${dir}"
                          -DHOST_CONTROLLER_FIND_ROAM=ON -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "examples/host_controller: configure failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build "${dir}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "examples/host_controller: build failed: ${rc}")
  endif()
  execute_process(COMMAND "${dir}/host_controller" --loopback RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  message(STATUS "host_controller --loopback: ${out}")
  if(rc OR NOT out MATCHES "stopped: goal")
    message(FATAL_ERROR "examples/host_controller --loopback: exit ${rc}, did not stop at the goal")
  endif()
  if(NOT EXISTS "${prefix}/include/roam/port/drive.hpp" OR NOT EXISTS "${prefix}/include/roam/port/sim/odrive_sim.hpp")
    message(FATAL_ERROR "install tree incomplete: the port headers")
  endif()
else()
  message(STATUS "no Linux port in this build: examples/host_controller not built")
endif()
message(STATUS "find_package(roam) from ${prefix}: ok")
