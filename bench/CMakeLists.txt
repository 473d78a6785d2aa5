find_package(benchmark REQUIRED)
add_executable(roam-bench bench_avoidance.cpp)
target_link_libraries(roam-bench PRIVATE roam::core roam_example_scenes benchmark::benchmark roam_warnings)
