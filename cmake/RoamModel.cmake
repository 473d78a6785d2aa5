# roam_add_model(<target> MODEL <model.json> SCALAR <float|double|q16.16> NAME <name>)
# roam_add_scene(<target> SCENE <scene.json> SCALAR <...> NAME <name>)
#
# Generates <name>.hpp (constexpr tables, namespace <name>) from the model or scene file at
# build time, again whenever the file changes, and makes it includable by <target>
# (`#include "<name>.hpp"`). Works in roam's own build and from an installed roam
# (find_package(roam) provides this function and roam::export, the small exporter it runs:
# roam-export, which links only the core and the schema library).
function(_roam_add_generated target kind)
  cmake_parse_arguments(ARG "" "MODEL;SCENE;SCALAR;NAME" "" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SCALAR)
    message(FATAL_ERROR "roam_add_${kind}(${target}): NAME and SCALAR are required")
  endif()
  if(kind STREQUAL "model")
    set(input ${ARG_MODEL})
    set(flag --model)
  else()
    set(input ${ARG_SCENE})
    set(flag --scene)
  endif()
  if(NOT input)
    message(FATAL_ERROR "roam_add_${kind}(${target}): the ${kind} file is required")
  endif()
  get_filename_component(input "${input}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(TARGET roam-export)
    set(exporter_target roam-export)
  elseif(TARGET roam::export)
    set(exporter_target roam::export)
  else()
    message(FATAL_ERROR "roam_add_${kind}: no roam exporter (build roam with ROAM_BUILD_TOOLS, or find_package(roam))")
  endif()
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/roam_generated/${target})
  set(header ${dir}/${ARG_NAME}.hpp)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${exporter_target} ${flag} ${input} --scalar ${ARG_SCALAR} --name ${ARG_NAME} --out ${header}
    DEPENDS ${input} ${exporter_target}
    COMMENT "roam export ${ARG_NAME} (${ARG_SCALAR})"
    VERBATIM)
  target_sources(${target} PRIVATE ${header})
  target_include_directories(${target} PRIVATE ${dir})
  if(TARGET roam::core)
    target_link_libraries(${target} PRIVATE roam::core)
  endif()
endfunction()

function(roam_add_model target)
  _roam_add_generated(${target} model ${ARGN})
endfunction()

function(roam_add_scene target)
  _roam_add_generated(${target} scene ${ARGN})
endfunction()
