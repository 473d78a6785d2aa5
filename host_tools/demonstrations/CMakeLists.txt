# roam_demonstrations: recorded motions in. MAT-files, LASA and ds-opt layouts (mat_integrity.cpp
# checks the file, matio_reader.cpp wraps libmatio, lasa.cpp and ds_opt.cpp read the demos;
# ds_opt.cpp also tells the layouts apart) and CSV (demonstration_csv.cpp,
# through roam_schema's CSV reader); synthetic.cpp generates demonstrations (outward, spiral).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # GLOBAL: the tests link it too
find_package(ZLIB REQUIRED)  # the LASA loader checks compressed elements itself before matio reads them
add_library(roam_demonstrations STATIC
  src/demo_player.cpp
  src/demo_splitter.cpp
  src/demonstration_csv.cpp
  src/demonstration_set.cpp
  src/ds_opt.cpp
  src/synthetic.cpp
  src/lasa.cpp
  src/mat_integrity.cpp
  src/matio_reader.cpp)
add_library(roam::demonstrations ALIAS roam_demonstrations)
target_include_directories(roam_demonstrations PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(roam_demonstrations PUBLIC roam::schema
                                          PRIVATE PkgConfig::MATIO ZLIB::ZLIB roam_warnings)
