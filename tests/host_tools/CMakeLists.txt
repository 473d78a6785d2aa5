# Host-tool tests: one doctest program per library of host_tools/, named for it (the scene,
# model and CSV files; the demonstration loaders; the learner and metrics; the plots), and the
# `roam` command itself run as ctest entries through run_cli.cmake.
add_library(roam-host-test-main OBJECT test_main.cpp)
target_link_libraries(roam-host-test-main PRIVATE doctest::doctest)
function(roam_host_test component)
  add_executable(roam-${component}-tests ${ARGN})
  target_link_libraries(roam-${component}-tests PRIVATE roam-host-test-main roam::${component}
                        roam_example_scenes doctest::doctest roam_warnings)
  target_include_directories(roam-${component}-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(roam-${component}-tests PRIVATE ROAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME host_tools_${component} COMMAND roam-${component}-tests)
endfunction()
roam_host_test(schema test_csv_io.cpp test_model_file.cpp test_robot_io.cpp test_scene_io.cpp)
roam_host_test(demonstrations test_demonstrations.cpp test_demo_splitter.cpp)
# matio directly too: the demonstration tests write damaged MAT files of their own.
target_link_libraries(roam-demonstrations-tests PRIVATE PkgConfig::MATIO)
roam_host_test(learning test_learner.cpp test_metrics.cpp test_synthetic_motions.cpp)
roam_host_test(plot test_plot.cpp)

# ---- the command line: exit codes, messages, and what lands on disk ------------------------
# run_cli.cmake runs `roam` with ARGS (separated by "|", as ";" would split the argument) and
# fails the test on the wrong exit code, a missing stderr pattern, or a wrong output file.
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
set(scenes ${PROJECT_SOURCE_DIR}/examples/scenes)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
file(MAKE_DIRECTORY ${cli_out})

# FIXTURES_SETUP / FIXTURES_REQUIRED name ctest fixtures: a test that writes a file others read
# (a learned model) sets one up, and ctest runs it first, also under -R.
function(roam_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg ""
    "EXIT_CODE;STDERR;STDOUT;OUTPUT;OUTPUT_FIRST_LINE;OUTPUT_LINES;OUTPUT_KIND;DIFFERS_FROM;FIXTURES_SETUP;MEMORY_LIMIT_MB"
    "ARGS;FIXTURES_REQUIRED;WRAPPER")
  list(JOIN arg_ARGS "|" joined)
  list(JOIN arg_WRAPPER "|" wrapper)
  add_test(NAME cli_${name}
           COMMAND ${CMAKE_COMMAND}
                   -DROAM=$<TARGET_FILE:roam>
                   "-DARGS=${joined}"
                   -DEXIT_CODE=${arg_EXIT_CODE}
                   "-DSTDERR=${arg_STDERR}"
                   "-DSTDOUT=${arg_STDOUT}"
                   -DOUTPUT=${arg_OUTPUT}
                   "-DOUTPUT_FIRST_LINE=${arg_OUTPUT_FIRST_LINE}"
                   -DOUTPUT_LINES=${arg_OUTPUT_LINES}
                   -DOUTPUT_KIND=${arg_OUTPUT_KIND}
                   -DDIFFERS_FROM=${arg_DIFFERS_FROM}
                   -DMEMORY_LIMIT_MB=${arg_MEMORY_LIMIT_MB}
                   "-DWRAPPER=${wrapper}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  if(arg_FIXTURES_SETUP)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_SETUP ${arg_FIXTURES_SETUP})
  endif()
  if(arg_FIXTURES_REQUIRED)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_REQUIRED "${arg_FIXTURES_REQUIRED}")
  endif()
endfunction()

roam_cli_test(field_points_2d
  ARGS field --scene ${scenes}/ellipse_box_2d.json --points ${data}/points_2d.csv
       --out ${cli_out}/field_2d.csv
  EXIT_CODE 0 STDERR "roam field: 6 points, 0 faults, 1 inside obstacles"
  OUTPUT ${cli_out}/field_2d.csv OUTPUT_FIRST_LINE "x,y,vx,vy" OUTPUT_LINES 7)
roam_cli_test(field_points_3d
  ARGS field --scene ${scenes}/mixed_3d.json --points ${data}/points_3d.csv
       --out ${cli_out}/field_3d.csv
  EXIT_CODE 0 STDERR "roam field: 4 points, 0 faults"
  OUTPUT ${cli_out}/field_3d.csv OUTPUT_FIRST_LINE "x,y,z,vx,vy,vz" OUTPUT_LINES 5)
roam_cli_test(field_grid_method_none
  ARGS field --scene ${scenes}/ellipse_box_2d.json --grid -2,5,-4,4,5,4 --method none
       --out ${cli_out}/grid.csv
  EXIT_CODE 0 STDERR "roam field: 20 points, 0 faults"
  OUTPUT ${cli_out}/grid.csv OUTPUT_FIRST_LINE "x,y,vx,vy" OUTPUT_LINES 21)
roam_cli_test(field_bad_scene
  ARGS field --scene ${data}/bad_semi_axes_2d.json --points ${data}/points_2d.csv
       --out ${cli_out}/never_written.csv
  EXIT_CODE 2
  STDERR "^roam: error: .*bad_semi_axes_2d.json: obstacles\\[1\\]\\.semi_axes\\[0\\]: must be > 0 \\(got -1\\)"
  OUTPUT ${cli_out}/never_written.csv OUTPUT_KIND absent)
roam_cli_test(field_points_dimension_mismatch
  ARGS field --scene ${scenes}/mixed_3d.json --points ${data}/points_2d.csv
       --out ${cli_out}/never_written_3d.csv
  EXIT_CODE 2 STDERR "points_2d.csv:1: header must be \"x,y,z\""
  OUTPUT ${cli_out}/never_written_3d.csv OUTPUT_KIND absent)
roam_cli_test(field_bad_method
  ARGS field --scene ${scenes}/ellipse_2d.json --grid 0,1,0,1,2,2 --method rotate
       --out ${cli_out}/never_written_method.csv
  EXIT_CODE 2 STDERR "roam: error: .*--method"
  OUTPUT ${cli_out}/never_written_method.csv OUTPUT_KIND absent)
roam_cli_test(plot_png
  ARGS plot --scene ${scenes}/ellipse_box_2d.json --out ${cli_out}/ellipse_box_2d.png
       --width 400 --height 300
  EXIT_CODE 0 OUTPUT ${cli_out}/ellipse_box_2d.png OUTPUT_KIND png)
roam_cli_test(plot_3d_refused
  ARGS plot --scene ${scenes}/hull_3d.json --out ${cli_out}/never_written.png
  EXIT_CODE 2 STDERR "roam: error: .*hull_3d.json: is a 3D scene; roam plot draws 2D scenes only"
  OUTPUT ${cli_out}/never_written.png OUTPUT_KIND absent)
roam_cli_test(field_bad_points_row
  ARGS field --scene ${scenes}/ellipse_2d.json --points ${data}/bad_row_2d.csv
       --out ${cli_out}/never_written_row.csv
  EXIT_CODE 2 STDERR "roam: error: .*bad_row_2d.csv:3: column 2: not a number \"four\""
  OUTPUT ${cli_out}/never_written_row.csv OUTPUT_KIND absent)
# Synthetic demonstrations (outward, spiral): written as CSV; synth-bench learns them and its
# stderr says whether every rollout converged; bad options exit 2 and write nothing.
roam_cli_test(synth_demos_spiral
  ARGS synth-demos --shape spiral --demos 2 --samples 50 --out ${cli_out}/synth_spiral.csv
  EXIT_CODE 0 OUTPUT ${cli_out}/synth_spiral.csv OUTPUT_FIRST_LINE "demo,t,x,y" OUTPUT_LINES 101)
roam_cli_test(synth_demos_bad_shape
  ARGS synth-demos --shape circle --out ${cli_out}/never_written_synth.csv
  EXIT_CODE 2 STDERR "roam: error: --shape: expected outward or spiral"
  OUTPUT ${cli_out}/never_written_synth.csv OUTPUT_KIND absent)
roam_cli_test(synth_demos_bad_count
  ARGS synth-demos --demos 13 --out ${cli_out}/never_written_synth.csv
  EXIT_CODE 2 STDERR "roam: error: --demos: expected 1..12"
  OUTPUT ${cli_out}/never_written_synth.csv OUTPUT_KIND absent)
roam_cli_test(synth_bench
  ARGS synth-bench --out ${cli_out}/synth_bench.csv
  EXIT_CODE 0 STDERR "convergence 100%"
  OUTPUT ${cli_out}/synth_bench.csv
  OUTPUT_FIRST_LINE "shape,demo,clusters,train_time_s,distance_over_extent,max_radius_ratio,winding_rad,demo_winding_rad,demo_start_reached,random_starts,random_reached"
  OUTPUT_LINES 7)
roam_cli_test(help
  ARGS --help
  EXIT_CODE 0)

# ---- robot files: `roam robot` prints the chain and, with --q, forward kinematics ------------
# The expected tool positions are worked out by hand from the files' DH rows and link lengths
# (docs/robots.md); a bad file is exit 2 naming the JSON path.
set(robots ${PROJECT_SOURCE_DIR}/examples/robots)
roam_cli_test(robot_ur5_zero
  ARGS robot ${robots}/ur5.json --q 0,0,0,0,0,0
  EXIT_CODE 0
  STDOUT "robot ur5: serial, 6 joints, task dimension 3\n.*tool position: -0\\.817250 -0\\.191450 -0\\.005491 m\n")
roam_cli_test(robot_scara_quill
  ARGS robot ${robots}/scara.json --q 0,0,0.1,0.7
  EXIT_CODE 0 STDOUT "joint 3 quill: prismatic.*tool position: 0\\.600000 0\\.000000 0\\.200000 m")
roam_cli_test(robot_planar_3link
  ARGS robot ${robots}/planar_3link.json
       --q 1.5707963267948966,-1.5707963267948966,-1.5707963267948966 --protocol odrive
  EXIT_CODE 0
  STDOUT "origin 1: 0\\.000000 0\\.400000\n.*tool position: 0\\.300000 0\\.200000 m")
roam_cli_test(robot_summary_only
  ARGS robot ${robots}/planar_2link.json
  EXIT_CODE 0 STDOUT "joint 2 elbow: revolute, length 0\\.3 m.*drive node 2")
roam_cli_test(robot_bad_limits
  ARGS robot ${data}/bad_limits_robot.json
  EXIT_CODE 2
  STDERR "^roam: error: [^\n]*bad_limits_robot.json: joints\\[2\\]\\.limits\\.max: must be > limits\\.min \\(got -1 <= 0\\.5\\)")
roam_cli_test(robot_q_count
  ARGS robot ${robots}/planar_3link.json --q 0,0
  EXIT_CODE 2 STDERR "^roam: error: --q: too few values \\(expected q1,q2,q3")
# --ik: the planar arm's tool to (0.5, 0.4) from (1.5, -1.5, -0.1) lands on (π/2, −π/2, 0)'s
# neighbourhood, and the tool is exactly there; an unreachable point is exit 2.
roam_cli_test(robot_ik_planar
  ARGS robot ${robots}/planar_3link.json --ik 0.5,0.4 --q 1.5,-1.5,-0.1
  EXIT_CODE 0 STDOUT "tool position: 0\\.500000 0\\.400000 m")
roam_cli_test(robot_ik_start_turns
  ARGS robot ${robots}/ur5.json --ik -0.5,-0.35,0.3 --q 0,-1.2,1.5,-1.87,-1.57,0 --print-start-turns
  EXIT_CODE 0 STDOUT "^--start-turns 1=[-0-9.e]+ --start-turns 2=[-0-9.e]+ --start-turns 3=[-0-9.e]+ --start-turns 4=[-0-9.e]+ --start-turns 5=[-0-9.e]+ --start-turns 6=[-0-9.e]+\n$")
roam_cli_test(robot_ik_unreachable
  ARGS robot ${robots}/planar_3link.json --ik 2,0
  EXIT_CODE 2 STDERR "^roam: error: --ik: the tool cannot reach that point")
# Node 0 is an ODrive node but not a CANopen one.
roam_cli_test(robot_node0_odrive
  ARGS robot ${data}/node0_robot.json --protocol odrive
  EXIT_CODE 0 STDOUT "drive node 0")
roam_cli_test(robot_node0_cia402
  ARGS robot ${data}/node0_robot.json --protocol cia402
  EXIT_CODE 2
  STDERR "^roam: error: [^\n]*node0_robot.json: drives\\[0\\]\\.node: 0 is outside 1\\.\\.127 of cia402")

# ---- bounded inputs: nesting, file size, row count; any failure is exit 2 -------------------
# The large inputs are generated into the build tree by a fixture (make_large_inputs.cmake),
# never committed; the over-size file is sparse. MEMORY_LIMIT_MB (ulimit -v) proves the memory
# bound in the release tier; under ASan (which reserves terabytes of shadow) it is left out.
set(large ${CMAKE_CURRENT_BINARY_DIR}/cli-large)
file(MAKE_DIRECTORY ${large})
add_test(NAME cli_make_large_inputs
         COMMAND ${CMAKE_COMMAND} -DDIR=${large} -P ${CMAKE_CURRENT_SOURCE_DIR}/make_large_inputs.cmake)
set_tests_properties(cli_make_large_inputs PROPERTIES FIXTURES_SETUP large_inputs)
set(memory_limit 512)
set(stream_memory_limit 128)
if(ROAM_SANITIZE)
  set(memory_limit "")
  set(stream_memory_limit "")
endif()
# Before the nesting limit, 100 000 '[' took gigabytes (the JSON path of every open array) and
# ended in bad_alloc, exit 1.
roam_cli_test(deep_nesting_scene
  ARGS field --scene ${large}/deep.json --grid 0,1,0,1,2,2 --out ${cli_out}/never_written_deep.csv
  EXIT_CODE 2
  STDERR "^roam: error: [^\n]*deep.json: parse error at line 1, column 65: nested deeper than 64 levels"
  OUTPUT ${cli_out}/never_written_deep.csv OUTPUT_KIND absent
  MEMORY_LIMIT_MB ${memory_limit} FIXTURES_REQUIRED large_inputs)
roam_cli_test(deep_nesting_model
  ARGS export --model ${large}/deep.json --name deep --out ${cli_out}/never_written_deep.hpp
  EXIT_CODE 2
  STDERR "^roam: error: [^\n]*deep.json: parse error at line 1, column 65: nested deeper than 64 levels"
  OUTPUT ${cli_out}/never_written_deep.hpp OUTPUT_KIND absent
  MEMORY_LIMIT_MB ${memory_limit} FIXTURES_REQUIRED large_inputs)
# Every reader refuses a file over 256 MiB before reading it: scene, model, points CSV,
# demonstrations CSV, MAT.
foreach(reader scene model points csv lasa)
  if(reader STREQUAL "scene")
    set(reader_args field --scene ${large}/oversize.bin --grid 0,1,0,1,2,2)
  elseif(reader STREQUAL "model")
    set(reader_args field --model ${large}/oversize.bin --grid 0,1,0,1,2,2)
  elseif(reader STREQUAL "points")
    set(reader_args field --scene ${data}/origin_2d.json --points ${large}/oversize.bin)
  else()
    set(reader_args learn --${reader} ${large}/oversize.bin)
  endif()
  roam_cli_test(oversize_${reader}
    ARGS ${reader_args} --out ${cli_out}/never_written_oversize_${reader}
    EXIT_CODE 2
    STDERR "^roam: error: [^\n]*oversize.bin: 314572800 bytes, over the 256 MiB limit of an input file"
    OUTPUT ${cli_out}/never_written_oversize_${reader} OUTPUT_KIND absent
    MEMORY_LIMIT_MB ${memory_limit} FIXTURES_REQUIRED large_inputs)
endforeach()
# 3 000 000 points stream through `roam field` row by row, in far less memory than the points
# and the output would need (about 200 MB held whole before).
roam_cli_test(field_huge_points
  ARGS field --scene ${data}/origin_2d.json --points ${large}/huge_points.csv
       --out ${large}/huge_field.csv
  EXIT_CODE 0 STDERR "roam field: 3000000 points, 0 faults, 0 inside obstacles"
  OUTPUT ${large}/huge_field.csv OUTPUT_KIND file
  MEMORY_LIMIT_MB ${stream_memory_limit} FIXTURES_REQUIRED large_inputs)
# A bad row after 3 000 000 good ones still leaves nothing behind.
roam_cli_test(field_huge_points_bad_last_row
  ARGS field --scene ${data}/origin_2d.json --points ${large}/huge_points_bad.csv
       --out ${cli_out}/never_written_huge.csv
  EXIT_CODE 2 STDERR "^roam: error: [^\n]*huge_points_bad.csv:3000002: column 2: not a number \"x\""
  OUTPUT ${cli_out}/never_written_huge.csv OUTPUT_KIND absent
  MEMORY_LIMIT_MB ${stream_memory_limit} FIXTURES_REQUIRED large_inputs)
# Out of memory (a 1e8-point grid in 512 MB of address space) is exit 2 with a message, not
# "internal error", exit 1 (release tier only: ASan would allocate the 1.6 GB).
if(NOT ROAM_SANITIZE)
  roam_cli_test(out_of_memory
    ARGS field --scene ${data}/origin_2d.json --grid -1,1,-1,1,10000,10000
         --out ${cli_out}/never_written_oom.csv
    EXIT_CODE 2 STDERR "^roam: error: out of memory"
    OUTPUT ${cli_out}/never_written_oom.csv OUTPUT_KIND absent
    MEMORY_LIMIT_MB 512)
endif()

# ---- the exporter refuses a positive parameter that its scalar rounds to 0 ------------------
roam_cli_test(export_tiny_semi_axis_q16
  ARGS export --scene ${data}/tiny_semi_axis_2d.json --scalar q16.16 --name tiny
       --out ${cli_out}/never_written_tiny_q16.hpp
  EXIT_CODE 2
  STDERR "^roam: error: [^\n]*tiny_semi_axis_2d.json: obstacles\\[1\\]\\.semi_axes\\[1\\] = 5e-06 rounds to 0 in q16.16"
  OUTPUT ${cli_out}/never_written_tiny_q16.hpp OUTPUT_KIND absent)
roam_cli_test(export_tiny_semi_axis_float
  ARGS export --scene ${data}/tiny_semi_axis_2d.json --scalar float --name tiny
       --out ${cli_out}/tiny_float.hpp
  EXIT_CODE 0 OUTPUT ${cli_out}/tiny_float.hpp OUTPUT_KIND file)
roam_cli_test(export_tiny_gain_float
  ARGS export --scene ${data}/tiny_gain_2d.json --scalar float --name tiny
       --out ${cli_out}/never_written_tiny_float.hpp
  EXIT_CODE 2
  STDERR "^roam: error: [^\n]*tiny_gain_2d.json: dynamics\\.gain = 1e-50 rounds to 0 in float"
  OUTPUT ${cli_out}/never_written_tiny_float.hpp OUTPUT_KIND absent)

# ---- learned models: field, rollout and plot on a model learned from the real LASA data -----
# The model is learned once per run, into the build tree, by a fixture the other tests require.
# The dataset is not optional: without it the fixture fails (and so do the tests needing it).
set(lasa_dir ${ROAM_LASA_DIR})  # cmake/RoamLasaModels.cmake: $ROAM_LASA_DIR or ../shared/…
roam_lasa_missing(lasa_missing SHAPES Angle)
if(lasa_missing)
  message(WARNING "LASA dataset not found (${lasa_dir}/Angle.mat; set ROAM_LASA_DIR): the "
                  "learned-model CLI tests (cli_learn_angle_model and those needing it) will fail")
endif()
set(models ${CMAKE_CURRENT_BINARY_DIR}/cli-models)
file(MAKE_DIRECTORY ${models})
set(angle_model ${models}/angle.json)
# Angle demo 1's first sample (LASA Angle.mat, demos{1}.pos(:,1)).
set(angle_demo1_start -43.793103448275822,-3.1034482758620499)

if(lasa_missing)
  roam_lasa_missing_test(cli_learn_angle_model MISSING ${lasa_missing} FIXTURES_SETUP angle_model)
else()
  roam_cli_test(learn_angle_model
    ARGS learn --lasa ${lasa_dir}/Angle.mat --demos 1,2,3,4 --out ${angle_model}
    EXIT_CODE 0 STDERR "roam learn: 4 demonstrations"
    OUTPUT ${angle_model} OUTPUT_KIND file
    FIXTURES_SETUP angle_model)
endif()
# lasa-bench on a split of the training demonstrations alone (how the learner's fixed choices are
# judged, docs/algorithm.md §6.6): learn on 1–3, test on 4; one report row, every start arrives.
if(NOT lasa_missing)
  roam_cli_test(lasa_bench_training_split
    ARGS lasa-bench --data ${lasa_dir} --shapes Angle --train-demos 1,2,3 --test-demos 4
         --random-starts 10 --out ${cli_out}/lasa_bench_split.csv
    EXIT_CODE 0 STDERR "roam lasa-bench: wrote .*; convergence 100%"
    OUTPUT ${cli_out}/lasa_bench_split.csv OUTPUT_LINES 2
    OUTPUT_FIRST_LINE "shape,multi_model,clusters,support_vectors,train_time_s,rmse_train,rmse_test,edot_train,edot_test,dtwd_train,dtwd_test,demo_starts,demo_reached,random_starts,random_reached,all_converged,table_bytes_float,edot_test_bound,bound_neighbours")
endif()
roam_cli_test(lasa_bench_bad_demo_list
  ARGS lasa-bench --data ${lasa_dir} --shapes Angle --test-demos 0,4 --out ${cli_out}/never_written_split.csv
  EXIT_CODE 2 STDERR "^roam: error: --test-demos: "
  OUTPUT ${cli_out}/never_written_split.csv OUTPUT_KIND absent)
add_test(NAME cli_corrupt_angle_model
         COMMAND ${CMAKE_COMMAND} -DIN=${angle_model} -DOUT=${models}/angle_schema_99.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/corrupt_model.cmake)
set_tests_properties(cli_corrupt_angle_model PROPERTIES FIXTURES_REQUIRED angle_model
                                                        FIXTURES_SETUP corrupt_model)

roam_cli_test(field_model_points
  ARGS field --model ${angle_model} --points ${data}/angle_points_2d.csv
       --out ${cli_out}/model_field.csv
  EXIT_CODE 0 STDERR "roam field: 9 points, 0 faults, 0 inside obstacles, [1-9] outside the regions"
  OUTPUT ${cli_out}/model_field.csv OUTPUT_FIRST_LINE "x,y,vx,vy" OUTPUT_LINES 10
  FIXTURES_REQUIRED angle_model FIXTURES_SETUP model_field_plain)
roam_cli_test(field_model_obstacle
  ARGS field --model ${angle_model} --scene ${data}/angle_obstacle_2d.json
       --points ${data}/angle_points_2d.csv --out ${cli_out}/model_field_obstacle.csv
  EXIT_CODE 0 STDERR "roam field: 9 points, 0 faults"
  OUTPUT ${cli_out}/model_field_obstacle.csv OUTPUT_FIRST_LINE "x,y,vx,vy" OUTPUT_LINES 10
  DIFFERS_FROM ${cli_out}/model_field.csv
  FIXTURES_REQUIRED angle_model model_field_plain)
roam_cli_test(field_model_grid
  ARGS field --model ${angle_model} --grid -50,10,-10,50,5,4 --out ${cli_out}/model_grid.csv
  EXIT_CODE 0 STDERR "roam field: 20 points, 0 faults"
  OUTPUT ${cli_out}/model_grid.csv OUTPUT_FIRST_LINE "x,y,vx,vy" OUTPUT_LINES 21
  FIXTURES_REQUIRED angle_model)
roam_cli_test(field_model_3d_scene
  ARGS field --model ${angle_model} --scene ${scenes}/mixed_3d.json
       --points ${data}/angle_points_2d.csv --out ${cli_out}/never_written_model_3d.csv
  EXIT_CODE 2 STDERR "roam: error: .*mixed_3d.json: is a 3D scene but the model is 2D"
  OUTPUT ${cli_out}/never_written_model_3d.csv OUTPUT_KIND absent
  FIXTURES_REQUIRED angle_model)
roam_cli_test(field_model_schema_99
  ARGS field --model ${models}/angle_schema_99.json --points ${data}/angle_points_2d.csv
       --out ${cli_out}/never_written_schema.csv
  EXIT_CODE 2
  STDERR "^roam: error: .*angle_schema_99.json: schema_version: schema version 99 is not supported"
  OUTPUT ${cli_out}/never_written_schema.csv OUTPUT_KIND absent
  FIXTURES_REQUIRED corrupt_model)
roam_cli_test(field_model_and_method_without_scene
  ARGS field --model ${angle_model} --grid 0,1,0,1,2,2 --method none
       --out ${cli_out}/never_written_method_model.csv
  EXIT_CODE 2 STDERR "roam: error: --method: needs --scene"
  OUTPUT ${cli_out}/never_written_method_model.csv OUTPUT_KIND absent
  FIXTURES_REQUIRED angle_model)

# 3000 steps: 3001 rows (x_0 … x_3000) plus the header.
roam_cli_test(rollout_angle_demo1
  ARGS rollout --model ${angle_model} --from ${angle_demo1_start} --dt 0.01 --steps 3000
       --out ${cli_out}/rollout_angle.csv
  EXIT_CODE 0
  STDERR "roam rollout: 3001 rows .*final distance to the attractor [^ ]+ \\(within 1\\)"
  OUTPUT ${cli_out}/rollout_angle.csv OUTPUT_FIRST_LINE "t,x,y,vx,vy" OUTPUT_LINES 3002
  FIXTURES_REQUIRED angle_model)
roam_cli_test(rollout_angle_obstacle
  ARGS rollout --model ${angle_model} --scene ${data}/angle_obstacle_2d.json
       --from ${angle_demo1_start} --steps 3000 --out ${cli_out}/rollout_angle_obstacle.csv
  EXIT_CODE 0 STDERR "\\(within 1\\).* 0 inside obstacles"
  OUTPUT ${cli_out}/rollout_angle_obstacle.csv OUTPUT_FIRST_LINE "t,x,y,vx,vy" OUTPUT_LINES 3002
  DIFFERS_FROM ${cli_out}/rollout_angle.csv
  FIXTURES_REQUIRED angle_model)
set_tests_properties(cli_rollout_angle_obstacle PROPERTIES DEPENDS cli_rollout_angle_demo1)
roam_cli_test(rollout_scene
  ARGS rollout --scene ${scenes}/ellipse_box_2d.json --from -1,-1 --steps 5
       --out ${cli_out}/rollout_scene.csv
  EXIT_CODE 0 STDERR "roam rollout: 6 rows \\(5 steps"
  OUTPUT ${cli_out}/rollout_scene.csv OUTPUT_FIRST_LINE "t,x,y,vx,vy" OUTPUT_LINES 7)
roam_cli_test(rollout_scene_3d
  ARGS rollout --scene ${scenes}/mixed_3d.json --from 0,0,0 --steps 2
       --out ${cli_out}/rollout_scene_3d.csv
  EXIT_CODE 0
  OUTPUT ${cli_out}/rollout_scene_3d.csv OUTPUT_FIRST_LINE "t,x,y,z,vx,vy,vz" OUTPUT_LINES 4)
roam_cli_test(rollout_bad_from
  ARGS rollout --model ${angle_model} --from 1,2,3 --out ${cli_out}/never_written_rollout.csv
  EXIT_CODE 2 STDERR "^roam: error: --from: too many values \\(expected X,Y"
  OUTPUT ${cli_out}/never_written_rollout.csv OUTPUT_KIND absent
  FIXTURES_REQUIRED angle_model)
roam_cli_test(rollout_nonfinite_from
  ARGS rollout --model ${angle_model} --from 1,nan --out ${cli_out}/never_written_rollout.csv
  EXIT_CODE 2 STDERR "^roam: error: --from: Y must be finite"
  OUTPUT ${cli_out}/never_written_rollout.csv OUTPUT_KIND absent
  FIXTURES_REQUIRED angle_model)
roam_cli_test(rollout_bad_dt
  ARGS rollout --model ${angle_model} --from 1,2 --dt 0 --out ${cli_out}/never_written_rollout.csv
  EXIT_CODE 2 STDERR "^roam: error: --dt: must be a finite number > 0"
  OUTPUT ${cli_out}/never_written_rollout.csv OUTPUT_KIND absent
  FIXTURES_REQUIRED angle_model)
roam_cli_test(rollout_bad_steps
  ARGS rollout --scene ${scenes}/ellipse_2d.json --from 1,2 --steps 0
       --out ${cli_out}/never_written_rollout.csv
  EXIT_CODE 2 STDERR "^roam: error: --steps: must be 1 to"
  OUTPUT ${cli_out}/never_written_rollout.csv OUTPUT_KIND absent)

roam_cli_test(plot_model_lasa
  ARGS plot --model ${angle_model} --lasa ${lasa_dir}/Angle.mat --out ${cli_out}/angle_model.png
       --width 600 --height 450
  EXIT_CODE 0 OUTPUT ${cli_out}/angle_model.png OUTPUT_KIND png
  FIXTURES_REQUIRED angle_model)
roam_cli_test(plot_model_obstacle
  ARGS plot --model ${angle_model} --scene ${data}/angle_obstacle_2d.json
       --out ${cli_out}/angle_model_obstacle.png --width 400 --height 300
  EXIT_CODE 0 OUTPUT ${cli_out}/angle_model_obstacle.png OUTPUT_KIND png
  FIXTURES_REQUIRED angle_model)
roam_cli_test(plot_model_schema_99
  ARGS plot --model ${models}/angle_schema_99.json --out ${cli_out}/never_written_model.png
  EXIT_CODE 2 STDERR "roam: error: .*angle_schema_99.json: schema_version: "
  OUTPUT ${cli_out}/never_written_model.png OUTPUT_KIND absent
  FIXTURES_REQUIRED corrupt_model)

# ---- robot demonstrations (ds-opt, 3D, metres): learn --mat and learn-bench ------------------
# The four KUKA sets from $ROAM_DSOPT_DIR (cmake/RoamDsOptData.cmake); without them these tests
# fail saying so, as the LASA ones do.
roam_dsopt_missing(dsopt_missing SETS ${ROAM_DSOPT_KUKA_SETS})
if(dsopt_missing)
  message(WARNING "ds-opt dataset not found (${ROAM_DSOPT_DIR}; set ROAM_DSOPT_DIR): the "
                  "robot-demonstration CLI tests will fail")
  roam_dsopt_missing_test(cli_learn_mat_3d MISSING ${dsopt_missing} FIXTURES_SETUP dsopt_model)
  roam_dsopt_missing_test(cli_learn_bench_kuka MISSING ${dsopt_missing})
else()
  set(dsopt_model ${models}/cshape_top.json)
  roam_cli_test(learn_mat_3d
    ARGS learn --mat ${ROAM_DSOPT_DIR}/3D_Cshape_top.mat --demos 1,3,5,7,9,11 --out ${dsopt_model}
    EXIT_CODE 0
    STDERR "roam learn: 6 demonstrations, .* ends shifted to their mean \\(at most 0\\.0[0-9]+\\); attractor \\("
    OUTPUT ${dsopt_model} OUTPUT_KIND file
    FIXTURES_SETUP dsopt_model)
  # Same input and seed, same bytes, in 3D too.
  roam_cli_test(learn_mat_3d_again
    ARGS learn --mat ${ROAM_DSOPT_DIR}/3D_Cshape_top.mat --demos 1,3,5,7,9,11
         --out ${models}/cshape_top_again.json
    EXIT_CODE 0 OUTPUT ${models}/cshape_top_again.json OUTPUT_KIND file
    FIXTURES_SETUP dsopt_model_again)
  add_test(NAME cli_learn_mat_3d_same_bytes
           COMMAND ${CMAKE_COMMAND} -E compare_files ${dsopt_model} ${models}/cshape_top_again.json)
  set_tests_properties(cli_learn_mat_3d_same_bytes PROPERTIES
                       FIXTURES_REQUIRED "dsopt_model;dsopt_model_again")
  # From half a metre away, a rollout of the 3D model ends within 1 mm of the attractor (the
  # command's "within 1" is LASA's unit; metres need the distance itself).
  roam_cli_test(rollout_3d_model
    ARGS rollout --model ${dsopt_model} --from -0.2,-0.2,0.5 --dt 0.01 --steps 3000
         --out ${cli_out}/rollout_3d_model.csv
    EXIT_CODE 0 STDERR "final distance to the attractor ([0-9.]+e-[0-9]+|0\\.000[0-9]*) "
    OUTPUT ${cli_out}/rollout_3d_model.csv OUTPUT_FIRST_LINE "t,x,y,z,vx,vy,vz" OUTPUT_LINES 3002
    FIXTURES_REQUIRED dsopt_model)
  # The 3D picture: three orthographic views of the model, its demonstrations and rollouts.
  roam_cli_test(plot_3d_model
    ARGS plot --model ${dsopt_model} --mat ${ROAM_DSOPT_DIR}/3D_Cshape_top.mat --width 900 --height 320
         --out ${cli_out}/cshape_top_3d.png
    EXIT_CODE 0 OUTPUT ${cli_out}/cshape_top_3d.png OUTPUT_KIND png
    FIXTURES_REQUIRED dsopt_model)
  roam_cli_test(plot_3d_model_2d_demos
    ARGS plot --model ${dsopt_model} --mat ${ROAM_DSOPT_DIR}/2D_messy-snake.mat
         --out ${cli_out}/never_written_3d.png
    EXIT_CODE 2 STDERR "^roam: error: .*2D_messy-snake.mat: 2D demonstrations, but the model is 3D"
    OUTPUT ${cli_out}/never_written_3d.png OUTPUT_KIND absent
    FIXTURES_REQUIRED dsopt_model)
  # learn-bench on the four KUKA sets: "4 of 4" = every train, test and random start of every
  # set reaches 1 cm of its attractor. About a second in the release build.
  roam_cli_test(learn_bench_kuka
    ARGS learn-bench --data ${ROAM_DSOPT_DIR} --sets 3D_sink,3D_Cshape_top,3D-cube-pick,3D_viapoint_1
         --out ${cli_out}/learn_bench.csv
    EXIT_CODE 0 STDERR "roam learn-bench: wrote .*; 4 of 4 sets converge from every start"
    OUTPUT ${cli_out}/learn_bench.csv
    OUTPUT_FIRST_LINE "set,dimension,train_demos,test_demos,clusters,support_vectors,table_bytes_float,train_time_s,max_end_shift,rmse_train,rmse_test,edot_train,edot_test,dtwd_train,dtwd_test,train_starts,train_reached,test_starts,test_reached,random_starts,random_reached,all_converged,edot_test_bound,bound_neighbours"
    OUTPUT_LINES 5)
endif()
roam_cli_test(learn_bench_unknown_set
  ARGS learn-bench --data ${data} --sets nothing_here --out ${cli_out}/never_written_bench.csv
  EXIT_CODE 2 STDERR "^roam: error: --sets: no file .*nothing_here\\.mat"
  OUTPUT ${cli_out}/never_written_bench.csv OUTPUT_KIND absent)
roam_cli_test(learn_bench_no_mat_files
  ARGS learn-bench --data ${scenes} --out ${cli_out}/never_written_bench.csv
  EXIT_CODE 2 STDERR "^roam: error: --data: no \\.mat files in "
  OUTPUT ${cli_out}/never_written_bench.csv OUTPUT_KIND absent)

# ---- roam stream / roam drive-sim: bounded options, no silent opt-out (issue 14 items 4, 5) ---
# Refused at the command line, before any CAN interface is opened: the interface named here
# does not exist, so a check that is missing shows as a different error (the interface's).
if(ROAM_BUILD_PORT)
  set(stream_2d --iface roam-none0 --axis x=0 --axis y=1 --scene ${scenes}/ellipse_2d.json
                --turns-per-unit 0.01 --current-limit-a 10)
  set(stream_402 --iface roam-none0 --protocol cia402 --axis x=2 --axis y=3
                 --scene ${scenes}/ellipse_2d.json --turns-per-unit 0.01)
  # Every timeout and rate has an upper bound (docs/can.md S2): no int64(ms · 1000) overflow,
  # no check switched off by a huge value. OPTION|VALUE|the bound the message names.
  foreach(case
      "rate-hz|1e6|> 0 and <= 10000 Hz"
      "duration-s|1e300|>= 0 and <= 604800 s"
      "max-vel-turns-per-s|1e12|> 0 and <= 10000 turns/s"
      "max-accel-turns-per-s2|inf|> 0 and <= 1e\\+06 turns/s\\^2"
      "heartbeat-timeout-ms|1e300|> 0 and <= 10000 ms"
      "stale-ms|1e19|> 0 and <= 10000 ms"
      "feedback-timeout-ms|1e300|> 0 and <= 10000 ms"
      "setpoint-timeout-ms|1e300|> 0 and <= 10000 ms"
      "arm-timeout-ms|1e300|> 0 and <= 60000 ms"
      "drive-watchdog-ms|0|>= 1 and <= 10000 ms"
      "tx-failure-limit|2000000|>= 1 and <= 1e\\+06 refused sends")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 opt)
    list(GET case 1 value)
    list(GET case 2 bound)
    roam_cli_test(stream_bound_${opt}
      ARGS stream ${stream_2d} --${opt} ${value}
      EXIT_CODE 2 STDERR "^roam: error: --${opt}: must be a finite number ${bound} \\(got ")
  endforeach()
  foreach(case
      "sdo-timeout-ms|1e300|> 0 and <= 10000 ms"
      "drive-heartbeat-ms|6000|>= 1 and <= 5000 ms"
      "master-heartbeat-ms|0|>= 1 and <= 5000 ms"
      "master-heartbeat-timeout-ms|20000|>= 0 and <= 10000 ms"
      "rpdo-timeout-ms|65535|>= 0 and <= 10000 ms")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 opt)
    list(GET case 1 value)
    list(GET case 2 bound)
    roam_cli_test(stream_cia402_bound_${opt}
      ARGS stream ${stream_402} --${opt} ${value}
      EXIT_CODE 2 STDERR "^roam: error: --${opt}: must be a finite number ${bound} \\(got ")
  endforeach()
  # CiA 402 with both drive-side timeouts off: refused (S1) unless explicitly accepted, and then
  # a warning on every start (here followed by the missing interface's error).
  roam_cli_test(stream_cia402_no_drive_side_timeout_refused
    ARGS stream ${stream_402} --master-heartbeat-timeout-ms 0 --rpdo-timeout-ms 0
    EXIT_CODE 2
    STDERR "^roam: error: --master-heartbeat-timeout-ms 0 with --rpdo-timeout-ms 0: the drives would have no drive-side timeout.*--allow-no-drive-side-timeout")
  roam_cli_test(stream_cia402_no_drive_side_timeout_accepted
    ARGS stream ${stream_402} --master-heartbeat-timeout-ms 0 --rpdo-timeout-ms 0 --allow-no-drive-side-timeout
    EXIT_CODE 2
    STDERR "^roam stream: warning: --allow-no-drive-side-timeout: the drives have no drive-side timeout.*--iface roam-none0: cannot open the CAN interface")
  roam_cli_test(stream_cia402_one_drive_side_timeout_enough
    ARGS stream ${stream_402} --master-heartbeat-timeout-ms 0
    EXIT_CODE 2 STDERR "^roam: error: --iface roam-none0: cannot open the CAN interface")
  # ODrive: Set_Limits carries the current limit with the velocity limit, so it must be given.
  # --robot (one drive per joint): exclusive with --axis/--turns-per-unit; the robot file's
  # errors name its JSON path; its nodes fit the protocol; the field fits the arm.
  set(robots ${PROJECT_SOURCE_DIR}/examples/robots)
  set(stream_arm --iface roam-none0 --robot ${robots}/planar_3link.json --current-limit-a 10)
  roam_cli_test(stream_robot_and_axis
    ARGS stream ${stream_arm} --axis x=0 --axis y=1 --scene ${scenes}/arm_planar_2d.json
    EXIT_CODE 2 STDERR "^roam: error: roam stream: give --axis \\(one drive per task axis\\) or --robot")
  roam_cli_test(stream_robot_turns_per_unit
    ARGS stream ${stream_arm} --turns-per-unit 0.01 --scene ${scenes}/arm_planar_2d.json
    EXIT_CODE 2 STDERR "^roam: error: --turns-per-unit: not with --robot")
  roam_cli_test(stream_robot_dimension
    ARGS stream ${stream_arm} --scene ${scenes}/ellipsoid_3d.json
    EXIT_CODE 2 STDERR "ellipsoid_3d.json: is 3D but the arm of .*planar_3link.json has task dimension 2")
  roam_cli_test(stream_robot_bad_file
    ARGS stream --iface roam-none0 --robot ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_limits_robot.json --current-limit-a 10
         --scene ${scenes}/arm_planar_2d.json
    EXIT_CODE 2 STDERR "bad_limits_robot.json: joints\\[[0-9]\\]\\.limits")
  roam_cli_test(stream_robot_master_node
    ARGS stream --iface roam-none0 --protocol cia402 --robot ${robots}/planar_3link.json --scene ${scenes}/arm_planar_2d.json
    EXIT_CODE 2 STDERR "planar_3link.json: drives\\[0\\]\\.node: 1 is the master's own node ID")
  roam_cli_test(stream_robot_lookahead_axis
    ARGS stream ${stream_2d} --link-lookahead-s 0.2
    EXIT_CODE 2 STDERR "^roam: error: --link-lookahead-s: only with --robot")
  roam_cli_test(stream_robot_no_iface
    ARGS stream ${stream_arm} --scene ${scenes}/arm_planar_2d.json
    EXIT_CODE 2 STDERR "^roam: error: --iface roam-none0: cannot open the CAN interface")
  roam_cli_test(stream_odrive_current_limit_required
    ARGS stream --iface roam-none0 --axis x=0 --axis y=1 --scene ${scenes}/ellipse_2d.json --turns-per-unit 0.01
    EXIT_CODE 2 STDERR "^roam: error: --current-limit-a: required with --protocol odrive, 0 < A <= 1000")
  roam_cli_test(stream_odrive_current_limit_bound
    ARGS stream --iface roam-none0 --axis x=0 --axis y=1 --scene ${scenes}/ellipse_2d.json --turns-per-unit 0.01
         --current-limit-a 1e9
    EXIT_CODE 2 STDERR "^roam: error: --current-limit-a: required with --protocol odrive, 0 < A <= 1000")
  roam_cli_test(stream_odrive_no_drive_side_timeout_flag
    ARGS stream ${stream_2d} --allow-no-drive-side-timeout
    EXIT_CODE 2 STDERR "^roam: error: --allow-no-drive-side-timeout: only with --protocol cia402")
  # The --log destination is checked before the interface is opened and anything armed: found
  # only at the end, its error would replace the run's exit code (3 on a fault).
  # Stop signals that cannot be caught: a signal would end the process with the drives enabled,
  # so roam stream refuses to start (exit 2) before it opens the interface. The handlers'
  # installation is made to fail for real, by a seccomp filter on sigaction(SIGHUP).
  add_executable(deny_sigaction deny_sigaction.cpp)
  target_link_libraries(deny_sigaction PRIVATE roam_warnings)
  roam_cli_test(stream_stop_signals_not_installed
    WRAPPER $<TARGET_FILE:deny_sigaction> 1
    ARGS stream ${stream_2d}
    EXIT_CODE 2
    STDERR "^roam: error: roam stream: cannot install the stop signal handlers \\(SIGINT, SIGTERM, SIGHUP, SIGQUIT\\): Operation not permitted")
  roam_cli_test(stream_log_directory_missing
    ARGS stream ${stream_2d} --log ${cli_out}/no-such-directory/run.csv
    EXIT_CODE 2 STDERR "^roam: error: --log .*/no-such-directory/run.csv: directory .* does not exist")
  roam_cli_test(stream_log_is_a_directory
    ARGS stream ${stream_2d} --log ${cli_out}
    EXIT_CODE 2 STDERR "^roam: error: --log .*cli-out: is a directory")
  foreach(case
      "tick-ms|1e9|> 0 and <= 100 ms"
      "heartbeat-ms|1e300|> 0 and <= 10000 ms"
      "encoder-ms|1e300|> 0 and <= 10000 ms"
      "watchdog-timeout-ms|1e300|>= 0 and <= 10000 ms"
      "time-constant-ms|1e300|>= 0 and <= 10000 ms"
      "duration-s|1e300|>= 0 and <= 604800 s"
      "fault-after-s|1e300|>= 0 and <= 604800 s")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 opt)
    list(GET case 1 value)
    list(GET case 2 bound)
    roam_cli_test(drive_sim_bound_${opt}
      ARGS drive-sim --iface roam-none0 --node 0 --${opt} ${value}
      EXIT_CODE 2 STDERR "^roam: error: --${opt}: must be a finite number ${bound} \\(got ")
  endforeach()
  roam_cli_test(drive_sim_cia402_bound_sdo-delay-ms
    ARGS drive-sim --iface roam-none0 --protocol cia402 --node 2 --sdo-delay-ms 20000
    EXIT_CODE 2 STDERR "^roam: error: --sdo-delay-ms: must be a finite number >= 0 and <= 10000 ms \\(got ")
  roam_cli_test(drive_sim_odrive_sdo_delay
    ARGS drive-sim --iface roam-none0 --node 0 --sdo-delay-ms 10
    EXIT_CODE 2 STDERR "^roam: error: --sdo-delay-ms: only with --protocol cia402")

  # ---- roam record / drive-sim --play (issue 15 items 4, 5): bad options are exit 2, naming the
  # option, before the interface is opened (a missing check shows as the interface's error) ----
  set(robots ${PROJECT_SOURCE_DIR}/examples/robots)
  set(record_axes --iface roam-none0 --axis x=0 --axis y=1 --turns-per-unit 0.01)
  set(record_2d ${record_axes} --start-speed 3 --out ${cli_out}/never_recorded.csv)
  foreach(case
      "rate-hz|1e6|> 0 and <= 1000 Hz"
      "rest-speed|-1|>= 0 and <= 1e\\+06 task units/s"
      "rest-s|0|> 0 and <= 60 s"
      "speed-window-s|100|> 0 and <= 10 s"
      "min-demo-s|-1|>= 0 and <= 3600 s"
      "demos|-1|>= 0 and <= 100000 demonstrations"
      "duration-s|1e300|>= 0 and <= 604800 s"
      "heartbeat-timeout-ms|1e300|> 0 and <= 10000 ms"
      "feedback-timeout-ms|0|> 0 and <= 10000 ms"
      "startup-timeout-ms|1e9|> 0 and <= 60000 ms")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 opt)
    list(GET case 1 value)
    list(GET case 2 bound)
    roam_cli_test(record_bound_${opt}
      ARGS record ${record_2d} --${opt} ${value}
      EXIT_CODE 2 STDERR "^roam: error: --${opt}: must be a finite number ${bound} \\(got "
      OUTPUT ${cli_out}/never_recorded.csv OUTPUT_KIND absent)
  endforeach()
  roam_cli_test(record_bound_start-speed
    ARGS record ${record_axes} --out ${cli_out}/never_recorded.csv --start-speed 0
    EXIT_CODE 2 STDERR "^roam: error: --start-speed: must be a finite number > 0 and <= 1e\\+06 task units/s \\(got 0\\)")
  foreach(case
      "drive-heartbeat-ms|0|>= 1 and <= 5000 ms"
      "master-heartbeat-ms|6000|>= 1 and <= 5000 ms"
      "sdo-timeout-ms|1e300|> 0 and <= 10000 ms")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 opt)
    list(GET case 1 value)
    list(GET case 2 bound)
    roam_cli_test(record_cia402_bound_${opt}
      ARGS record --protocol cia402 --iface roam-none0 --axis x=2 --axis y=3 --turns-per-unit 0.01 --start-speed 3
           --out ${cli_out}/never_recorded.csv --${opt} ${value}
      EXIT_CODE 2 STDERR "^roam: error: --${opt}: must be a finite number ${bound} \\(got ")
  endforeach()
  # every check passed: the next error is the interface's (exit 2, nothing written)
  roam_cli_test(record_valid_options_reach_the_interface
    ARGS record ${record_2d}
    EXIT_CODE 2 STDERR "^roam: error: --iface roam-none0: cannot open the CAN interface"
    OUTPUT ${cli_out}/never_recorded.csv OUTPUT_KIND absent)
  roam_cli_test(record_robot_valid_options_reach_the_interface
    ARGS record --iface roam-none0 --robot ${robots}/planar_3link.json --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --iface roam-none0: cannot open the CAN interface")
  roam_cli_test(record_out_required
    ARGS record --iface roam-none0 --axis x=0 --axis y=1 --turns-per-unit 0.01 --start-speed 3
    EXIT_CODE 2 STDERR "--out is required")
  roam_cli_test(record_out_directory_missing
    ARGS record ${record_axes} --start-speed 3 --out ${cli_out}/no-such-directory/demos.csv
    EXIT_CODE 2 STDERR "^roam: error: --out .*/no-such-directory/demos.csv: directory .* does not exist")
  roam_cli_test(record_out_is_a_directory
    ARGS record ${record_axes} --start-speed 3 --out ${cli_out}
    EXIT_CODE 2 STDERR "^roam: error: --out .*cli-out: is a directory")
  roam_cli_test(record_turns_per_unit_required
    ARGS record --iface roam-none0 --axis x=0 --axis y=1 --start-speed 3 --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --turns-per-unit: required with --axis")
  roam_cli_test(record_start_speed_required_with_axes
    ARGS record --iface roam-none0 --axis x=0 --axis y=1 --turns-per-unit 0.01 --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --start-speed: required with --axis")
  roam_cli_test(record_one_axis
    ARGS record --iface roam-none0 --axis x=0 --turns-per-unit 0.01 --start-speed 3 --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --axis: give 2 or 3 axes \\(x=NODE, y=NODE\\[, z=NODE\\]\\), or --robot; got 1")
  roam_cli_test(record_axis_order
    ARGS record --iface roam-none0 --axis y=0 --axis x=1 --turns-per-unit 0.01 --start-speed 3 --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --axis: expected x=NODE with NODE 0..63, in the order x, y\\[, z\\] \\(got \"y=0\"\\)")
  roam_cli_test(record_axis_node_twice
    ARGS record --iface roam-none0 --axis x=4 --axis y=4 --turns-per-unit 0.01 --start-speed 3 --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --axis: node 4 used twice")
  roam_cli_test(record_axis_with_robot
    ARGS record --iface roam-none0 --robot ${robots}/planar_3link.json --axis x=0 --axis y=1 --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --axis: not with --robot")
  roam_cli_test(record_robot_bad_file
    ARGS record --iface roam-none0 --robot ${data}/bad_limits_robot.json --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: [^\n]*bad_limits_robot.json: joints\\[2\\]\\.limits\\.max: must be > limits\\.min")
  roam_cli_test(record_robot_nodes_of_the_protocol
    ARGS record --iface roam-none0 --protocol cia402 --robot ${data}/node0_robot.json --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: [^\n]*node0_robot.json: drives\\[0\\]\\.node: 0 is outside 1\\.\\.127 of cia402")
  roam_cli_test(record_robot_node_is_the_master
    ARGS record --iface roam-none0 --protocol cia402 --robot ${robots}/planar_3link.json --out ${cli_out}/never_recorded.csv
    EXIT_CODE 2 STDERR "^roam: error: --master-node: node 1 is both a drive and the master's own node ID \\(--master-node 1\\)")
  roam_cli_test(record_window_two_cycles
    ARGS record ${record_2d} --speed-window-s 0.015
    EXIT_CODE 2 STDERR "^roam: error: --speed-window-s: must span at least 2 cycles of --rate-hz")
  roam_cli_test(record_rest_speed_above_start
    ARGS record ${record_2d} --rest-speed 4
    EXIT_CODE 2 STDERR "^roam: error: --rest-speed: must be <= --start-speed")
  roam_cli_test(record_odrive_cia402_option
    ARGS record ${record_2d} --master-node 5
    EXIT_CODE 2 STDERR "^roam: error: --master-node: only with --protocol cia402")
  roam_cli_test(record_stop_signals_not_installed
    WRAPPER $<TARGET_FILE:deny_sigaction> 1
    ARGS record ${record_2d}
    EXIT_CODE 2
    STDERR "^roam: error: roam record: cannot install the stop signal handlers \\(SIGINT, SIGTERM, SIGHUP, SIGQUIT\\): Operation not permitted")

  set(play_2d ${data}/demos/walk_2d_vel.csv)
  roam_cli_test(drive_sim_play_axis_without_play
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --play-axis x=0
    EXIT_CODE 2 STDERR "^roam: error: --play-axis: only with --play")
  roam_cli_test(drive_sim_play_turns_per_unit_required
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --play ${play_2d} --play-axis x=0 --play-axis y=1
    EXIT_CODE 2 STDERR "^roam: error: --play-turns-per-unit: required with --play-axis")
  roam_cli_test(drive_sim_play_axes_of_the_file
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --node 2 --play ${play_2d} --play-turns-per-unit 0.01
         --play-axis x=0 --play-axis y=1 --play-axis z=2
    EXIT_CODE 2 STDERR "^roam: error: --play-axis: [^\n]*walk_2d_vel.csv holds 2D demonstrations, so give 2 axes")
  roam_cli_test(drive_sim_play_axis_not_a_node
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --play ${play_2d} --play-turns-per-unit 0.01
         --play-axis x=0 --play-axis y=7
    EXIT_CODE 2 STDERR "^roam: error: --play-axis: expected y=NODE with NODE one of the --node IDs")
  roam_cli_test(drive_sim_play_and_start_turns
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --play ${play_2d} --play-turns-per-unit 0.01
         --play-axis x=0 --play-axis y=1 --start-turns 1=0.5
    EXIT_CODE 2 STDERR "^roam: error: --start-turns: node 1 is played")
  roam_cli_test(drive_sim_play_bad_file
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --play ${data}/bad_row_2d.csv --play-turns-per-unit 0.01
         --play-axis x=0 --play-axis y=1
    EXIT_CODE 2 STDERR "^roam: error: [^\n]*bad_row_2d.csv:1: header must be")
  roam_cli_test(drive_sim_play_pause_bound
    ARGS drive-sim --iface roam-none0 --node 0 --node 1 --play ${play_2d} --play-turns-per-unit 0.01
         --play-axis x=0 --play-axis y=1 --play-pause-s -1
    EXIT_CODE 2 STDERR "^roam: error: --play-pause-s: must be a finite number >= 0 and <= 3600 s")
  roam_cli_test(drive_sim_play_valid_options_reach_the_interface
    ARGS drive-sim --iface roam-none0 --protocol cia402 --node 2 --node 3 --play ${play_2d} --play-turns-per-unit 0.01
         --play-axis x=2 --play-axis y=3
    EXIT_CODE 2 STDERR "^roam: error: --iface roam-none0: cannot open the CAN interface")
  roam_cli_test(drive_sim_robot_and_node
    ARGS drive-sim --iface roam-none0 --robot ${robots}/planar_3link.json --node 1
    EXIT_CODE 2 STDERR "^roam: error: --node: not with --robot")
  roam_cli_test(drive_sim_scene_without_robot
    ARGS drive-sim --iface roam-none0 --node 0 --scene ${scenes}/ellipse_2d.json
    EXIT_CODE 2 STDERR "^roam: error: --scene: only with --robot")
  roam_cli_test(drive_sim_robot_scene_dimension
    ARGS drive-sim --iface roam-none0 --robot ${robots}/planar_3link.json --scene ${scenes}/mixed_3d.json
    EXIT_CODE 2 STDERR "^roam: error: --scene [^\n]*mixed_3d.json: a 3D scene for a robot of task dimension 2")
  roam_cli_test(drive_sim_robot_play_dimension
    ARGS drive-sim --iface roam-none0 --robot ${robots}/planar_3link.json --play ${data}/demos/reach_3d.csv
    EXIT_CODE 2 STDERR "^roam: error: --play [^\n]*reach_3d.csv: 3D demonstrations for a robot of task dimension 2")
  roam_cli_test(drive_sim_robot_play_axis
    ARGS drive-sim --iface roam-none0 --robot ${robots}/planar_3link.json --play ${play_2d} --play-axis x=1
    EXIT_CODE 2 STDERR "^roam: error: --play-axis: not with --robot")
  roam_cli_test(drive_sim_robot_valid_options_reach_the_interface
    ARGS drive-sim --iface roam-none0 --robot ${robots}/planar_3link.json --scene ${scenes}/ellipse_2d.json --play ${play_2d}
    EXIT_CODE 2 STDERR "^roam: error: --iface roam-none0: cannot open the CAN interface")
endif()
