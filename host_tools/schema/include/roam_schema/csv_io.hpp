// roam_schema/csv_io.hpp — point lists in, field samples out, as plain CSV.
//
// Input: a header that is exactly `x,y` (2D) or `x,y,z` (3D), then one point per row of
// finite numbers. Trailing blank lines are allowed; a CR before the newline and a UTF-8 BOM are
// tolerated (spreadsheet exports). Errors are InputError `file:line: what`.
// Output: any header, then rows printed with %.17g, which reads back to the same double.
#ifndef ROAM_SCHEMA_CSV_IO_HPP_INCLUDED
#define ROAM_SCHEMA_CSV_IO_HPP_INCLUDED

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace roam_host {

/// Rows of `columns` numbers each, stored row-major.
struct NumberTable {
  int columns = 0;
  std::vector<double> values;

  std::size_t rows() const {
    return columns > 0 ? values.size() / static_cast<std::size_t>(columns) : 0;
  }
  const double* row(std::size_t i) const {
    return values.data() + i * static_cast<std::size_t>(columns);
  }
};

// ---- reading CSV: shared by every CSV input ------------------------------------------------

/// `text` without the spaces and tabs at both ends and a CR at the end.
std::string_view trim_csv_cell(std::string_view text);
/// The cells of one line, split at every comma, each trimmed (trim_csv_cell).
std::vector<std::string_view> split_csv_line(std::string_view text);
/// Throws InputError `source:line: what`.
[[noreturn]] void fail_at_line(const std::string& source, std::size_t line, const std::string& what);

/// Reads `in` line by line, the rules of every CSV input: a UTF-8 BOM before the header and a
/// CR before each newline are dropped, every line is trimmed (trim_csv_cell); line 1 goes to
/// `header`, every other non-blank line to `row` with its 1-based line number. Blank lines may
/// only trail (else InputError `source:line: blank line between rows`). Returns the number of
/// lines read, 0 for an empty file (which the caller reports in its own words).
std::size_t read_csv_lines(std::istream& in, const std::string& source,
                           const std::function<void(std::string_view header)>& header,
                           const std::function<void(std::size_t line, std::string_view text)>& row);

// ---- points and field samples --------------------------------------------------------------

/// "x,y" or "x,y,z".
std::string points_header(int dimension);

/// One CSV cell as a finite double (a leading '+' allowed); InputError `source:line: where…`
/// (`where` names the column) when it is empty, not a number, out of range or not finite.
double parse_csv_number(std::string_view text, const std::string& source, std::size_t line,
                        const std::string& where);

/// The points of a CSV file of `dimension` (2 or 3) columns (a file over 256 MiB is refused:
/// atomic_file.hpp, kMaxInputFileBytes).
NumberTable read_points_csv(const std::filesystem::path& file, int dimension);
/// Same, from a stream; `source` names it in messages.
NumberTable parse_points_csv(std::istream& in, const std::string& source, int dimension);
/// The same rules, in constant memory: `point` gets each row's `dimension` numbers as it is
/// read (an error stops the stream, after the rows before it). Returns the number of points.
std::size_t for_each_point(std::istream& in, const std::string& source, int dimension,
                           const std::function<void(const double* point)>& point);
/// A points file opened for for_each_point, with read_points_csv's checks (size, open).
std::ifstream open_points_csv(const std::filesystem::path& file);

/// The header line of format_csv ("x,y\n").
std::string csv_header_line(const std::vector<std::string>& header);
/// One row of format_csv appended to `out`: `columns` numbers as %.17g, a newline.
void append_csv_row(std::string& out, const double* row, int columns);
/// Header line, then one line per row, numbers as %.17g.
std::string format_csv(const std::vector<std::string>& header, const NumberTable& table);
/// `format_csv` to `file`, atomically. `table.columns` must equal `header.size()`.
void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header,
               const NumberTable& table);

}  // namespace roam_host

#endif  // ROAM_SCHEMA_CSV_IO_HPP_INCLUDED
