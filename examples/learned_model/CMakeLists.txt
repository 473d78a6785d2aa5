# A downstream project that learns a motion from demonstrations and compiles it in, the way a
# firmware project would: demos.csv → `roam learn` → arch.json → roam_add_model → arch.hpp
# (constexpr float tables) → main.cpp. Both steps run at build time and again whenever
# demos.csv changes. Needs an installed roam (find_package) with its `roam` command.
#
#   cmake -S examples/learned_model -B build-example -DCMAKE_PREFIX_PATH=<roam prefix>
#   cmake --build build-example && build-example/learned_model
cmake_minimum_required(VERSION 3.25)
project(roam_learned_model_example LANGUAGES CXX)
find_package(roam 0.1 REQUIRED)

# Learning belongs to the host: the model file is what a team would review and keep.
set(model ${CMAKE_CURRENT_BINARY_DIR}/arch.json)
add_custom_command(
  OUTPUT ${model}
  COMMAND roam::roam learn --csv ${CMAKE_CURRENT_SOURCE_DIR}/demos.csv --seed 1 --out ${model}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/demos.csv
  COMMENT "roam learn arch"
  VERBATIM)

add_executable(learned_model main.cpp)
roam_add_model(learned_model MODEL ${model} SCALAR float NAME arch)  # → #include "arch.hpp"
target_compile_options(learned_model PRIVATE -Wall -Wextra -Wpedantic -Wdouble-promotion)
