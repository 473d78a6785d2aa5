// CSV points in (errors name file:line), field samples out (%.17g round trip, atomic writes).
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "host_checks.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"

namespace fs = std::filesystem;
using roam_host::InputError;
using roam_host::NumberTable;

using namespace roam_test;  // host_checks.hpp: error_of, contains, read_bytes, …

namespace {

NumberTable parse(const std::string& text, int dimension) {
  std::istringstream in(text);
  return roam_host::parse_points_csv(in, "in.csv", dimension);
}

std::string error_of(const std::string& text, int dimension) {
  return roam_test::error_of([&] { (void)parse(text, dimension); });
}

// What a directory holds (names, space-separated, for the failure message): a failed atomic
// write must leave nothing behind.
struct Entries {
  int count = 0;
  std::string names;
};
Entries entries_in(const fs::path& dir) {
  Entries e;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++e.count;
    e.names += entry.path().filename().string() + " ";
  }
  return e;
}

}  // namespace

TEST_CASE("points are read row by row") {
  const NumberTable t = parse("x,y\n1,2\n-3.5,4e-3\n+1, 2 \n", 2);
  REQUIRE(t.rows() == 3);
  CHECK(t.row(0)[0] == 1.0);
  CHECK(t.row(1)[0] == -3.5);
  CHECK(t.row(1)[1] == 4e-3);
  CHECK(t.row(2)[0] == 1.0);  // a leading + and spaces around a cell are accepted
  CHECK(t.row(2)[1] == 2.0);

  const NumberTable t3 = parse("x,y,z\r\n1,2,3\r\n\r\n\n", 3);  // CRLF, trailing blank lines
  REQUIRE(t3.rows() == 1);
  CHECK(t3.row(0)[2] == 3.0);

  CHECK(parse("x,y\n", 2).rows() == 0);                   // a header alone: no points, not an error
  CHECK(parse("\xEF\xBB\xBFx,y\n1,1\n", 2).rows() == 1);  // UTF-8 BOM of spreadsheet exports
}

TEST_CASE("bad CSV input names file and line") {
  CHECK(error_of("x,y,z\n1,2,3\n", 2).rfind("in.csv:1: header must be \"x,y\" for a 2D scene", 0) ==
        0);
  CHECK(error_of("x,y\n1,2\n", 3).rfind("in.csv:1: header must be \"x,y,z\"", 0) == 0);
  CHECK(error_of("", 2).rfind("in.csv:1: empty file", 0) == 0);
  CHECK(error_of("x,y\n1,2\n3\n", 2) == "in.csv:3: expected 2 columns (got 1)");
  CHECK(error_of("x,y\n1,2\n3,4,5\n", 2) == "in.csv:3: expected 2 columns (got 3)");
  CHECK(error_of("x,y\n1,2\n3,abc\n", 2) == "in.csv:3: column 2: not a number \"abc\"");
  CHECK(error_of("x,y\n1.5x,2\n", 2) == "in.csv:2: column 1: not a number \"1.5x\"");
  CHECK(error_of("x,y\n1,\n", 2) == "in.csv:2: column 2: empty cell");
  CHECK(error_of("x,y\nnan,1\n", 2) == "in.csv:2: column 1: must be finite (got \"nan\")");
  CHECK(error_of("x,y\n1,-inf\n", 2) == "in.csv:2: column 2: must be finite (got \"-inf\")");
  CHECK(error_of("x,y\n1e999,1\n", 2) == "in.csv:2: column 1: number out of range \"1e999\"");
  CHECK(error_of("x,y\n1,2\n\n3,4\n", 2) == "in.csv:3: blank line between rows");
  CHECK(error_of("x,y\n+-1,2\n", 2) == "in.csv:2: column 1: not a number \"+-1\"");
}

TEST_CASE("a missing points file is an error naming it") {
  CHECK_THROWS_WITH_AS((void)roam_host::read_points_csv("/nonexistent/in.csv", 2),
                       doctest::Contains("/nonexistent/in.csv: cannot open"), InputError);
}

TEST_CASE("written numbers read back exactly") {
  NumberTable t;
  t.columns = 2;
  t.values = {0.1, -1.0 / 3.0, 1e-300, 123456789.123456789};
  const std::string text = roam_host::format_csv({"x", "y"}, t);
  CHECK(text.rfind("x,y\n0.10000000000000001,-0.33333333333333331\n", 0) == 0);
  const NumberTable back = parse(text, 2);
  CHECK(back.values == t.values);
}

