// Demonstrations in: the LASA handwriting .mat files (the real dataset, damaged copies of it and
// small MAT-files written here with libmatio) and CSV files; every error names the file and the
// place.
#include <doctest/doctest.h>
#include <matio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "host_checks.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/errors.hpp"

namespace fs = std::filesystem;
using roam_host::Demonstration;
using roam_host::DemonstrationSet;
using roam_host::InputError;

using namespace roam_test;  // host_checks.hpp: error_of, contains, read_bytes, …

namespace {

// ---- helpers -----------------------------------------------------------------------------------

std::string lasa_file(const std::string& name) { return (lasa_dir() / name).string(); }

const fs::path kDataDir = fs::path(ROAM_SOURCE_DIR) / "tests" / "host_tools" / "data" / "demos";

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out << bytes;
  REQUIRE(out.good());
}

// Sample k of a [n][dim] row-major array.
double at(const std::vector<double>& values, std::size_t k, std::size_t d, std::size_t dim = 2) {
  return values[k * dim + d];
}

// ---- MAT-files written at test time ------------------------------------------------------------

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct MatVarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatVar = std::unique_ptr<matvar_t, MatVarFreer>;

// A double matrix variable (column-major data, copied by libmatio).
MatVar double_var(const char* name, std::size_t rows, std::size_t columns,
                  std::vector<double> data) {
  REQUIRE(data.size() == rows * columns);
  size_t dims[2] = {rows, columns};
  return MatVar{Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0)};
}

// The fields of one demos{i}; rows 0 leaves a field out.
struct FakeDemo {
  std::size_t pos_rows = 2, pos_columns = 0;
  std::vector<double> pos;
  std::size_t vel_rows = 2, vel_columns = 0;
  std::vector<double> vel;
  std::size_t t_columns = 0;
  std::vector<double> t;
};

// n samples on a line towards the origin: pos(:,k) = (n-1-k)·(1, 2), t = k/2, vel = forward
// differences over dt = 0.5, last zero — like a LASA demo.
FakeDemo line_demo(std::size_t n) {
  FakeDemo demo;
  demo.pos_columns = demo.vel_columns = demo.t_columns = n;
  for (std::size_t k = 0; k < n; ++k) {
    const auto s = static_cast<double>(n - 1 - k);
    // push_back, not insert({…}): GCC 12 at -O3 warns falsely (stringop-overflow) on the latter.
    demo.pos.push_back(s);
    demo.pos.push_back(2.0 * s);
    const bool last = k + 1 == n;
    demo.vel.push_back(last ? 0.0 : -2.0);
    demo.vel.push_back(last ? 0.0 : -4.0);
    demo.t.push_back(0.5 * static_cast<double>(k));
  }
  return demo;
}

MatVar struct_of(const FakeDemo& demo) {
  std::vector<const char*> fields;  // NULL-terminated, as libmatio wants it
  if (demo.pos_rows > 0) fields.push_back("pos");
  if (demo.t_columns > 0) fields.push_back("t");
  if (demo.vel_rows > 0) fields.push_back("vel");
  fields.push_back(nullptr);
  const size_t dims[2] = {1, 1};
  MatVar s{Mat_VarCreateStruct2(nullptr, 2, dims, fields.data())};
  REQUIRE(s);
  const auto set = [&](const char* name, MatVar value) {
    REQUIRE(value);
    Mat_VarSetStructFieldByName(s.get(), name, 0, value.release());  // the struct owns it now
  };
  if (demo.pos_rows > 0) set("pos", double_var("pos", demo.pos_rows, demo.pos_columns, demo.pos));
  if (demo.t_columns > 0) set("t", double_var("t", 1, demo.t_columns, demo.t));
  if (demo.vel_rows > 0) set("vel", double_var("vel", demo.vel_rows, demo.vel_columns, demo.vel));
  return s;
}

MatVar demos_cell(const std::vector<FakeDemo>& demos) {
  size_t dims[2] = {1, demos.size()};
  MatVar cell{Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)};
  REQUIRE(cell);
  for (std::size_t i = 0; i < demos.size(); ++i) {
    Mat_VarSetCell(cell.get(), static_cast<int>(i), struct_of(demos[i]).release());
  }
  return cell;
}

// A MAT v5 file holding `variables`, zlib-compressed like MATLAB's default or not at all.
void write_mat(const fs::path& file, std::vector<MatVar> variables,
               matio_compression compression = MAT_COMPRESSION_ZLIB) {
  const std::unique_ptr<mat_t, MatCloser> mat{
      Mat_CreateVer(file.string().c_str(), nullptr, MAT_FT_MAT5)};
  REQUIRE(mat);
  for (const MatVar& var : variables) {
    REQUIRE(var);
    REQUIRE(Mat_VarWrite(mat.get(), var.get(), compression) == 0);
  }
}

MatVar dt_var() { return double_var("dt", 1, 1, {0.5}); }

void write_lasa_like(const fs::path& file, const std::vector<FakeDemo>& demos) {
  std::vector<MatVar> variables;
  variables.push_back(dt_var());
  variables.push_back(demos_cell(demos));
  write_mat(file, std::move(variables));
}

