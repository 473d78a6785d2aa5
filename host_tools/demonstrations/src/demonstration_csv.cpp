// CSV demonstrations, read line by line through the CSV reader of roam_schema (csv_io.hpp).
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <string_view>
#include <vector>

#include "loader_support.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"

namespace roam_host {

using namespace detail;

namespace {

// Names the column in messages: `column 3 (x): not a number "abc"`.
std::string column_text(std::size_t column, std::string_view name) {
  return "column " + std::to_string(column + 1) + " (" + std::string(name) + "): ";
}

long long parse_demo_id(std::string_view cell, const std::string& source, std::size_t line) {
  const std::string where = column_text(0, "demo");
  if (cell.empty()) fail_at_line(source, line, where + "empty cell");
  long long id = 0;
  const char* end = cell.data() + cell.size();
  const auto result = std::from_chars(skip_plus(cell), end, id);
  if (result.ec != std::errc() || result.ptr != end) {
    fail_at_line(source, line, where + "demo id must be an integer (got \"" + std::string(cell) + "\")");
  }
  return id;
}

double parse_number(std::string_view cell, const std::string& source, std::size_t line,
                    std::size_t column, std::string_view name) {
  return parse_csv_number(cell, source, line, column_text(column, name));
}

struct CsvLayout {
  int dimension = 0;
  bool has_velocity = false;
  std::vector<std::string> columns;
};

// The four accepted headers.
const std::vector<CsvLayout>& csv_layouts() {
  static const std::vector<CsvLayout> layouts = {
      {2, false, {"demo", "t", "x", "y"}},
      {3, false, {"demo", "t", "x", "y", "z"}},
      {2, true, {"demo", "t", "x", "y", "vx", "vy"}},
      {3, true, {"demo", "t", "x", "y", "z", "vx", "vy", "vz"}},
  };
  return layouts;
}

const CsvLayout& csv_layout_of(std::string_view header, const std::string& source) {
  const std::vector<std::string_view> cells = split_csv_line(header);
  for (const CsvLayout& layout : csv_layouts()) {
    if (cells.size() != layout.columns.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < cells.size() && same; ++i) same = cells[i] == layout.columns[i];
    if (same) return layout;
  }
  fail_at_line(source, 1,
          "header must be \"demo,t,x,y[,z]\" or \"demo,t,x,y[,z],vx,vy[,vz]\" (2D or 3D "
          "demonstrations; got \"" +
              std::string(header) + "\")");
}

// A demo being read: its rows so far and where they started.
struct CsvDemo {
  long long id = 0;
  std::size_t first_line = 0;
  Demonstration samples;
};

// Checks a complete demo, computes velocities if the file had none, subsamples. The rows of a
// demo are contiguous and blank lines only trail, so row i is on line first_line + i.
Demonstration finish_csv_demo(CsvDemo demo, const CsvLayout& layout, const std::string& source,
                              int subsample) {
  const std::size_t n = demo.samples.size();
  const auto dim = static_cast<std::size_t>(layout.dimension);
  const std::string name = "demo " + std::to_string(demo.id);
  if (n < 2) {
    fail_at_line(source, demo.first_line,
            name + " has a single row (a demonstration needs at least 2 samples)");
  }
  if (!layout.has_velocity) {
    // Forward differences; the last sample's velocity stays zero, as in the LASA files.
    std::vector<double>& v = demo.samples.velocity;
    const std::vector<double>& p = demo.samples.position;
    const std::vector<double>& t = demo.samples.t;
    v.assign(n * dim, 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (std::size_t d = 0; d < dim; ++d) {
        v[i * dim + d] = (p[(i + 1) * dim + d] - p[i * dim + d]) / (t[i + 1] - t[i]);
        if (!std::isfinite(v[i * dim + d])) {
          fail_at_line(source, demo.first_line + i,
                  name + ": the velocity to the next row is not finite (time step " +
                      number_text(t[i + 1] - t[i]) + " too small?)");
        }
      }
    }
  }
  const std::string too_few = too_few_samples(n, subsample);
  if (!too_few.empty()) fail_at_line(source, demo.first_line, name + ": " + too_few);
  demo.samples.end_position.assign(demo.samples.position.end() - std::ptrdiff_t(dim),
                                   demo.samples.position.end());
  if (subsample == 1) return std::move(demo.samples);
  Demonstration out;
  out.end_position = demo.samples.end_position;
  const auto step = static_cast<std::size_t>(subsample);
  for (std::size_t i = 0; i < n; i += step) {
    out.t.push_back(demo.samples.t[i]);
    for (std::size_t d = 0; d < dim; ++d) {
      out.position.push_back(demo.samples.position[i * dim + d]);
      out.velocity.push_back(demo.samples.velocity[i * dim + d]);
    }
  }
  return out;
}

}  // namespace

DemonstrationSet parse_demonstration_csv(std::istream& in, const std::string& source,
                                         int subsample) {
  check_subsample(subsample);
  DemonstrationSet set;
  set.source = source;
  const CsvLayout* layout = nullptr;

  std::map<long long, std::size_t> finished;  // demo id → the last line of its rows
  CsvDemo current;
  bool reading = false;  // `current` holds rows
  std::size_t previous_line = 0;
  const auto header = [&](std::string_view text) {
    layout = &csv_layout_of(text, source);
    set.dimension = layout->dimension;
  };
  const auto row = [&](std::size_t line, std::string_view text) {
    const std::vector<std::string_view> cells = split_csv_line(text);
    if (cells.size() != layout->columns.size()) {
      fail_at_line(source, line,
                   "expected " + std::to_string(layout->columns.size()) +
                       " columns like the header (got " + std::to_string(cells.size()) + ")");
    }
    const long long id = parse_demo_id(cells[0], source, line);
    std::vector<double> values(cells.size(), 0.0);
    for (std::size_t c = 1; c < cells.size(); ++c) {
      values[c] = parse_number(cells[c], source, line, c, layout->columns[c]);
    }

    if (!reading || id != current.id) {
      if (reading) {
        finished[current.id] = previous_line;
        set.demos.push_back(finish_csv_demo(std::move(current), *layout, source, subsample));
      }
      const auto earlier = finished.find(id);
      if (earlier != finished.end()) {
        fail_at_line(source, line,
                     "demo " + std::to_string(id) + " again: its rows ended on line " +
                         std::to_string(earlier->second) + " (a demo's rows must be contiguous)");
      }
      current = CsvDemo{};
      current.id = id;
      current.first_line = line;
      reading = true;
    } else if (!(values[1] > current.samples.t.back())) {
      fail_at_line(source, line,
                   "t must increase within demo " + std::to_string(id) + " (" +
                       number_text(values[1]) + " after " +
                       number_text(current.samples.t.back()) + " on line " +
                       std::to_string(previous_line) + ")");
    }
    const auto dim = static_cast<std::size_t>(layout->dimension);
    current.samples.t.push_back(values[1]);
    for (std::size_t d = 0; d < dim; ++d) {
      current.samples.position.push_back(values[2 + d]);
      if (layout->has_velocity) current.samples.velocity.push_back(values[2 + dim + d]);
    }
    previous_line = line;
  };
  if (read_csv_lines(in, source, header, row) == 0) {
    fail_at_line(source, 1, "empty file, expected a header such as \"demo,t,x,y\"");
  }
  if (!reading) fail(source, "no demonstration rows after the header");
  set.demos.push_back(finish_csv_demo(std::move(current), *layout, source, subsample));
  return set;
}

DemonstrationSet load_demonstration_csv(const std::string& path, int subsample) {
  check_subsample(subsample);
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  return parse_demonstration_csv(in, path, subsample);
}

void write_demonstration_csv(const std::string& path, const DemonstrationSet& set) {
  if (set.dimension != 2 && set.dimension != 3) fail(path, "demonstrations must be 2D or 3D");
  const auto dim = static_cast<std::size_t>(set.dimension);
  std::vector<std::string> header = {"demo", "t", "x", "y"};
  if (dim == 3) header.push_back("z");
  std::string text = csv_header_line(header);
  std::vector<double> row(2 + dim);
  for (std::size_t k = 0; k < set.demos.size(); ++k) {
    const Demonstration& d = set.demos[k];
    if (d.size() < 2 || d.position.size() != d.size() * dim) {
      fail(path, "demo " + std::to_string(k + 1) + ": needs at least 2 samples of " + std::to_string(dim) +
                     " coordinates");
    }
    for (std::size_t i = 0; i < d.size(); ++i) {
      row[0] = double(k + 1);
      row[1] = d.t[i];
      for (std::size_t c = 0; c < dim; ++c) row[2 + c] = d.position[i * dim + c];
      append_csv_row(text, row.data(), int(row.size()));
    }
  }
  write_text_file_atomically(path, text);
}

}  // namespace roam_host
