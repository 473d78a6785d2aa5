# On the target (label target): the Cortex-M firmware of examples/firmware, cross-built for three
# boards — mps2-an386 (Cortex-M4F, float tables), mps2-an385 (Cortex-M3 without FPU, Q16.16
# tables) and microbit (nRF51, Cortex-M0, Q16.16 tables, 16 KiB of RAM) — with the LASA Angle model learned at build time and the obstacles of
# examples/scenes/angle_obstacle.json (and a planar 3-link arm following them), run in
# qemu-system-arm and compared with the host's evaluation of the same tables. Figures:
# build/target/report.json.
find_program(ROAM_ARM_CXX arm-none-eabi-g++)
find_program(ROAM_ARM_NM arm-none-eabi-nm)
find_program(ROAM_ARM_SIZE arm-none-eabi-size)
find_program(ROAM_QEMU_ARM qemu-system-arm)
if(NOT ROAM_ARM_CXX OR NOT ROAM_ARM_NM OR NOT ROAM_ARM_SIZE OR NOT ROAM_QEMU_ARM)
  # Not a skip: the tier fails, saying what is missing.
  add_test(NAME target_toolchain
           COMMAND sh -c "echo 'arm-none-eabi-g++/nm/size or qemu-system-arm not found: run scripts/deps.sh target' >&2; exit 1")
  set_tests_properties(target_toolchain PROPERTIES LABELS target)
  return()
endif()

set(shape Angle)
# image  toolchain  scalar  board  build type (Release: -O2; MinSizeRel: -Os, reported beside it)
set(images "m4f_float\;cortex-m4f\;float\;mps2-an386\;Release" "m3_q16\;cortex-m3\;q16.16\;mps2-an385\;Release"
           "m0_q16\;cortex-m0\;q16.16\;microbit\;Release" "m3_q16_os\;cortex-m3\;q16.16\;mps2-an385\;MinSizeRel"
           "m0_q16_os\;cortex-m0\;q16.16\;microbit\;MinSizeRel" "m4f_float_os\;cortex-m4f\;float\;mps2-an386\;MinSizeRel")
roam_lasa_missing(missing SHAPES ${shape})
if(missing)
  # No dataset, no model to compile in: the tier's tests fail saying why, nothing is built.
  foreach(spec IN LISTS images)
    list(GET spec 0 image)
    roam_lasa_missing_test(target_build_${image} MISSING ${missing} LABELS target)
    roam_lasa_missing_test(target_run_${image} MISSING ${missing} LABELS target)
  endforeach()
  roam_lasa_missing_test(target_report MISSING ${missing} LABELS target)
  return()
endif()
roam_lasa_model(${shape} model)

# The host side of the comparison: the same model and scenes, exported for the host.
add_executable(roam-target-check target_check.cpp)
target_link_libraries(roam-target-check PRIVATE roam::schema roam_warnings)
# The arm workload's definition, shared with the firmware (examples/firmware/arm_workload.hpp).
target_include_directories(roam-target-check PRIVATE ${PROJECT_SOURCE_DIR}/examples/firmware)
add_dependencies(roam-target-check roam_lasa_model_${shape})
foreach(scalar IN ITEMS float q16.16)
  string(REPLACE "." "_" tag ${scalar})
  roam_add_model(roam-target-check MODEL ${model} SCALAR ${scalar} NAME target_model_${tag})
  roam_add_scene(roam-target-check SCENE ${PROJECT_SOURCE_DIR}/examples/scenes/angle_obstacle.json SCALAR ${scalar}
                 NAME target_obstacles_${tag})
  roam_add_scene(roam-target-check SCENE ${PROJECT_SOURCE_DIR}/examples/scenes/ellipse_2d.json SCALAR ${scalar}
                 NAME target_ellipse_${tag})
endforeach()

set(out_dir ${PROJECT_BINARY_DIR}/target)
set(prefix ${out_dir}/roam-prefix)
foreach(spec IN LISTS images)
  list(GET spec 0 image)
  list(GET spec 1 toolchain)
  list(GET spec 2 scalar)
  list(GET spec 3 board)
  list(GET spec 4 build_type)
  add_test(NAME target_build_${image}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DPREFIX=${prefix}-${image} -DIMAGE_DIR=${out_dir}/${image}
                   -DTOOLCHAIN=${PROJECT_SOURCE_DIR}/cmake/toolchains/${toolchain}.cmake
                   -DSCALAR=${scalar} -DBOARD=${board} -DMODEL=${model} -DNM=${ROAM_ARM_NM} -DBUILD_TYPE=${build_type}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build_image.cmake)
  set_tests_properties(target_build_${image} PROPERTIES LABELS target FIXTURES_SETUP target_image_${image} TIMEOUT 900)
  add_test(NAME target_run_${image}
           COMMAND ${CMAKE_COMMAND} -DQEMU=${ROAM_QEMU_ARM} -DBOARD=${board} -DIMAGE_DIR=${out_dir}/${image}
                   -DIMAGE=${image} -DSCALAR=${scalar} -DMODEL=${model} -DCHECK=$<TARGET_FILE:roam-target-check>
                   -DSIZE_TOOL=${ROAM_ARM_SIZE} -DOUT_DIR=${out_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_image.cmake)
  set_tests_properties(target_run_${image} PROPERTIES LABELS target FIXTURES_REQUIRED target_image_${image}
                       FIXTURES_SETUP target_figures_${image} TIMEOUT 400)
endforeach()
add_test(NAME target_report
         COMMAND ${CMAKE_COMMAND} -DOUT_DIR=${out_dir} -DIMAGES=m4f_float,m3_q16,m0_q16,m3_q16_os,m0_q16_os,m4f_float_os -P ${CMAKE_CURRENT_SOURCE_DIR}/report.cmake)
set_tests_properties(target_report PROPERTIES LABELS target FIXTURES_REQUIRED "target_figures_m4f_float;target_figures_m3_q16;target_figures_m0_q16;target_figures_m3_q16_os;target_figures_m0_q16_os;target_figures_m4f_float_os")
