find_package(benchmark REQUIRED)
add_executable(roam-bench bench_avoidance.cpp $<$<BOOL:${ROAM_BUILD_TOOLS}>:bench_tables.cpp>)
target_link_libraries(roam-bench PRIVATE roam::core roam_example_scenes benchmark::benchmark roam_warnings)
if(ROAM_BUILD_TOOLS)
  # The learned-model benchmarks run exported tables of models learned at build time.
  foreach(scalar IN ITEMS double float q16.16)
    string(REPLACE "." "_" tag ${scalar})
    roam_add_lasa_models(roam-bench SCALAR ${scalar} LIST lasa_models_${tag}
                         SHAPES Angle Sine Snake heee Multi_Models_1)
  endforeach()
endif()
