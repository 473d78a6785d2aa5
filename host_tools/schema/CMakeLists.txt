# roam_schema: the model, scene and robot schema (model.hpp, scene_io.hpp, robot_io.hpp), their
# JSON input, CSV points and field samples (csv_io.hpp, also the one CSV line reader), atomic
# output and InputError. Depends on the core and nlohmann-json only: codegen and roam-export
# stop here.
# 3.11: string_view keys (find, contains and operator[] with std::string_view, the default
# std::less<> object comparator); also used: the SAX interface with binary values (3.8) and
# ordered_json (3.9). Debian 12 ships 3.11.2.
find_package(nlohmann_json 3.11 REQUIRED)
add_library(roam_schema STATIC
  src/atomic_file.cpp
  src/csv_io.cpp
  src/json_input.cpp
  src/model_io.cpp
  src/robot_io.cpp
  src/scene_io.cpp)
add_library(roam::schema ALIAS roam_schema)
target_include_directories(roam_schema PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(roam_schema PUBLIC roam::core
                                  PRIVATE nlohmann_json::nlohmann_json roam_warnings)
target_compile_features(roam_schema PUBLIC cxx_std_17)
