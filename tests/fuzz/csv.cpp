// fuzz target csv — the CSV readers on any bytes: roam_host::parse_points_csv and the streaming
// roam_host::for_each_point (2D and 3D, the `--points` files) and roam_host::parse_demonstration_csv (subsample 1 and 3, `roam learn
// --csv`). Asserts:
//  * each returns its table or throws roam_host::InputError naming the source; nothing else;
//  * points: `dimension` columns, a whole number of rows, every value finite; the streaming
//    reader gives the same points;
//  * demonstrations: dimension 2 or 3, ≥ 1 demo, each with ≥ 2 samples, positions and
//    velocities of `dimension` per sample, every number finite, t strictly increasing, an end
//    position of `dimension` numbers; subsampling by 3 keeps samples 0, 3, 6, … of each demo.
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"

namespace {

void expect_named(const roam_host::InputError& e) {
  ROAM_FUZZ_CHECK(std::string_view(e.what()).rfind("fuzz.csv", 0) == 0,
                  std::string("an InputError that does not name the file: ") + e.what());
}

void points(const std::string& text, int dimension) {
  std::istringstream in(text);
  roam_host::NumberTable table;
  try {
    table = roam_host::parse_points_csv(in, "fuzz.csv", dimension);
  } catch (const roam_host::InputError& e) {
    expect_named(e);
    return;
  }
  ROAM_FUZZ_CHECK(table.columns == dimension, "points: wrong column count");
  // The streaming reader (roam field --points) sees the same points, one row at a time.
  {
    std::istringstream stream(text);
    std::vector<double> streamed;
    const std::size_t count = roam_host::for_each_point(
        stream, "fuzz.csv", dimension,
        [&](const double* p) { streamed.insert(streamed.end(), p, p + dimension); });
    ROAM_FUZZ_CHECK(count == table.rows() && streamed == table.values,
                    "points: for_each_point differs from parse_points_csv");
  }
  ROAM_FUZZ_CHECK(table.values.size() % std::size_t(dimension) == 0, "points: partial row");
  ROAM_FUZZ_CHECK(roam_fuzz::finite_vector(table.values.data(), int(table.values.size())),
                  "points: a non-finite value");
  // The writer's output (%.17g) reads back to the same numbers.
  const std::vector<std::string> header =
      dimension == 2 ? std::vector<std::string>{"x", "y"} : std::vector<std::string>{"x", "y", "z"};
  std::istringstream again(roam_host::format_csv(header, table));
  const roam_host::NumberTable back = roam_host::parse_points_csv(again, "again.csv", dimension);
  ROAM_FUZZ_CHECK(back.values == table.values, "points: format_csv does not read back exactly");
}

void check_demos(const roam_host::DemonstrationSet& set) {
  ROAM_FUZZ_CHECK(set.dimension == 2 || set.dimension == 3, "demos: dimension");
  ROAM_FUZZ_CHECK(!set.demos.empty(), "demos: none and no error");
  const auto dim = std::size_t(set.dimension);
  for (const roam_host::Demonstration& d : set.demos) {
    const std::size_t n = d.size();
    ROAM_FUZZ_CHECK(n >= 2, "demos: fewer than 2 samples");
    ROAM_FUZZ_CHECK(d.position.size() == dim * n && d.velocity.size() == dim * n,
                    "demos: sizes do not match the sample count");
    ROAM_FUZZ_CHECK(d.end_position.size() == dim, "demos: end position");
    ROAM_FUZZ_CHECK(roam_fuzz::finite_vector(d.t.data(), int(n)) &&
                        roam_fuzz::finite_vector(d.position.data(), int(dim * n)) &&
                        roam_fuzz::finite_vector(d.velocity.data(), int(dim * n)),
                    "demos: a non-finite number");
    for (std::size_t k = 1; k < n; ++k) ROAM_FUZZ_CHECK(d.t[k] > d.t[k - 1], "demos: t not increasing");
  }
  (void)set.hash();
}

void demonstrations(const std::string& text) {
  roam_host::DemonstrationSet all;
  {
    std::istringstream in(text);
    try {
      all = roam_host::parse_demonstration_csv(in, "fuzz.csv", 1);
    } catch (const roam_host::InputError& e) {
      expect_named(e);
      return;
    }
  }
  check_demos(all);
  std::istringstream in(text);
  roam_host::DemonstrationSet third;
  try {
    third = roam_host::parse_demonstration_csv(in, "fuzz.csv", 3);
  } catch (const roam_host::InputError& e) {
    expect_named(e);
    bool short_demo = false;  // only a demo of 2 or 3 samples (1 kept) can fail now
    for (const auto& d : all.demos) short_demo = short_demo || d.size() <= 3;
    ROAM_FUZZ_CHECK(short_demo, std::string("subsample 3 failed: ") + e.what());
    return;
  }
  check_demos(third);
  ROAM_FUZZ_CHECK(third.demos.size() == all.demos.size(), "subsampling changed the demo count");
  const auto dim = std::size_t(all.dimension);
  for (std::size_t i = 0; i < all.demos.size(); ++i) {
    const auto& a = all.demos[i];
    const auto& s = third.demos[i];
    ROAM_FUZZ_CHECK(s.size() == (a.size() + 2) / 3, "subsampled count");
    for (std::size_t k = 0; k < s.size(); ++k) {
      ROAM_FUZZ_CHECK(s.t[k] == a.t[3 * k], "subsampled t");
      for (std::size_t d = 0; d < dim; ++d) {
        ROAM_FUZZ_CHECK(s.position[k * dim + d] == a.position[3 * k * dim + d] &&
                            s.velocity[k * dim + d] == a.velocity[3 * k * dim + d],
                        "subsampling does not keep every third sample");
      }
    }
    ROAM_FUZZ_CHECK(s.end_position == a.end_position, "subsampling moved the end position");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  points(text, 2);
  points(text, 3);
  demonstrations(text);
  return 0;
}
