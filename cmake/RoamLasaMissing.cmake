# ctest -P script of roam_lasa_missing_test (RoamLasaModels.cmake): the test needs the LASA
# dataset, which was not found when the build was configured. Always fails, saying so.
message(FATAL_ERROR
  "this test needs the LASA dataset, which was not found when the build was configured: "
  "${FIRST} is missing (${COUNT} file(s) in all). Set ROAM_LASA_DIR to the directory of the "
  "30 .mat files (scripts/fetch-lasa.sh DIR fetches them; default: ../shared/datasets/lasa "
  "next to the checkout) and configure again (cmake --preset release).")