// The hash as documented in demonstrations.hpp, written out byte by byte.
std::uint64_t reference_hash(const DemonstrationSet& set) {
  std::vector<unsigned char> bytes;
  const auto u64 = [&](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  const auto doubles = [&](const std::vector<double>& values) {
    for (double v : values) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      u64(bits);
    }
  };
  u64(static_cast<std::uint64_t>(set.dimension));
  u64(set.demos.size());
  for (const Demonstration& demo : set.demos) {
    u64(demo.size());
    doubles(demo.t);
    doubles(demo.position);
    doubles(demo.velocity);
  }
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char b : bytes) {
    hash ^= b;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

bool same_demo(const Demonstration& a, const Demonstration& b) {
  return a.t == b.t && a.position == b.position && a.velocity == b.velocity;
}

}  // namespace

// ---- the real LASA files -----------------------------------------------------------------------

TEST_CASE("LASA: Angle.mat and Snake.mat hold 7 demos of 1000 samples ending at the origin") {
  // Snake.mat stores its variables as demos, dt; Angle.mat as dt, demos.
  for (const std::string name : {"Angle.mat", "Snake.mat"}) {
    CAPTURE(name);
    const std::string path = lasa_file(name);
    const DemonstrationSet set = roam_host::load_lasa(path, {}, 1);
    CHECK(set.source == path);
    CHECK(set.dimension == 2);
    REQUIRE(set.demos.size() == 7);
    for (const Demonstration& demo : set.demos) {
      REQUIRE(demo.size() == 1000);
      REQUIRE(demo.position.size() == 2000);
      REQUIRE(demo.velocity.size() == 2000);
      // The data ends exactly at (0, 0), velocity exactly 0 there; the tolerance is the brief's.
      CHECK(std::fabs(at(demo.position, 999, 0)) <= 1e-9);
      CHECK(std::fabs(at(demo.position, 999, 1)) <= 1e-9);
      CHECK(at(demo.velocity, 999, 0) == 0.0);
      CHECK(at(demo.velocity, 999, 1) == 0.0);
      CHECK(demo.t[0] == 0.0);
      // vel is the forward difference over the demo's own dt (the spacing of t). It is not
      // bit-identical to our recomputation: the worst relative difference is ~3e-12.
      const double dt = demo.t[1] - demo.t[0];
      CHECK(dt > 0.001);
      CHECK(dt < 0.01);
      for (std::size_t k : {0u, 1u, 250u, 777u, 998u}) {
        for (std::size_t d = 0; d < 2; ++d) {
          const double expected = (at(demo.position, k + 1, d) - at(demo.position, k, d)) / dt;
          CHECK(at(demo.velocity, k, d) == doctest::Approx(expected).epsilon(1e-9).scale(1.0));
        }
      }
    }
  }
}

TEST_CASE("LASA: subsampling keeps samples 0, s, 2s, … of positions, velocities and times") {
  const std::string path = lasa_file("Angle.mat");
  const DemonstrationSet full = roam_host::load_lasa(path, {}, 1);
  const DemonstrationSet half = roam_host::load_lasa(path, {}, 2);
  REQUIRE(half.demos.size() == 7);
  for (std::size_t i = 0; i < 7; ++i) {
    const Demonstration& a = full.demos[i];
    const Demonstration& b = half.demos[i];
    REQUIRE(b.size() == 500);
    for (std::size_t j = 0; j < 500; ++j) {
      CHECK(b.t[j] == a.t[2 * j]);
      for (std::size_t d = 0; d < 2; ++d) {
        CHECK(at(b.position, j, d) == at(a.position, 2 * j, d));
        CHECK(at(b.velocity, j, d) == at(a.velocity, 2 * j, d));  // the dataset's own, not redone
      }
    }
    // Starting at the first sample drops the last one — the target — when 999 is no multiple
    // of s: the last kept sample is 998, short of (0, 0).
    CHECK(std::hypot(at(b.position, 499, 0), at(b.position, 499, 1)) > 0.0);
  }
  // With s = 3, 999 = 3·333 is kept: 334 samples, the last at the origin.
  const DemonstrationSet third = roam_host::load_lasa(path, {}, 3);
  for (const Demonstration& demo : third.demos) {
    REQUIRE(demo.size() == 334);
    CHECK(at(demo.position, 333, 0) == 0.0);
    CHECK(at(demo.position, 333, 1) == 0.0);
  }
  // 1000 samples leave 2 at s = 999 (samples 0 and 999) and 1 at s = 1000.
  CHECK(roam_host::load_lasa(path, {1}, 999).demos[0].size() == 2);
  const std::string error = error_of([&] { (void)roam_host::load_lasa(path, {}, 1000); });
  CHECK(contains(error, path + ": demos{1}: 1000 samples, subsampled by 1000, leave 1"));
}

