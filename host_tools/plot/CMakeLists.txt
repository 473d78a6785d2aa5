# roam_plot: PNG pictures of scenes and learned fields, with streamlines, demonstrations and
# rollouts (cairo; the rollouts come from roam_learning's metrics).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(roam_plot STATIC src/plot.cpp)
add_library(roam::plot ALIAS roam_plot)
target_include_directories(roam_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roam_plot PUBLIC roam::schema
                                PRIVATE roam::learning PkgConfig::CAIRO roam_warnings)
