# ctest -P script of roam_dsopt_missing_test (RoamDsOptData.cmake): the test needs the ds-opt
# dataset, which was not found when the build was configured. Always fails, saying so.
message(FATAL_ERROR
  "this test needs the ds-opt dataset, which was not found when the build was configured: "
  "${FIRST} is missing. Set ROAM_DSOPT_DIR to the directory of its .mat files (default: "
  "../shared/datasets/ds-opt next to the checkout) and configure again (cmake --preset release).")
