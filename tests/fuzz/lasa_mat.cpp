// fuzz target lasa_mat — roam_host::load_lasa (LASA .mat files through libmatio and zlib) on any
// bytes, written to a temporary file (on disk: HDF5 opens v7.3 files by resolved path). Asserts:
//  * it returns demonstrations or throws roam_host::InputError naming the file; nothing else
//    (no other exception type, no crash, UB or leak — libmatio and zlib run inside it, so damaged
//    files must be caught before they reach code that trusts them);
//  * loaded demonstrations are well-formed: dimension 2, at least one demo, each with ≥ 2
//    samples, positions and velocities of 2 per sample, every number finite, t strictly
//    increasing, and an end position of 2 numbers;
//  * subsampling by 2 (first demo only) keeps samples 0, 2, 4, … of the full load.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static roam_fuzz::MemoryFile file(/*on_disk=*/true);
  const std::string& path = file.write(data, size);
  roam_host::DemonstrationSet all;
  try {
    all = roam_host::load_lasa(path, {}, 1);
  } catch (const roam_host::InputError& e) {
    ROAM_FUZZ_CHECK(std::string_view(e.what()).rfind(path, 0) == 0,
                    std::string("an InputError that does not name the file: ") + e.what());
    return 0;
  }
  check_set(all);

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
