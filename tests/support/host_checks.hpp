// host_checks.hpp — what the host-tool tests share: the message of the InputError a call
// throws, substring checks, file bytes, scratch directories and the LASA dataset's place.
// Include after <doctest/doctest.h>; needs ROAM_SOURCE_DIR (the checkout) defined.
#ifndef ROAM_TESTS_HOST_CHECKS_HPP_INCLUDED
#define ROAM_TESTS_HOST_CHECKS_HPP_INCLUDED

#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "roam_schema/errors.hpp"

namespace roam_test {

namespace fs = std::filesystem;

/// The message of the InputError that `f` throws; fails the test case if it throws none.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const roam_host::InputError& e) {
    return e.what();
  }
  FAIL_CHECK("no InputError thrown");
  return "";
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The whole file as bytes ("" if it cannot be read).
inline std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A fresh, empty directory for one test case (per process: test programs may run in parallel).
inline fs::path scratch_directory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("roam-host-tests-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The LASA dataset, which is not part of the repository (its terms forbid redistribution):
/// $ROAM_LASA_DIR, else next to the checkout. Missing data is a failure, not a skip.
inline fs::path lasa_dir() {
  const char* env = std::getenv("ROAM_LASA_DIR");
  const fs::path dir = env != nullptr && *env != '\0'
                           ? fs::path(env)
                           : fs::path(ROAM_SOURCE_DIR) / ".." / "shared" / "datasets" / "lasa";
  if (!fs::is_regular_file(dir / "Angle.mat")) {
    FAIL("LASA dataset not found at " << dir.string()
                                      << " (set ROAM_LASA_DIR to the directory of Angle.mat, …; "
                                         "scripts/fetch-lasa.sh DIR fetches it)");
  }
  return dir;
}

// The ds-opt robot demonstrations (3D KUKA sets): $ROAM_DSOPT_DIR, else ../shared/datasets/ds-opt
// beside the checkout. Missing is a failure, like the LASA dataset, never a skip.
inline fs::path ds_opt_dir() {
  const char* env = std::getenv("ROAM_DSOPT_DIR");
  const fs::path dir = env != nullptr && *env != '\0'
                           ? fs::path(env)
                           : fs::path(ROAM_SOURCE_DIR) / ".." / "shared" / "datasets" / "ds-opt";
  if (!fs::is_regular_file(dir / "3D_sink.mat")) {
    FAIL("ds-opt dataset not found at " << dir.string()
                                        << " (set ROAM_DSOPT_DIR to the directory of 3D_sink.mat, …)");
  }
  return dir;
}

}  // namespace roam_test

#endif  // ROAM_TESTS_HOST_CHECKS_HPP_INCLUDED
