# The ds-opt robot demonstrations (3D kinesthetic recordings of a KUKA arm, and a 2D set), for
# roam's own tests and README figures: read from $ROAM_DSOPT_DIR, else ../shared/datasets/ds-opt
# next to the checkout; never copied into the repository. As with the LASA data
# (RoamLasaModels.cmake), the build never needs it: a test that does is registered as a failing
# test naming the missing files when the data is absent at configure time, never skipped.
if(DEFINED ENV{ROAM_DSOPT_DIR})
  set(ROAM_DSOPT_DIR "$ENV{ROAM_DSOPT_DIR}" CACHE PATH "The ds-opt robot demonstrations (.mat files)")
else()
  get_filename_component(_roam_dsopt_default "${PROJECT_SOURCE_DIR}/../shared/datasets/ds-opt" ABSOLUTE)
  set(ROAM_DSOPT_DIR "${_roam_dsopt_default}" CACHE PATH "The ds-opt robot demonstrations (.mat files)")
endif()

# The four 3D KUKA sets the tests and the README use.
set(ROAM_DSOPT_KUKA_SETS 3D_sink 3D_Cshape_top 3D-cube-pick 3D_viapoint_1)

# roam_dsopt_missing(<out_var> SETS <name>...): the .mat files not found in ROAM_DSOPT_DIR.
function(roam_dsopt_missing out_var)
  cmake_parse_arguments(ARG "" "" "SETS" ${ARGN})
  roam_missing_mat_files(missing "${ROAM_DSOPT_DIR}" ${ARG_SETS})  # RoamLasaModels.cmake
  set(${out_var} "${missing}" PARENT_SCOPE)
endfunction()

# roam_dsopt_missing_test(<test> MISSING <files>... [FIXTURES_SETUP <f>]): a test that fails,
# naming the first missing file and $ROAM_DSOPT_DIR.
function(roam_dsopt_missing_test name)
  cmake_parse_arguments(ARG "" "FIXTURES_SETUP" "MISSING" ${ARGN})
  list(GET ARG_MISSING 0 first)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DFIRST=${first}" -P ${PROJECT_SOURCE_DIR}/cmake/RoamDsOptMissing.cmake)
  if(ARG_FIXTURES_SETUP)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${ARG_FIXTURES_SETUP})
  endif()
endfunction()

# roam_dsopt_model(<set> <out_var>): the set's model learned at build time (demonstrations
# 1,3,…,11, subsample 2, seed 1: learn-bench's training split of a 12-demonstration set) into
# <build>/dsopt-models/<set>.json, target roam_dsopt_model_<set>.
function(roam_dsopt_model set out_var)
  set(dir ${PROJECT_BINARY_DIR}/dsopt-models)
  set(model ${dir}/${set}.json)
  string(MAKE_C_IDENTIFIER ${set} id)
  if(NOT TARGET roam_dsopt_model_${id})
    add_custom_command(
      OUTPUT ${model}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
      COMMAND roam learn --mat ${ROAM_DSOPT_DIR}/${set}.mat --demos 1,3,5,7,9,11 --subsample 2 --seed 1
              --out ${model}
      DEPENDS roam ${ROAM_DSOPT_DIR}/${set}.mat
      COMMENT "roam learn ${set}"
      VERBATIM)
    add_custom_target(roam_dsopt_model_${id} DEPENDS ${model})
  endif()
  set(${out_var} ${model} PARENT_SCOPE)
endfunction()
