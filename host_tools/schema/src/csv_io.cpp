#include "roam_schema/csv_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string_view>

#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"

namespace roam_host {

double parse_csv_number(std::string_view text, const std::string& source, std::size_t line,
                        const std::string& where) {
  if (text.empty()) throw InputError(source + ":" + std::to_string(line) + ": " + where + "empty cell");
  const auto fail = [&](const std::string& what) {
    throw InputError(source + ":" + std::to_string(line) + ": " + where + what);
  };
  double value = 0.0;
  // from_chars: locale-independent, and it must consume the whole cell ("1.5abc" is no number).
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  // from_chars refuses the leading + that strtod and spreadsheets write ("+-1" stays refused).
  if (*begin == '+' && end - begin > 1 && begin[1] != '-') ++begin;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec == std::errc::result_out_of_range) fail("number out of range \"" + std::string(text) + "\"");
  if (result.ec != std::errc() || result.ptr != end) fail("not a number \"" + std::string(text) + "\"");
  if (!std::isfinite(value)) fail("must be finite (got \"" + std::string(text) + "\")");
  return value;
}

std::string_view trim_csv_cell(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_csv_line(std::string_view text) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim_csv_cell(text.substr(start)));
      return cells;
    }
    cells.push_back(trim_csv_cell(text.substr(start, comma - start)));
    start = comma + 1;
  }
}

void fail_at_line(const std::string& source, std::size_t line, const std::string& what) {
  throw InputError(source + ":" + std::to_string(line) + ": " + what);
}

std::size_t read_csv_lines(std::istream& in, const std::string& source,
                           const std::function<void(std::string_view header)>& header,
                           const std::function<void(std::size_t line, std::string_view text)>& row) {
  std::string raw;
  std::size_t line = 0;
  std::size_t first_blank_line = 0;  // a blank line is fine only if nothing follows it
  while (std::getline(in, raw)) {
    ++line;
    std::string_view text = raw;
    if (line == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    text = trim_csv_cell(text);
    if (line == 1) {
      header(text);
      continue;
    }
    if (text.empty()) {
      if (first_blank_line == 0) first_blank_line = line;
      continue;
    }
    if (first_blank_line != 0) fail_at_line(source, first_blank_line, "blank line between rows");
    row(line, text);
  }
  if (in.bad()) throw InputError(source + ": read failed");
  return line;
}

namespace {

double parse_cell(std::string_view cell, const std::string& source, std::size_t line,
                  std::size_t column) {
  return parse_csv_number(trim_csv_cell(cell), source, line,
                          "column " + std::to_string(column + 1) + ": ");
}

}  // namespace

std::string points_header(int dimension) { return dimension == 3 ? "x,y,z" : "x,y"; }

std::size_t for_each_point(std::istream& in, const std::string& source, int dimension,
                           const std::function<void(const double* point)>& point) {
  if (dimension != 2 && dimension != 3) {
    throw InputError(source + ": points must be 2D or 3D (asked for " + std::to_string(dimension) +
                     ")");
  }
  const std::string expected_header = points_header(dimension);
  double values[3] = {0.0, 0.0, 0.0};
  std::size_t count = 0;

  const std::size_t lines = read_csv_lines(
      in, source,
      [&](std::string_view text) {
        if (text != expected_header) {
          fail_at_line(source, 1,
                       "header must be \"" + expected_header + "\" for a " +
                           std::to_string(dimension) + "D scene (got \"" + std::string(text) +
                           "\")");
        }
      },
      [&](std::size_t line, std::string_view text) {
        std::size_t column = 0;
        std::size_t start = 0;
        while (true) {
          const std::size_t comma = text.find(',', start);
          const std::string_view cell = text.substr(
              start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
          if (column >= static_cast<std::size_t>(dimension)) {
            // Count all cells for the message.
            std::size_t cells = 1;
            for (char c : text) cells += c == ',' ? 1 : 0;
            fail_at_line(source, line,
                         "expected " + std::to_string(dimension) + " columns (got " +
                             std::to_string(cells) + ")");
          }
          values[column] = parse_cell(cell, source, line, column);
          ++column;
          if (comma == std::string_view::npos) break;
          start = comma + 1;
        }
        if (column != static_cast<std::size_t>(dimension)) {
          fail_at_line(source, line,
                       "expected " + std::to_string(dimension) + " columns (got " +
                           std::to_string(column) + ")");
        }
        ++count;
        point(values);
      });
  if (lines == 0) {
    fail_at_line(source, 1, "empty file, expected the header \"" + expected_header + "\"");
  }
  return count;
}

NumberTable parse_points_csv(std::istream& in, const std::string& source, int dimension) {
  NumberTable table;
  table.columns = dimension;
  for_each_point(in, source, dimension, [&](const double* p) {
    table.values.insert(table.values.end(), p, p + dimension);
  });
  return table;
}

std::ifstream open_points_csv(const std::filesystem::path& file) {
  check_input_file_size(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open");
  return in;
}

NumberTable read_points_csv(const std::filesystem::path& file, int dimension) {
  std::ifstream in = open_points_csv(file);
  return parse_points_csv(in, file.string(), dimension);
}

std::string csv_header_line(const std::vector<std::string>& header) {
  std::string out;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) out += ',';
    out += header[i];
  }
  out += '\n';
  return out;
}

void append_csv_row(std::string& out, const double* row, int columns) {
  char buffer[32];
  for (int c = 0; c < columns; ++c) {
    if (c > 0) out += ',';
    std::snprintf(buffer, sizeof buffer, "%.17g", row[c]);
    out += buffer;
  }
  out += '\n';
}

std::string format_csv(const std::vector<std::string>& header, const NumberTable& table) {
  std::string out = csv_header_line(header);
  for (std::size_t r = 0; r < table.rows(); ++r) append_csv_row(out, table.row(r), table.columns);
  return out;
}

void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header,
               const NumberTable& table) {
  if (header.size() != static_cast<std::size_t>(table.columns)) {
    throw std::logic_error("write_csv: header and table disagree on the column count");
  }
  write_text_file_atomically(file, format_csv(header, table));
}

}  // namespace roam_host