TEST_CASE("outputs are written whole or not at all") {
  const fs::path dir = scratch_directory("atomic");
  NumberTable t;
  t.columns = 2;
  t.values = {1.0, 2.0};

  const fs::path out = dir / "out.csv";
  roam_host::write_csv(out, {"x", "y"}, t);
  CHECK(roam_host::read_text_file(out) == "x,y\n1,2\n");

  // A writer that fails leaves the previous file and no temporary behind.
  CHECK_THROWS_AS(roam_host::write_file_atomically(out,
                                                   [](const fs::path& temporary) {
                                                     roam_host::write_text_file_atomically(
                                                         temporary, "partial");
                                                     throw InputError("disk full");
                                                   }),
                  InputError);
  CHECK(roam_host::read_text_file(out) == "x,y\n1,2\n");
  {
    const Entries left = entries_in(dir);
    CAPTURE(left.names);
    CHECK(left.count == 1);
  }

  CHECK_THROWS_WITH_AS(roam_host::write_csv(dir / "missing" / "out.csv", {"x", "y"}, t),
                       doctest::Contains("does not exist"), InputError);
  fs::remove_all(dir);
}

TEST_CASE("points stream row by row, and a bad row stops the stream") {
  std::istringstream in("x,y\n1,2\n-3.5,4e-3\n");
  std::vector<double> seen;
  const std::size_t n = roam_host::for_each_point(in, "in.csv", 2, [&](const double* p) {
    seen.push_back(p[0]);
    seen.push_back(p[1]);
  });
  CHECK(n == 2);
  CHECK(seen == std::vector<double>{1.0, 2.0, -3.5, 4e-3});

  std::istringstream bad("x,y\n1,2\n3,abc\n5,6\n");
  int calls = 0;
  CHECK_THROWS_WITH_AS(
      (void)roam_host::for_each_point(bad, "in.csv", 2, [&](const double*) { ++calls; }),
      "in.csv:3: column 2: not a number \"abc\"", InputError);
  CHECK(calls == 1);  // the rows before the bad one, none after
}

TEST_CASE("input files over 256 MiB are refused before they are read") {
  const fs::path dir = scratch_directory("size");
  const fs::path at_limit = dir / "at_limit.csv";
  const fs::path over = dir / "over.csv";
  // Sparse files: truncate sets the length, nothing is written.
  { std::ofstream(at_limit) << "x,y\n"; }
  { std::ofstream(over) << "x,y\n"; }
  REQUIRE(::truncate(at_limit.c_str(), off_t(256) << 20) == 0);
  REQUIRE(::truncate(over.c_str(), (off_t(256) << 20) + 1) == 0);
  CHECK(roam_host::kMaxInputFileBytes == std::uintmax_t(256) << 20);
  CHECK_NOTHROW(roam_host::check_input_file_size(at_limit));
  const std::string message =
      over.string() + ": 268435457 bytes, over the 256 MiB limit of an input file";
  CHECK_THROWS_WITH_AS(roam_host::check_input_file_size(over), message.c_str(), InputError);
  CHECK_THROWS_WITH_AS((void)roam_host::read_text_file(over), message.c_str(), InputError);
  CHECK_THROWS_WITH_AS((void)roam_host::read_points_csv(over, 2), message.c_str(), InputError);
  fs::remove_all(dir);
}

TEST_CASE("atomic writes: synced, and no temporary left when the rename or the fsync fails") {
  const fs::path dir = scratch_directory("rename");
  const fs::path taken = dir / "taken";
  fs::create_directories(taken / "inside");  // a non-empty directory: rename over it fails
  const std::string expected = taken.string() + ": cannot write";
  CHECK_THROWS_WITH_AS(roam_host::write_text_file_atomically(taken, "x,y\n"),
                       doctest::Contains(expected.c_str()), InputError);
  {
    const Entries left = entries_in(dir);
    CAPTURE(left.names);
    CHECK(left.count == 1);
  }
  // A written file is complete, on disk, with nothing else left.
  const fs::path out = dir / "out.csv";
  roam_host::write_text_file_atomically(out, "x,y\n1,2\n");
  CHECK(roam_host::read_text_file(out) == "x,y\n1,2\n");
  {
    const Entries left = entries_in(dir);
    CAPTURE(left.names);
    CHECK(left.count == 2);
  }
  // The temporary is synced before the rename, and a failed fsync is an error: here the writer
  // leaves a link to /dev/null, which fsync refuses (EINVAL); without the check the destination
  // became that link.
  const std::string failed_sync = out.string() + ": cannot write: fsync: ";
  CHECK_THROWS_WITH_AS(roam_host::write_file_atomically(
                           out, [](const fs::path& temporary) {
                             fs::create_symlink("/dev/null", temporary);
                           }),
                       doctest::Contains(failed_sync.c_str()), InputError);
  CHECK(fs::is_regular_file(fs::symlink_status(out)));
  CHECK(roam_host::read_text_file(out) == "x,y\n1,2\n");
  {
    const Entries left = entries_in(dir);
    CAPTURE(left.names);
    CHECK(left.count == 2);
  }
  fs::remove_all(dir);
}