TEST_CASE("LASA: --demos picks demos by their 1-based number, in the order given") {
  const std::string path = lasa_file("Snake.mat");
  const DemonstrationSet full = roam_host::load_lasa(path, {}, 1);
  const DemonstrationSet picked =
      roam_host::load_lasa(path, roam_host::parse_demo_list("5,6,7"), 1);
  REQUIRE(picked.demos.size() == 3);
  CHECK(same_demo(picked.demos[0], full.demos[4]));
  CHECK(same_demo(picked.demos[1], full.demos[5]));
  CHECK(same_demo(picked.demos[2], full.demos[6]));
  CHECK_FALSE(same_demo(full.demos[4], full.demos[5]));  // the comparison can tell demos apart

  const DemonstrationSet reversed = roam_host::load_lasa(path, {7, 1}, 1);
  REQUIRE(reversed.demos.size() == 2);
  CHECK(same_demo(reversed.demos[0], full.demos[6]));
  CHECK(same_demo(reversed.demos[1], full.demos[0]));

  CHECK(contains(error_of([&] { (void)roam_host::load_lasa(path, {8}, 1); }),
                 path + ": demo 8 out of range: the file has 7 demos (1..7)"));
  CHECK(contains(error_of([&] { (void)roam_host::load_lasa(path, {0}, 1); }),
                 path + ": demo 0 out of range"));
  CHECK(contains(error_of([&] {
                   (void)roam_host::load_lasa(path, {3, 3}, 1);
                 }),
                 path + ": demo 3 selected twice"));
  CHECK(contains(error_of([&] { (void)roam_host::load_lasa(path, {}, 0); }),
                 "subsample must be at least 1 (got 0)"));
}

TEST_CASE("LASA: the data hash is stable and tells files, selections and subsampling apart") {
  const std::string angle = lasa_file("Angle.mat");
  const DemonstrationSet a1 = roam_host::load_lasa(angle, {}, 1);
  const DemonstrationSet a2 = roam_host::load_lasa(angle, {}, 1);
  CHECK(a1.hash() == a2.hash());
  CHECK(a1.hash() == reference_hash(a1));
  // Pinned: model files store this value, so its definition must not drift.
  CHECK(a1.hash() == 0x3a0cab978f825e80ull);

  const DemonstrationSet snake = roam_host::load_lasa(lasa_file("Snake.mat"), {}, 1);
  CHECK(snake.hash() != a1.hash());
  CHECK(roam_host::load_lasa(angle, {5, 6, 7}, 1).hash() != a1.hash());
  CHECK(roam_host::load_lasa(angle, {5, 6, 7}, 1).hash() !=
        roam_host::load_lasa(angle, {7, 6, 5}, 1).hash());
  CHECK(roam_host::load_lasa(angle, {}, 2).hash() != a1.hash());

  DemonstrationSet moved = a1;
  moved.source = "elsewhere/Angle.mat";
  CHECK(moved.hash() == a1.hash());  // the file name is not data
}

TEST_CASE("LASA: all 30 files load") {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(lasa_dir())) {
    if (entry.path().extension() == ".mat") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  CHECK(files.size() == 30);
  std::vector<std::uint64_t> hashes;
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    CAPTURE(name);
    const DemonstrationSet set = roam_host::load_lasa(file.string(), {}, 1);
    REQUIRE(set.demos.size() == 7);
    for (const Demonstration& demo : set.demos) {
      REQUIRE(demo.size() == 1000);
      CHECK(at(demo.position, 999, 0) == 0.0);
      CHECK(at(demo.position, 999, 1) == 0.0);
      const auto [low, high] = std::minmax_element(demo.position.begin(), demo.position.end());
      CHECK(*low >= -50.0);
      CHECK(*high <= 50.0);
    }
    hashes.push_back(set.hash());
  }
  std::sort(hashes.begin(), hashes.end());
  CHECK(std::adjacent_find(hashes.begin(), hashes.end()) == hashes.end());
}

// ---- damaged and wrong MAT-files ---------------------------------------------------------------

TEST_CASE("LASA: damaged files give an InputError naming the file, never a crash") {
  const fs::path dir = scratch_directory("damaged");
  const std::string angle = read_bytes(lasa_file("Angle.mat"));
  REQUIRE(angle.size() > 300000);

  // A fixed-seed generator: the same "random" bytes every run.
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  const auto next_byte = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<char>(state >> 56);
  };
  std::string random(5000, '\0');
  for (char& c : random) c = next_byte();
  std::string garbled = angle;  // a stretch of the compressed `demos` overwritten
  for (std::size_t i = 200000; i < 200064; ++i) garbled[i] = next_byte();
  std::string flipped = angle;  // one bit: it may well still inflate, to wrong numbers
  flipped[250000] = static_cast<char>(flipped[250000] ^ 0x10);

  struct Case {
    const char* file;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"truncated.mat", angle.substr(0, 10000), "truncated or damaged MAT-file"},
      {"truncated_in_header.mat", angle.substr(0, 100), "shorter than the 128-byte"},
      {"truncated_in_tag.mat", angle.substr(0, 132),
       "ends inside the data element tag at byte 128"},
      {"random.mat", random, "not a MATLAB v5 MAT-file"},
      {"empty.mat", "", "empty file, not a MAT-file"},
      {"text.mat", std::string("demo,t,x,y\n") + std::string(200, 'a') + "\n",
       "not a MATLAB v5 MAT-file (no MAT-file header)"},
      {"garbled.mat", garbled, "damaged MAT-file: the compressed data element at byte"},
      {"flipped.mat", flipped, "damaged MAT-file: the compressed data element at byte"},
  };
  for (const Case& c : cases) {
    const std::string name = c.file;
    CAPTURE(name);
    const fs::path file = dir / c.file;
    write_bytes(file, c.bytes);
    const std::string error = error_of([&] { (void)roam_host::load_lasa(file.string(), {}, 1); });
    CHECK(contains(error, file.string() + ": "));
    CHECK(contains(error, c.message));
  }

  const fs::path missing = dir / "missing.mat";
  CHECK(error_of([&] { (void)roam_host::load_lasa(missing.string(), {}, 1); }) ==
        missing.string() + ": no such file");
  CHECK(error_of([&] { (void)roam_host::load_lasa(dir.string(), {}, 1); }) ==
        dir.string() + ": is a directory, not a file");
  fs::remove_all(dir);
}

