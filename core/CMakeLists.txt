# roam::core — header-only, no heap, no exceptions or RTTI needed. Eigen fixed-size types only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(roam_core INTERFACE)
add_library(roam::core ALIAS roam_core)
set_target_properties(roam_core PROPERTIES EXPORT_NAME core)
target_include_directories(roam_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(roam_core INTERFACE Eigen3::Eigen)
target_compile_features(roam_core INTERFACE cxx_std_17)
