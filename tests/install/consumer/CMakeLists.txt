# A downstream project: finds an installed roam and builds against roam::core.
cmake_minimum_required(VERSION 3.25)
project(roam_consumer LANGUAGES CXX)
find_package(roam 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE roam::core)
