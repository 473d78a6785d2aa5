# Host-tool tests: the scene and CSV loaders, streamlines and the PNG writer (doctest), and the
# `roam` command itself run as ctest entries through run_cli.cmake.
add_executable(roam-host-tests
  test_main.cpp
  test_csv_io.cpp
  test_metrics.cpp
  test_plot.cpp
  test_scene_io.cpp)
target_link_libraries(roam-host-tests PRIVATE roam_host roam_example_scenes doctest::doctest
                                              roam_warnings)
target_compile_definitions(roam-host-tests PRIVATE ROAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME host_tools COMMAND roam-host-tests)

# ---- the command line: exit codes, messages, and what lands on disk ------------------------
# run_cli.cmake runs `roam` with ARGS (separated by "|", as ";" would split the argument) and
# fails the test on the wrong exit code, a missing stderr pattern, or a wrong output file.
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
set(scenes ${PROJECT_SOURCE_DIR}/examples/scenes)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
file(MAKE_DIRECTORY ${cli_out})

function(roam_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "EXIT_CODE;STDERR;OUTPUT;OUTPUT_FIRST_LINE;OUTPUT_LINES;OUTPUT_KIND" "ARGS")
  list(JOIN arg_ARGS "|" joined)
  add_test(NAME cli_${name}
           COMMAND ${CMAKE_COMMAND}
                   -DROAM=$<TARGET_FILE:roam>
                   "-DARGS=${joined}"
                   -DEXIT_CODE=${arg_EXIT_CODE}
                   "-DSTDERR=${arg_STDERR}"
                   -DOUTPUT=${arg_OUTPUT}
                   "-DOUTPUT_FIRST_LINE=${arg_OUTPUT_FIRST_LINE}"
                   -DOUTPUT_LINES=${arg_OUTPUT_LINES}
                   -DOUTPUT_KIND=${arg_OUTPUT_KIND}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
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
roam_cli_test(help
  ARGS --help
  EXIT_CODE 0)