TEST_CASE("LASA: a small MAT-file written here loads, compressed or not") {
  const fs::path dir = scratch_directory("written");
  for (const matio_compression compression : {MAT_COMPRESSION_ZLIB, MAT_COMPRESSION_NONE}) {
    const bool compressed = compression == MAT_COMPRESSION_ZLIB;
    CAPTURE(compressed);
    const fs::path file = dir / "small.mat";
    std::vector<MatVar> variables;
    variables.push_back(demos_cell({line_demo(5), line_demo(3)}));  // demos first, like Snake
    variables.push_back(dt_var());
    write_mat(file, std::move(variables), compression);

    const DemonstrationSet set = roam_host::load_lasa(file.string(), {}, 2);
    REQUIRE(set.demos.size() == 2);
    const Demonstration& a = set.demos[0];
    REQUIRE(a.size() == 3);  // samples 0, 2, 4 of 5
    CHECK(a.t == std::vector<double>{0.0, 1.0, 2.0});
    CHECK(a.position == std::vector<double>{4.0, 8.0, 2.0, 4.0, 0.0, 0.0});
    CHECK(a.velocity == std::vector<double>{-2.0, -4.0, -2.0, -4.0, 0.0, 0.0});
    REQUIRE(set.demos[1].size() == 2);  // samples 0, 2 of 3
    CHECK(set.demos[1].position == std::vector<double>{2.0, 4.0, 0.0, 0.0});
  }
  fs::remove_all(dir);
}

TEST_CASE("LASA: wrong variables, classes, shapes and numbers are named in the message") {
  const fs::path dir = scratch_directory("wrong");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  struct Case {
    const char* what;
    std::vector<FakeDemo> demos;
    const char* message;
  };
  std::vector<Case> cases;
  {
    FakeDemo d = line_demo(5);
    d.pos_rows = 3;
    d.pos.resize(15, 0.0);
    cases.push_back({"pos 3×5",
                     {line_demo(5), d},
                     "demos{2}.pos: expected a 2×N double matrix, got 3×5 double"});
  }
  {
    FakeDemo d = line_demo(5);
    d.pos[2 * 3 + 1] = nan;  // y of the 4th sample
    cases.push_back({"NaN in pos", {d}, "demos{1}.pos(2,4): not finite (nan)"});
  }
  {
    FakeDemo d = line_demo(5);
    d.vel[2 * 2 + 0] = -inf;
    cases.push_back(
        {"-Inf in vel", {line_demo(4), line_demo(4), d}, "demos{3}.vel(1,3): not finite (-inf)"});
  }
  {
    FakeDemo d = line_demo(5);
    d.t[4] = inf;
    cases.push_back({"Inf in t", {d}, "demos{1}.t(1,5): not finite (inf)"});
  }
  {
    FakeDemo d = line_demo(5);
    d.t.pop_back();
    d.t_columns = 4;
    cases.push_back({"t shorter", {d}, "demos{1}.t: expected 1×5 like demos{1}.pos, got 1×4"});
  }
  {
    FakeDemo d = line_demo(5);
    d.vel.resize(12, 0.0);
    d.vel_columns = 6;
    cases.push_back({"vel longer", {d}, "demos{1}.vel: expected 2×5 like demos{1}.pos, got 2×6"});
  }
  {
    FakeDemo d = line_demo(5);
    d.t[3] = d.t[2];
    cases.push_back({"t repeats", {d}, "demos{1}.t(4): not increasing (t(3) = 1, t(4) = 1)"});
  }
  {
    FakeDemo d = line_demo(5);
    d.vel_rows = 0;
    cases.push_back({"no vel", {d}, "demos{1}.vel: missing (expected a 2×N double matrix)"});
  }
  cases.push_back({"one sample", {line_demo(1)}, "demos{1}: has 1 sample(s), needs at least 2"});

  for (const Case& c : cases) {
    const std::string what = c.what;
    CAPTURE(what);
    const fs::path file = dir / "wrong.mat";
    write_lasa_like(file, c.demos);
    const std::string error = error_of([&] { (void)roam_host::load_lasa(file.string(), {}, 1); });
    CHECK(error == file.string() + ": " + c.message);
  }

  // Whole variables wrong.
  const fs::path file = dir / "variables.mat";
  {
    std::vector<MatVar> variables;
    variables.push_back(dt_var());
    write_mat(file, std::move(variables));
  }
  CHECK(error_of([&] { (void)roam_host::load_lasa(file.string(), {}, 1); }) ==
        file.string() +
            ": no variable \"demos\" (the file holds: dt); expected a LASA handwriting file");
  {
    std::vector<MatVar> variables;
    variables.push_back(double_var("demos", 2, 3, {1, 2, 3, 4, 5, 6}));
    write_mat(file, std::move(variables));
  }
  CHECK(error_of([&] { (void)roam_host::load_lasa(file.string(), {}, 1); }) ==
        file.string() + ": demos: expected a 1×N cell array, got 2×3 double");
  {
    std::vector<MatVar> variables;
    size_t dims[2] = {7, 1};
    variables.push_back(
        MatVar{Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)});
    for (int i = 0; i < 7; ++i) {
      Mat_VarSetCell(variables.back().get(), i, struct_of(line_demo(3)).release());
    }
    write_mat(file, std::move(variables));
  }
  CHECK(error_of([&] { (void)roam_host::load_lasa(file.string(), {}, 1); }) ==
        file.string() + ": demos: expected a 1×N cell array, got 7×1 cell");
  {
    std::vector<MatVar> variables;
    size_t dims[2] = {1, 2};
    variables.push_back(
        MatVar{Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)});
    Mat_VarSetCell(variables.back().get(), 0, struct_of(line_demo(3)).release());
    Mat_VarSetCell(variables.back().get(), 1,
                   double_var(nullptr, 2, 3, {1, 2, 3, 4, 5, 6}).release());
    write_mat(file, std::move(variables));
  }
  CHECK(roam_host::load_lasa(file.string(), {1}, 1).demos.size() == 1);  // only demos{2} is bad
  CHECK(error_of([&] { (void)roam_host::load_lasa(file.string(), {}, 1); }) ==
        file.string() + ": demos{2}: expected a 1×1 struct, got 2×3 double");
  fs::remove_all(dir);
}

