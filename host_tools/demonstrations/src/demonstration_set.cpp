// DemonstrationSet's hash, the --demos list, and the helpers both loaders share.
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "loader_support.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"

namespace roam_host {

namespace fs = std::filesystem;

namespace detail {

void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void check_subsample(int subsample) {
  if (subsample < 1) {
    throw InputError("subsample must be at least 1 (got " + std::to_string(subsample) + ")");
  }
}

std::size_t subsampled_count(std::size_t n, int subsample) {
  const auto s = static_cast<std::size_t>(subsample);
  return (n + s - 1) / s;
}

std::string too_few_samples(std::size_t n, int subsample) {
  const std::size_t kept = subsampled_count(n, subsample);
  if (kept >= 2) return "";
  if (subsample == 1) return "has " + std::to_string(n) + " sample(s), needs at least 2";
  return std::to_string(n) + " samples, subsampled by " + std::to_string(subsample) + ", leave " +
         std::to_string(kept) + " (need at least 2)";
}

void require_regular_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) fail(path, "no such file");
  if (status.type() == fs::file_type::directory) fail(path, "is a directory, not a file");
  check_input_file_size(path);  // over 256 MiB: refused before anything is read
}


std::vector<int> select_demos(const std::string& source, const std::vector<int>& demos,
                              std::size_t available) {
  std::vector<int> selected = demos;
  if (selected.empty()) {
    for (std::size_t i = 1; i <= available; ++i) selected.push_back(static_cast<int>(i));
  }
  std::vector<bool> seen(available, false);
  for (int index : selected) {
    if (index < 1 || static_cast<std::size_t>(index) > available) {
      fail(source, "demo " + std::to_string(index) + " out of range: the file has " +
                       std::to_string(available) + " demos (1.." + std::to_string(available) +
                       ")");
    }
    if (seen[static_cast<std::size_t>(index - 1)]) {
      fail(source, "demo " + std::to_string(index) + " selected twice");
    }
    seen[static_cast<std::size_t>(index - 1)] = true;
  }
  return selected;
}

Demonstration subsample_demo(const MatSamples& s, std::size_t dim, int subsample) {
  const auto step = static_cast<std::size_t>(subsample);
  const std::size_t kept = subsampled_count(s.count, subsample);
  Demonstration demo;
  const double* last = s.position + (s.count - 1) * s.stride;
  demo.end_position.assign(last, last + dim);
  demo.t.reserve(kept);
  demo.position.reserve(kept * dim);
  demo.velocity.reserve(kept * dim);
  for (std::size_t k = 0; k < s.count; k += step) {
    demo.t.push_back(s.t != nullptr ? s.t[k] : static_cast<double>(k) * s.dt);
    for (std::size_t d = 0; d < dim; ++d) {
      demo.position.push_back(s.position[k * s.stride + d]);
      demo.velocity.push_back(s.velocity[k * s.stride + d]);
    }
  }
  return demo;
}

const char* skip_plus(std::string_view text) {
  const bool plus = text.size() >= 2 && text[0] == '+' && text[1] != '-';
  return plus ? text.data() + 1 : text.data();
}

}  // namespace detail

namespace {

// Every number goes in as the little-endian bytes of its bit pattern (a double's IEEE-754 bits),
// whatever the host's byte order, so every host computes the same hash.
class Fnv1a64 {
 public:
  void add(std::uint64_t value) {
    for (int i = 0; i < 8; ++i) {
      hash_ ^= (value >> (8 * i)) & 0xFFu;
      hash_ *= 1099511628211ull;
    }
  }
  void add(double value) {
    std::uint64_t bits = 0;
    static_assert(sizeof bits == sizeof value, "IEEE-754 binary64 expected");
    std::memcpy(&bits, &value, sizeof bits);
    add(bits);
  }
  void add(const std::vector<double>& values) {
    for (double v : values) add(v);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

}  // namespace

// ---- DemonstrationSet --------------------------------------------------------------------------

std::uint64_t DemonstrationSet::hash() const {
  Fnv1a64 h;
  h.add(static_cast<std::uint64_t>(dimension));
  h.add(static_cast<std::uint64_t>(demos.size()));
  for (const Demonstration& demo : demos) {
    h.add(static_cast<std::uint64_t>(demo.size()));
    h.add(demo.t);
    h.add(demo.position);
    h.add(demo.velocity);
  }
  return h.value();
}

// ---- --demos -----------------------------------------------------------------------------------

std::vector<int> parse_demo_list(const std::string& text) {
  const auto failure = [&](const std::string& what) {
    throw InputError("--demos: " + what + " (expected 1-based demo numbers such as 1,2,5, got \"" +
                     text + "\")");
  };
  if (trim_csv_cell(text).empty()) failure("no demo numbers");
  std::vector<int> list;
  for (const std::string_view item : split_csv_line(text)) {
    if (item.empty()) failure("empty item");
    int value = 0;
    const char* end = item.data() + item.size();
    const auto result = std::from_chars(detail::skip_plus(item), end, value);
    if (result.ec != std::errc() || result.ptr != end) {
      failure("\"" + std::string(item) + "\" is not a demo number");
    }
    if (value < 1) failure("demo numbers start at 1 (got " + std::to_string(value) + ")");
    for (int earlier : list) {
      if (earlier == value) failure("demo " + std::to_string(value) + " listed twice");
    }
    list.push_back(value);
  }
  return list;
}

}  // namespace roam_host
