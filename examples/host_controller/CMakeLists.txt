# host_controller — the roam port through its library API (see README.md).
#   cmake -S examples/host_controller -B build-example && cmake --build build-example
#   cmake -S examples/host_controller -B build-example -DHOST_CONTROLLER_FIND_ROAM=ON \
#         -DCMAKE_PREFIX_PATH=<prefix>      # against an installed roam (find_package)
cmake_minimum_required(VERSION 3.25)
project(roam_host_controller LANGUAGES CXX)

option(HOST_CONTROLLER_FIND_ROAM "Use an installed roam (find_package) instead of this checkout" OFF)
if(HOST_CONTROLLER_FIND_ROAM)
  find_package(roam 0.1 REQUIRED COMPONENTS core port port_linux port_sim)
else()
  # roam from this checkout: only the core and the port (no tools, tests or benchmarks).
  set(ROAM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. CACHE PATH "roam checkout")
  set(ROAM_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
  set(ROAM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(ROAM_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  set(ROAM_BUILD_PORT ON CACHE BOOL "" FORCE)
  add_subdirectory(${ROAM_SOURCE_DIR} roam EXCLUDE_FROM_ALL)
endif()

add_executable(host_controller host_controller.cpp)
# The simulated drives (roam::port_sim) serve --loopback only.
target_link_libraries(host_controller PRIVATE roam::core roam::port_linux roam::port_sim)
if(TARGET roam_warnings)
  target_link_libraries(host_controller PRIVATE roam_warnings)
else()
  target_compile_options(host_controller PRIVATE -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow)
endif()
