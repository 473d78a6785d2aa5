find_package(benchmark REQUIRED)
add_executable(roam-bench bench_avoidance.cpp $<$<BOOL:${ROAM_BUILD_TOOLS}>:bench_learned.cpp>)
target_link_libraries(roam-bench PRIVATE roam::core roam_example_scenes benchmark::benchmark roam_warnings)
if(ROAM_BUILD_TOOLS)
  # The learned-model benchmarks learn their models from the LASA dataset at start-up.
  target_link_libraries(roam-bench PRIVATE roam_host)
  target_compile_definitions(roam-bench PRIVATE ROAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
