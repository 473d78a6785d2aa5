// fuzz target lasa_mat — roam_host::load_lasa (LASA .mat files through libmatio and zlib) and
// roam_host::load_mat (either layout, LASA or ds-opt's cell array `data`, detected by content,
// ends aligned) on any bytes, written to a temporary file (on disk: HDF5 opens v7.3 files by
// resolved path). Asserts:
//  * it returns demonstrations or throws roam_host::InputError naming the file; nothing else
//    (no other exception type, no crash, UB or leak — libmatio and zlib run inside it, so damaged
//    files must be caught before they reach code that trusts them);
//  * loaded demonstrations are well-formed: dimension 2, at least one demo, each with ≥ 2
//    samples, positions and velocities of 2 per sample, every number finite, t strictly
//    increasing, and an end position of 2 numbers;
//  * subsampling by 2 (first demo only) keeps samples 0, 2, 4, … of the full load;
//  * load_mat: the same InputError-or-result contract in 2D or 3D, every demonstration ending
//    at one point afterwards, the shifts (if any) one finite D-vector per demonstration, and a
//    file load_lasa reads gives load_mat the same demonstrations' sample counts.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/errors.hpp"

namespace {

void check_set(const roam_host::DemonstrationSet& set) {
  ROAM_FUZZ_CHECK(set.dimension == 2, "LASA demonstrations are 2D");
  ROAM_FUZZ_CHECK(!set.demos.empty(), "no demonstrations and no error");
  for (const roam_host::Demonstration& d : set.demos) {
    const std::size_t n = d.size();
    ROAM_FUZZ_CHECK(n >= 2, "a demonstration with fewer than 2 samples");
    ROAM_FUZZ_CHECK(d.position.size() == 2 * n && d.velocity.size() == 2 * n,
                    "positions or velocities do not match the sample count");
    ROAM_FUZZ_CHECK(d.end_position.size() == 2, "end position not 2D");
    ROAM_FUZZ_CHECK(roam_fuzz::finite_vector(d.t.data(), int(n)) &&
                        roam_fuzz::finite_vector(d.position.data(), int(2 * n)) &&
                        roam_fuzz::finite_vector(d.velocity.data(), int(2 * n)) &&
                        roam_fuzz::finite_vector(d.end_position.data(), 2),
                    "a non-finite number in loaded demonstrations");
    for (std::size_t k = 1; k < n; ++k) ROAM_FUZZ_CHECK(d.t[k] > d.t[k - 1], "t not increasing");
  }
  (void)set.hash();
}

// load_mat on the file; returns the sample counts of what it loaded (empty: an InputError).
std::vector<std::size_t> check_load_mat(const std::string& path) {
  roam_host::DemonstrationSet set;
  try {
    set = roam_host::load_mat(path, {}, 1);
  } catch (const roam_host::InputError& e) {
    ROAM_FUZZ_CHECK(std::string_view(e.what()).rfind(path, 0) == 0,
                    std::string("load_mat: an InputError that does not name the file: ") + e.what());
    return {};
  }
  const int dim = set.dimension;
  ROAM_FUZZ_CHECK(dim == 2 || dim == 3, "load_mat: not 2D or 3D");
  ROAM_FUZZ_CHECK(!set.demos.empty(), "load_mat: no demonstrations and no error");
  std::vector<std::size_t> counts;
  for (const roam_host::Demonstration& d : set.demos) {
    const std::size_t n = d.size();
    const auto dn = std::size_t(dim) * n;
    ROAM_FUZZ_CHECK(n >= 2 && d.position.size() == dn && d.velocity.size() == dn &&
                        d.end_position.size() == std::size_t(dim),
                    "load_mat: a malformed demonstration");
    ROAM_FUZZ_CHECK(roam_fuzz::finite_vector(d.position.data(), int(dn)) &&
                        roam_fuzz::finite_vector(d.velocity.data(), int(dn)),
                    "load_mat: a non-finite number");
    ROAM_FUZZ_CHECK(d.end_position == set.demos.front().end_position, "load_mat: ends not aligned");
    for (std::size_t k = 1; k < n; ++k) ROAM_FUZZ_CHECK(d.t[k] > d.t[k - 1], "load_mat: t not increasing");
    counts.push_back(n);
  }
  ROAM_FUZZ_CHECK(set.end_shift.empty() || set.end_shift.size() == std::size_t(dim) * set.demos.size(),
                  "load_mat: shifts not one per demonstration");
  ROAM_FUZZ_CHECK(roam_fuzz::finite_vector(set.end_shift.data(), int(set.end_shift.size())),
                  "load_mat: a non-finite shift");
  (void)set.hash();
  return counts;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static roam_fuzz::MemoryFile file(/*on_disk=*/true);
  const std::string& path = file.write(data, size);
  const std::vector<std::size_t> mat_counts = check_load_mat(path);
  roam_host::DemonstrationSet all;
  try {
    all = roam_host::load_lasa(path, {}, 1);
  } catch (const roam_host::InputError& e) {
    ROAM_FUZZ_CHECK(std::string_view(e.what()).rfind(path, 0) == 0,
                    std::string("an InputError that does not name the file: ") + e.what());
    return 0;
  }
  check_set(all);
  std::vector<std::size_t> lasa_counts;
  for (const roam_host::Demonstration& d : all.demos) lasa_counts.push_back(d.size());
  ROAM_FUZZ_CHECK(mat_counts == lasa_counts, "load_mat and load_lasa disagree on a LASA file");

  const roam_host::Demonstration& first = all.demos.front();
  roam_host::DemonstrationSet half;
  try {
    half = roam_host::load_lasa(path, {1}, 2);
  } catch (const roam_host::InputError& e) {
    // Only a demo too short to leave 2 samples may fail now.
    ROAM_FUZZ_CHECK(first.size() < 3, std::string("subsampled load failed: ") + e.what());
    return 0;
  }
  check_set(half);
  ROAM_FUZZ_CHECK(half.demos.size() == 1, "--demos 1 gave more than one demo");
  const roam_host::Demonstration& h = half.demos.front();
  ROAM_FUZZ_CHECK(h.size() == (first.size() + 1) / 2, "subsampled count");
  for (std::size_t k = 0; k < h.size(); ++k) {
    ROAM_FUZZ_CHECK(h.t[k] == first.t[2 * k] && h.position[2 * k] == first.position[4 * k] &&
                        h.velocity[2 * k + 1] == first.velocity[4 * k + 1],
                    "subsampling does not keep every second sample");
  }
  ROAM_FUZZ_CHECK(h.end_position == first.end_position, "subsampling moved the end position");
  return 0;
}
