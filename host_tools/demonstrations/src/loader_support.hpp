// loader_support.hpp — what the demonstration loaders (LASA .mat, CSV) share: the messages,
// the subsampling rules and the file checks. Private to roam_demonstrations.
#ifndef ROAM_DEMONSTRATIONS_LOADER_SUPPORT_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_LOADER_SUPPORT_HPP_INCLUDED

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host::detail {

/// Throws InputError `source: what`.
[[noreturn]] void fail(const std::string& source, const std::string& what);

/// %.17g: two different doubles never print the same (matters for "t not increasing").
std::string number_text(double value);

/// InputError unless `subsample` >= 1.
void check_subsample(int subsample);
/// Samples 0, s, 2s, … of n.
std::size_t subsampled_count(std::size_t n, int subsample);
/// Empty when the `n` samples of a demo, subsampled, leave enough; else what is wrong.
std::string too_few_samples(std::size_t n, int subsample);

/// The 1-based demo numbers to load out of `available` (`demos` empty: all, in order);
/// InputError naming `source` for a number out of range or given twice.
std::vector<int> select_demos(const std::string& source, const std::vector<int>& demos,
                              std::size_t available);

/// Samples 0, s, 2s, … of a demo of n samples as the MAT-files store it, column-major:
/// sample k's position at position[k·stride + d], its velocity at velocity[k·stride + d], its
/// time at t[k] (t null: k·dt). end_position is sample n − 1's position.
struct MatSamples {
  const double* position = nullptr;
  const double* velocity = nullptr;
  std::size_t stride = 0;
  const double* t = nullptr;
  double dt = 0.0;
  std::size_t count = 0;
};
Demonstration subsample_demo(const MatSamples& samples, std::size_t dim, int subsample);

/// Missing files and directories get their own message instead of the reader's vaguer one (a
/// directory even "opens" as a stream on Linux and fails only on the first read); a file over
/// 256 MiB is refused (roam_schema/atomic_file.hpp, kMaxInputFileBytes).
void require_regular_file(const std::string& path);

/// Where from_chars must start: past the leading '+' that strtod and spreadsheets write ("+-1"
/// stays refused).
const char* skip_plus(std::string_view text);

}  // namespace roam_host::detail

#endif  // ROAM_DEMONSTRATIONS_LOADER_SUPPORT_HPP_INCLUDED
