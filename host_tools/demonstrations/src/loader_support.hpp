// loader_support.hpp — what the demonstration loaders (LASA .mat, CSV) share: the messages,
// the subsampling rules and the file checks. Private to roam_demonstrations.
#ifndef ROAM_DEMONSTRATIONS_LOADER_SUPPORT_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_LOADER_SUPPORT_HPP_INCLUDED

#include <cstddef>
#include <string>
#include <string_view>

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

/// Missing files and directories get their own message instead of the reader's vaguer one (a
/// directory even "opens" as a stream on Linux and fails only on the first read); a file over
/// 256 MiB is refused (roam_schema/atomic_file.hpp, kMaxInputFileBytes).
void require_regular_file(const std::string& path);

/// Where from_chars must start: past the leading '+' that strtod and spreadsheets write ("+-1"
/// stays refused).
const char* skip_plus(std::string_view text);

}  // namespace roam_host::detail

#endif  // ROAM_DEMONSTRATIONS_LOADER_SUPPORT_HPP_INCLUDED