// ---- ds-opt MAT-files and load_mat -------------------------------------------------------------

namespace {

// One ds-opt cell: n samples of a dim-D line, [position; velocity] rows, ending at `end`.
std::vector<double> ds_opt_cell(std::size_t dim, std::size_t n, const std::vector<double>& end) {
  std::vector<double> data;  // column-major (2·dim)×n
  for (std::size_t k = 0; k < n; ++k) {
    const auto s = static_cast<double>(n - 1 - k);
    for (std::size_t d = 0; d < dim; ++d) data.push_back(end[d] + s * static_cast<double>(d + 1));
    for (std::size_t d = 0; d < dim; ++d) data.push_back(-static_cast<double>(d + 1));
  }
  return data;
}

// A cell array `data` (N×1, as the 3D KUKA files store it, or 1×N) of the given matrices.
MatVar data_cell(const std::vector<std::pair<std::size_t, std::vector<double>>>& cells,
                 bool column = true) {
  size_t dims[2] = {column ? cells.size() : 1, column ? 1 : cells.size()};
  MatVar cell{Mat_VarCreate("data", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)};
  REQUIRE(cell);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t rows = cells[i].first;
    Mat_VarSetCell(cell.get(), static_cast<int>(i),
                   double_var(nullptr, rows, cells[i].second.size() / rows, cells[i].second).release());
  }
  return cell;
}

}  // namespace

TEST_CASE("ds-opt: a 3D file written here loads, ends aligned to their mean, dt from the file") {
  const fs::path dir = scratch_directory("ds_opt");
  const fs::path file = dir / "kuka.mat";
  for (const bool column : {true, false}) {
    CAPTURE(column);
    std::vector<MatVar> variables;
    variables.push_back(data_cell({{6, ds_opt_cell(3, 5, {0.5, 0.0, 0.25})},
                                   {6, ds_opt_cell(3, 4, {0.5, 0.5, 0.25})},
                                   {6, ds_opt_cell(3, 3, {0.5, 0.25, 1.0})}},
                                  column));
    variables.push_back(double_var("dt", 1, 1, {0.02}));
    write_mat(file, std::move(variables));

    const DemonstrationSet raw = roam_host::load_ds_opt(file.string(), {}, 1);
    REQUIRE(raw.dimension == 3);
    REQUIRE(raw.demos.size() == 3);
    CHECK(raw.end_shift.empty());
    const Demonstration& a = raw.demos[0];
    REQUIRE(a.size() == 5);
    CHECK(a.t == std::vector<double>{0.0, 0.02, 0.04, 0.06, 0.08});
    CHECK(at(a.position, 0, 0, 3) == 4.5);   // 0.5 + 4·1
    CHECK(at(a.position, 0, 2, 3) == 12.25);  // 0.25 + 4·3
    CHECK(at(a.velocity, 2, 1, 3) == -2.0);
    CHECK(a.end_position == std::vector<double>{0.5, 0.0, 0.25});

    // load_mat tells the layout by content and aligns the ends to their mean (0.5, 0.25, 0.5).
    const DemonstrationSet set = roam_host::load_mat(file.string(), {}, 2);
    REQUIRE(set.demos.size() == 3);
    CHECK(set.end_shift == std::vector<double>{0, 0.25, 0.25, 0, -0.25, 0.25, 0, 0, -0.5});
    CHECK(roam_host::largest_end_shift(set) == 0.5);
    for (const Demonstration& d : set.demos) {
      CHECK(d.end_position == std::vector<double>{0.5, 0.25, 0.5});
    }
    CHECK(set.demos[0].size() == 3);  // samples 0, 2, 4
    CHECK(at(set.demos[0].position, 2, 1, 3) == 0.25);  // the last sample, shifted
    CHECK(at(set.demos[0].position, 0, 1, 3) == 8.25);  // 0 + 4·2 + 0.25
    CHECK(at(set.demos[0].velocity, 1, 2, 3) == -3.0);  // velocities are not shifted

    // --demos picks in both layouts, 1-based, in the order given; the mean is of those picked.
    const DemonstrationSet picked = roam_host::load_mat(file.string(), {3, 1}, 1);
    REQUIRE(picked.demos.size() == 2);
    CHECK(picked.demos[0].size() == 3);
    CHECK(picked.demos[0].end_position == std::vector<double>{0.5, 0.125, 0.625});
    CHECK(contains(error_of([&] { (void)roam_host::load_mat(file.string(), {4}, 1); }),
                   "demo 4 out of range: the file has 3 demos (1..3)"));
  }
  fs::remove_all(dir);
}

