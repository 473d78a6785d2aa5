# roam_codegen: learned models and scenes → headers of constexpr tables. It depends on the
# schema library only (model and scene files), so roam-export, the exporter that
# roam_add_model / roam_add_scene run, links no plots, learner or MAT reader.
find_package(CLI11 REQUIRED)  # header-only: the export's options (export_command.hpp)
add_library(roam_codegen STATIC src/export.cpp src/export_command.cpp)
add_library(roam::codegen ALIAS roam_codegen)
target_include_directories(roam_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roam_codegen PUBLIC roam::schema CLI11::CLI11 PRIVATE roam_warnings)

# roam-export: `roam export` as a program of its own (installed as roam::export).
add_executable(roam-export src/roam_export_main.cpp)
target_link_libraries(roam-export PRIVATE roam_codegen roam_warnings)
target_compile_definitions(roam-export PRIVATE ROAM_VERSION="${PROJECT_VERSION}")
set_target_properties(roam-export PROPERTIES EXPORT_NAME export)
