find_package(doctest REQUIRED)

# One doctest runner per area; every one is registered with ctest (CI reads ctest's summary).
add_subdirectory(unit)
if(NOT ROAM_SANITIZE)            # compile-only: nothing for the sanitizers to see
  add_subdirectory(header_check) # every public header compiles on its own (label header_check)
endif()
if(ROAM_BUILD_TOOLS)
  add_subdirectory(host_tools)
  add_subdirectory(export)
  if(ROAM_PYTHON)
    add_subdirectory(python) # the Python module: pytest, the quickstart, venv installs (label python)
  endif()
  if(NOT ROAM_SANITIZE)      # cross-built: nothing for the host's sanitizers to see
    add_subdirectory(target) # Cortex-M images under QEMU (label target)
  endif()
endif()
if(ROAM_BUILD_PORT)
  add_subdirectory(port)     # codecs, streamer and simulated drives on the loopback transport
endif()
if(ROAM_FUZZ)
  add_subdirectory(fuzz)     # libFuzzer targets on their committed corpora (label fuzz)
endif()

# roam installs and exports: a downstream project finds roam::core (and, with the port,
# roam::port, roam::port_linux, roam::port_sim) with find_package(roam).
# A sanitized build installs sanitized static libraries: its consumers are built the same way.
set(roam_consumer_flags "")
if(ROAM_SANITIZE)
  set(roam_consumer_flags "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
endif()
add_test(NAME install_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWITH_PORT=$<TARGET_EXISTS:roam_port_linux> "-DCONSUMER_FLAGS=${roam_consumer_flags}"
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)

# The port on real SocketCAN: vcan, natively or in a VM (label hil); in both tiers. Last: its
# tests are ordered after every test defined before it (see the end of tests/hil/CMakeLists.txt).
if(ROAM_BUILD_PORT)
  add_subdirectory(hil)
endif()