TEST_CASE("ds-opt: without dt the samples are 0.01 s apart; a 2D file is 2D") {
  const fs::path dir = scratch_directory("ds_opt_2d");
  const fs::path file = dir / "snake.mat";
  std::vector<MatVar> variables;
  variables.push_back(data_cell({{4, ds_opt_cell(2, 3, {1.0, 2.0})}, {4, ds_opt_cell(2, 4, {1.0, 2.0})}}));
  write_mat(file, std::move(variables), MAT_COMPRESSION_NONE);
  const DemonstrationSet set = roam_host::load_mat(file.string(), {}, 1);
  CHECK(set.dimension == 2);
  REQUIRE(set.demos.size() == 2);
  CHECK(set.demos[1].t == std::vector<double>{0.0, 0.01, 0.02, 0.03});
  CHECK(set.end_shift.empty());  // both end at (1, 2): nothing moved
  fs::remove_all(dir);
}

TEST_CASE("load_mat: a LASA file reads as load_lasa does, with nothing shifted") {
  const fs::path dir = scratch_directory("mat_lasa");
  const fs::path file = dir / "lasa.mat";
  write_lasa_like(file, {line_demo(5), line_demo(4)});
  const DemonstrationSet a = roam_host::load_mat(file.string(), {2, 1}, 2);
  const DemonstrationSet b = roam_host::load_lasa(file.string(), {2, 1}, 2);
  REQUIRE(a.demos.size() == 2);
  CHECK(same_demo(a.demos[0], b.demos[0]));
  CHECK(same_demo(a.demos[1], b.demos[1]));
  CHECK(a.hash() == b.hash());
  CHECK(a.end_shift.empty());
  fs::remove_all(dir);
}

TEST_CASE("ds-opt: wrong layouts are named by their MAT element") {
  const fs::path dir = scratch_directory("ds_opt_wrong");
  const fs::path file = dir / "wrong.mat";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto error = [&](std::vector<MatVar> variables, std::vector<int> demos = {}) {
    write_mat(file, std::move(variables));
    return error_of([&] { (void)roam_host::load_mat(file.string(), demos, 1); });
  };
  const std::string name = file.string() + ": ";
  const auto vars = [](MatVar a, MatVar b = nullptr) {
    std::vector<MatVar> v;
    v.push_back(std::move(a));
    if (b) v.push_back(std::move(b));
    return v;
  };
  const auto good = ds_opt_cell(3, 4, {0, 0, 0});
  {
    std::vector<double> five(5 * 4, 0.0);
    CHECK(error(vars(data_cell({{6, good}, {6, good}, {5, five}}))) ==
          name + "data{3}: expected a 6×T double matrix (3D like data{1}), got 5×4 double");
    CHECK(error(vars(data_cell({{6, good}, {6, good}, {5, five}})), {3}) ==
          name + "data{3}: expected a 4×T or 6×T double matrix (position rows, then velocity "
                 "rows), got 5×4 double");
  }
  {
    auto bad = good;
    bad[6 * 2 + 4] = nan;  // the 3rd sample's vy: row 5
    CHECK(error(vars(data_cell({{6, good}, {6, bad}}))) == name + "data{2}(5,3): not finite (nan)");
  }
  CHECK(error(vars(data_cell({{6, good}, {6, ds_opt_cell(3, 1, {0, 0, 0})}}))) ==
        name + "data{2}: has 1 sample(s), needs at least 2");
  CHECK(error(vars(data_cell({{6, good}}), double_var("dt", 1, 1, {-0.01}))) ==
        name + "dt: expected a positive 1×1 double, got -0.01");
  CHECK(error(vars(data_cell({{6, good}}), double_var("dt", 1, 2, {0.01, 0.01}))) ==
        name + "dt: expected a positive 1×1 double, got 1×2 double");
  CHECK(error(vars(double_var("data", 6, 4, good))) ==
        name + "data: expected an N×1 or 1×N cell array, got 6×4 double");
  CHECK(error(vars(double_var("Data", 6, 4, good), double_var("dt", 1, 1, {0.01}))) ==
        name + "neither \"demos\" (LASA layout) nor \"data\" (ds-opt layout) (the file holds: "
               "Data, dt)");
  fs::remove_all(dir);
}

