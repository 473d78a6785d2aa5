# host_controller — the roam port through its library API (see README.md).
#   cmake -S examples/host_controller -B build-example && cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(roam_host_controller LANGUAGES CXX)

# roam from this checkout: only the core and the port (no tools, tests or benchmarks).
set(ROAM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. CACHE PATH "roam checkout")
set(ROAM_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
set(ROAM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(ROAM_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(ROAM_BUILD_PORT ON CACHE BOOL "" FORCE)
add_subdirectory(${ROAM_SOURCE_DIR} roam EXCLUDE_FROM_ALL)

add_executable(host_controller host_controller.cpp)
target_link_libraries(host_controller PRIVATE roam::core roam::port_linux roam::port_sim roam_warnings)
