// cli_options.hpp — option values several subcommands share, parsed with messages that name
// the option.
#ifndef ROAM_CLI_OPTIONS_HPP_INCLUDED
#define ROAM_CLI_OPTIONS_HPP_INCLUDED

#include <CLI/CLI.hpp>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "roam_plot/plot.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_cli {

/// Adds `--method rotation|modulation|none` (overrides the scene file's) storing into `method`.
CLI::Option* add_method_option(CLI::App* command, std::string* method);
/// Applies a `--method` value (empty: keep the scene's).
void apply_method_option(roam_host::AnyScene& scene, const std::string& method);

/// The optional `--scene` of a command that also takes `--model`, with `--method` applied;
/// empty without `--scene` (then a `--method` has nothing to apply to: an error).
std::optional<roam_host::AnyScene> load_scene_option(const std::string& scene,
                                                     const std::string& method);

/// "a,b,c,…" with exactly one finite number per name; the option and the names (joined:
/// "XMIN,XMAX,YMIN,YMAX") appear in the error messages.
std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      const std::vector<std::string>& names);

/// A number option within its documented range, else an InputError naming the option and the
/// range: "OPTION: must be a finite number > LO and <= HI UNIT (got V)" (">= LO" unless
/// `lo_open`). Keeps timeouts and rates from overflowing (int64 µs) or switching a check off
/// by being huge.
void check_option_range(double value, const std::string& option, double lo, double hi,
                        const std::string& unit, bool lo_open);

/// A number option's documented range: what --help says (range_text) and what the check
/// enforces (check_bound) come from one table per command.
struct OptionBound {
  const char* option;
  double lo, hi;
  const char* unit;
  bool lo_open;  ///< "> lo" rather than ">= lo"
};
/// check_option_range with `option`'s entry of `bounds` (a logic_error if it has none).
void check_bound(const OptionBound* bounds, std::size_t count, double value, const char* option);
/// " (> LO, <= HI UNIT)" or " (LO..HI UNIT)" for `option`'s --help text ("" if it has none).
std::string range_text(const OptionBound* bounds, std::size_t count, const char* option);

/// An output file written at the end of a long run, checked before the run starts (so that a
/// missing or read-only directory is not found only at the end): a file can be created next
/// to `path`, as the final atomic write does, and `path` is no directory. InputError
/// "OPTION PATH: what".
void check_output_destination(const std::string& path, const std::string& option);

/// `--range XMIN,XMAX,YMIN,YMAX`.
roam_host::PlotRange parse_range_option(const std::string& text, const std::string& option);

}  // namespace roam_cli

#endif  // ROAM_CLI_OPTIONS_HPP_INCLUDED