// The real KUKA sets (3D, metres): every demonstration loads and their ends are moved together.
TEST_CASE("ds-opt: the four 3D KUKA sets load as 3D demonstrations in metres") {
  struct Set {
    const char* file;
    std::size_t demos;
  };
  for (const Set s : {Set{"3D_sink.mat", 11}, Set{"3D_Cshape_top.mat", 12}, Set{"3D-cube-pick.mat", 14},
                      Set{"3D_viapoint_1.mat", 21}}) {
    CAPTURE(s.file);
    const DemonstrationSet set = roam_host::load_mat((ds_opt_dir() / s.file).string(), {}, 1);
    CHECK(set.dimension == 3);
    CHECK(set.demos.size() == s.demos);
    REQUIRE(set.end_shift.size() == 3 * s.demos);  // their ends differ: all were shifted
    double largest = 0;
    for (double v : set.end_shift) largest = std::max(largest, std::abs(v));
    CHECK(largest > 0.001);  // metres: the spread is centimetres, not millimetres or metres
    CHECK(largest < 0.2);
    for (const Demonstration& d : set.demos) {
      CHECK(d.end_position == set.demos.front().end_position);
      CHECK(d.size() > 200);
    }
  }
}

// ---- CSV ---------------------------------------------------------------------------------------

TEST_CASE("CSV: a 2D file with velocity columns") {
  const std::string path = (kDataDir / "walk_2d_vel.csv").string();
  const DemonstrationSet set = roam_host::load_demonstration_csv(path, 1);
  CHECK(set.source == path);
  CHECK(set.dimension == 2);
  REQUIRE(set.demos.size() == 2);
  const Demonstration& a = set.demos[0];
  CHECK(a.t == std::vector<double>{0.0, 0.5, 1.0, 1.5});
  CHECK(a.position == std::vector<double>{4, 2, 3, 1.5, 2, 1, 1.25, 0.75});
  CHECK(a.velocity == std::vector<double>{-2, -1, -2, -1, -1.5, -0.5, 0, 0});  // as written
  const Demonstration& b = set.demos[1];
  CHECK(b.t == std::vector<double>{0.0, 0.25, 0.5});
  CHECK(b.position == std::vector<double>{-3, 1, -2.625, 0.9375, -2.25, 0.875});
  CHECK(set.hash() == reference_hash(set));

  const DemonstrationSet half = roam_host::load_demonstration_csv(path, 2);
  CHECK(half.demos[0].t == std::vector<double>{0.0, 1.0});
  CHECK(half.demos[0].velocity == std::vector<double>{-2, -1, -1.5, -0.5});
  CHECK(half.demos[1].position == std::vector<double>{-3, 1, -2.25, 0.875});
  CHECK(half.hash() != set.hash());
}

TEST_CASE("CSV: a 3D file without velocities gets forward differences, zero at the end") {
  const std::string path = (kDataDir / "reach_3d.csv").string();
  const DemonstrationSet set = roam_host::load_demonstration_csv(path, 1);
  CHECK(set.dimension == 3);
  REQUIRE(set.demos.size() == 2);
  // Demo 7 comes first: demos keep the order of the file, whatever their ids.
  const Demonstration& a = set.demos[0];
  REQUIRE(a.size() == 4);
  CHECK(a.position == std::vector<double>{1, 2, 3, 2, 2, 2, 2, 3, 5, 2, 3.5, 6});
  // (p[i+1]-p[i])/(t[i+1]-t[i]) over uneven steps 0.5, 1, 0.5; the last sample's is 0.
  CHECK(a.velocity == std::vector<double>{2, 0, -2, 0, 1, 3, 0, 1, 2, 0, 0, 0});
  const Demonstration& b = set.demos[1];
  CHECK(b.t == std::vector<double>{0.0, 0.25, 0.5});
  CHECK(b.velocity == std::vector<double>{2, 1, 0, 2, -1, -2, 0, 0, 0});

  // Velocities come from the full-rate rows, then every 2nd sample is kept.
  const DemonstrationSet half = roam_host::load_demonstration_csv(path, 2);
  CHECK(half.demos[0].t == std::vector<double>{0.0, 1.5});
  CHECK(half.demos[0].velocity == std::vector<double>{2, 0, -2, 0, 1, 2});
  CHECK(half.demos[1].velocity == std::vector<double>{2, 1, 0, 0, 0, 0});
}

TEST_CASE("CSV: spreadsheet habits are tolerated") {
  std::istringstream in(
      "\xEF\xBB\xBF"
      "demo, t, x, y\r\n+1,0,1,1\r\n1,1,+2,3\r\n\r\n\n");
  const DemonstrationSet set = roam_host::parse_demonstration_csv(in, "in.csv", 1);
  CHECK(set.source == "in.csv");
  REQUIRE(set.demos.size() == 1);
  CHECK(set.demos[0].position == std::vector<double>{1, 1, 2, 3});
  CHECK(set.demos[0].velocity == std::vector<double>{1, 2, 0, 0});
}

