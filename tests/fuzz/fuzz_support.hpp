// fuzz_support.hpp — what the libFuzzer targets of tests/fuzz/ share: a check that aborts with a
// message (libFuzzer then saves the input as a crash artifact), an in-memory file for readers
// that only take a path, and a reader that turns fuzz bytes into scalars.
#ifndef ROAM_FUZZ_SUPPORT_HPP_INCLUDED
#define ROAM_FUZZ_SUPPORT_HPP_INCLUDED

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

namespace roam_fuzz {

/// A violated property: print it and abort, so that libFuzzer reports the input.
[[noreturn]] inline void violated(const char* file, int line, const std::string& what) {
  std::fprintf(stderr, "\n%s:%d: fuzz property violated: %s\n", file, line, what.c_str());
  std::fflush(stderr);
  std::abort();
}

#define ROAM_FUZZ_CHECK(condition, message)                                    \
  do {                                                                         \
    if (!(condition)) ::roam_fuzz::violated(__FILE__, __LINE__, (message));    \
  } while (false)

/// A file for readers that open a path, one per process (parallel jobs do not clash). By
/// default an anonymous in-memory file (memfd) at /proc/self/fd/N: no disk traffic, nothing
/// left behind. `on_disk` makes it a real temporary file in $TMPDIR (or /tmp), removed at exit,
/// for libraries that resolve the path (HDF5, behind libmatio's v7.3 files, cannot open a memfd).
class MemoryFile {
 public:
  explicit MemoryFile(bool on_disk = false) : on_disk_(on_disk) {
    if (on_disk) {
      const char* dir = std::getenv("TMPDIR");
      std::string pattern = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/roam-fuzz-XXXXXX";
      fd_ = mkstemp(pattern.data());
      path_ = pattern;
    } else {
      fd_ = memfd_create("roam-fuzz", 0);
      path_ = "/proc/self/fd/" + std::to_string(fd_);
    }
    if (fd_ < 0) violated(__FILE__, __LINE__, "cannot create the input file");
  }
  ~MemoryFile() {
    close(fd_);
    if (on_disk_) unlink(path_.c_str());
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  /// Replaces the content; readers opening path() afterwards see exactly these bytes.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    if (ftruncate(fd_, 0) != 0) violated(__FILE__, __LINE__, "ftruncate failed");
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = pwrite(fd_, data + done, size - done, static_cast<off_t>(done));
      if (n <= 0) violated(__FILE__, __LINE__, "pwrite failed");
      done += static_cast<std::size_t>(n);
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  bool on_disk_;
  int fd_ = -1;
  std::string path_;
};

/// Fuzz bytes as a stream of values; past the end every read gives zeros.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  bool empty() const { return at_ >= size_; }

  template <typename T>
  T raw() {
    unsigned char bytes[sizeof(T)] = {};
    for (unsigned char& b : bytes) b = byte();
    T value;
    std::memcpy(&value, bytes, sizeof value);
    return value;
  }

  /// One double, by a tag byte: the raw bits of a double or of a float (NaN, ±Inf, denormals
  /// and huge values appear), a small fraction (|v| < 128, where the geometry is interesting),
  /// or one of the special values the core documents behaviour for.
  double number() {
    const std::uint8_t tag = byte();
    switch (tag & 3u) {
      case 0:
        return raw<double>();
      case 1:
        return static_cast<double>(raw<float>());
      case 2:
        return static_cast<double>(raw<std::int16_t>()) / 256.0;
      default: {
        static const double specials[] = {0.0,
                                          -0.0,
                                          1.0,
                                          -1.0,
                                          0.5,
                                          2.0,
                                          1e-300,
                                          1e300,
                                          std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::infinity(),
                                          -std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::denorm_min(),
                                          std::numeric_limits<double>::min(),
                                          std::numeric_limits<double>::max(),
                                          std::numeric_limits<double>::lowest(),
                                          std::numeric_limits<double>::epsilon(),
                                          3.4028234663852886e38,
                                          1.1754943508222875e-38,
                                          1.5707963267948966,
                                          3.141592653589793,
                                          1e6,
                                          1e-6,
                                          1e-12,
                                          32768.0};
        constexpr std::size_t n = sizeof specials / sizeof specials[0];
        return specials[(tag >> 2) % n];
      }
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

inline bool finite_vector(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace roam_fuzz

#endif  // ROAM_FUZZ_SUPPORT_HPP_INCLUDED
