# roam_codegen: learned models and scenes → headers of constexpr tables (`roam export`).
add_library(roam_codegen STATIC src/export.cpp)
target_include_directories(roam_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roam_codegen PUBLIC roam_host PRIVATE roam_warnings)