TEST_CASE("CSV: errors name file:line") {
  struct Case {
    const char* text;
    int line;  // 0: the message names the file only
    const char* message;
  };
  const Case cases[] = {
      {"", 1, "empty file, expected a header such as \"demo,t,x,y\""},
      {"demo,t,x\n1,0,1\n1,1,2\n", 1, "header must be \"demo,t,x,y[,z]\" or"},
      {"demo,t,x,y,z,w\n", 1,
       "header must be \"demo,t,x,y[,z]\" or \"demo,t,x,y[,z],vx,vy[,vz]\" (2D or 3D "
       "demonstrations; got \"demo,t,x,y,z,w\")"},
      {"demo,time,x,y\n", 1, "header must be"},
      {"demo,t,x,y,vx\n", 1, "header must be"},
      {"demo,t,x,y\n", 0, "no demonstration rows after the header"},
      {"demo,t,x,y\n1,0,1,1\n1,1,2\n", 3, "expected 4 columns like the header (got 3)"},
      {"demo,t,x,y,vx,vy\n1,0,1,1,0,0,0\n", 2, "expected 6 columns like the header (got 7)"},
      {"demo,t,x,y\n1,0,abc,1\n", 2, "column 3 (x): not a number \"abc\""},
      {"demo,t,x,y\n1,0,1,1\n1,1,2,\n", 3, "column 4 (y): empty cell"},
      {"demo,t,x,y\n1,0,1,inf\n", 2, "column 4 (y): must be finite (got \"inf\")"},
      {"demo,t,x,y,z\n1,nan,1,1,1\n", 2, "column 2 (t): must be finite (got \"nan\")"},
      {"demo,t,x,y\n1,0,1e999,1\n", 2, "column 3 (x): number out of range \"1e999\""},
      {"demo,t,x,y\n1.5,0,1,1\n", 2, "column 1 (demo): demo id must be an integer (got \"1.5\")"},
      {"demo,t,x,y\n1,0,1,1\n1,1,2,2\n2,0,1,1\n2,1,1,1\n1,2,3,3\n", 6,
       "demo 1 again: its rows ended on line 3 (a demo's rows must be contiguous)"},
      {"demo,t,x,y\n1,0,1,1\n1,0.5,2,2\n1,0.5,3,3\n", 4,
       "t must increase within demo 1 (0.5 after 0.5 on line 3)"},
      {"demo,t,x,y\n4,1,1,1\n4,0,2,2\n", 3, "t must increase within demo 4 (0 after 1 on line 2)"},
      {"demo,t,x,y\n1,0,1,1\n1,1,2,2\n2,0,1,1\n3,0,1,1\n3,1,1,1\n", 4,
       "demo 2 has a single row (a demonstration needs at least 2 samples)"},
      {"demo,t,x,y\n1,0,1,1\n1,1,2,2\n2,0,1,1\n", 4, "demo 2 has a single row"},
      {"demo,t,x,y\n1,0,1,1\n\n1,1,2,2\n", 3, "blank line between rows"},
      {"demo,t,x,y\n1,0,0,1\n1,1e-300,1e300,1\n", 2,
       "demo 1: the velocity to the next row is not finite"},
  };
  const fs::path dir = scratch_directory("csv");
  const fs::path file = dir / "bad.csv";
  for (const Case& c : cases) {
    const std::string text = c.text;
    CAPTURE(text);
    write_bytes(file, text);
    const std::string error =
        error_of([&] { (void)roam_host::load_demonstration_csv(file.string(), 1); });
    const std::string where =
        file.string() + (c.line > 0 ? ":" + std::to_string(c.line) : std::string()) + ": ";
    CAPTURE(error);
    CHECK(contains(error, where + c.message));
  }

  // Too few samples once subsampled: named at the demo's first row.
  write_bytes(file, "demo,t,x,y\n1,0,1,1\n1,1,2,2\n1,2,3,3\n2,0,1,1\n2,1,1,1\n2,2,1,1\n2,3,1,1\n");
  CHECK(roam_host::load_demonstration_csv(file.string(), 2).demos.size() == 2);
  CHECK(error_of([&] { (void)roam_host::load_demonstration_csv(file.string(), 3); }) ==
        file.string() + ":2: demo 1: 3 samples, subsampled by 3, leave 1 (need at least 2)");
  CHECK(error_of([&] { (void)roam_host::load_demonstration_csv(file.string(), 0); }) ==
        "subsample must be at least 1 (got 0)");

  const fs::path missing = dir / "missing.csv";
  CHECK(error_of([&] { (void)roam_host::load_demonstration_csv(missing.string(), 1); }) ==
        missing.string() + ": no such file");
  fs::remove_all(dir);
}

// ---- --demos -----------------------------------------------------------------------------------

TEST_CASE("--demos: a list of distinct 1-based demo numbers") {
  CHECK(roam_host::parse_demo_list("1,2,3,4") == std::vector<int>{1, 2, 3, 4});
  CHECK(roam_host::parse_demo_list("7") == std::vector<int>{7});
  CHECK(roam_host::parse_demo_list(" 5, 6 ,7") == std::vector<int>{5, 6, 7});
  CHECK(roam_host::parse_demo_list("3,1") == std::vector<int>{3, 1});  // the order is kept

  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"", "no demo numbers"},
      {" ", "no demo numbers"},
      {"1,,2", "empty item"},
      {"2,", "empty item"},
      {"0", "demo numbers start at 1 (got 0)"},
      {"-1", "demo numbers start at 1 (got -1)"},
      {"1,2,1", "demo 1 listed twice"},
      {"a", "\"a\" is not a demo number"},
      {"1.5", "\"1.5\" is not a demo number"},
      {"99999999999", "\"99999999999\" is not a demo number"},
  };
  for (const Case& c : cases) {
    const std::string text = c.text;
    CAPTURE(text);
    const std::string error = error_of([&] { (void)roam_host::parse_demo_list(text); });
    CHECK(error.rfind("--demos: ", 0) == 0);
    CHECK(contains(error, c.message));
    CHECK(contains(error, "got \"" + std::string(c.text) + "\")"));
  }
}
