#include "roam_schema/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "roam_schema/errors.hpp"

namespace roam_host {

namespace fs = std::filesystem;

namespace {

// Unique within the process (counter) and across concurrent processes (pid), hidden (dot).
fs::path temporary_path_for(const fs::path& destination) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream name;
  name << '.' << destination.filename().string() << ".tmp." << ::getpid() << '.' << counter++;
  return destination.parent_path() / name.str();
}

// fsync(2) of `path` (a file or a directory), retried on EINTR; false with errno set on error.
bool sync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  int rc = 0;
  do {
    rc = ::fsync(fd);
  } while (rc != 0 && errno == EINTR);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return rc == 0;
}

}  // namespace

void write_file_atomically(const fs::path& destination,
                           const std::function<void(const fs::path&)>& write) {
  if (destination.filename().empty()) {
    throw InputError(destination.string() + ": not a file name");
  }
  const fs::path parent = destination.parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError(destination.string() + ": directory " + parent.string() + " does not exist");
  }
  const fs::path temporary = temporary_path_for(destination);
  try {
    write(temporary);
    // The content is on disk before the name points to it: after a crash or a power loss the
    // destination is the old file or the whole new one, never a truncated one.
    if (!sync_path(temporary, 0)) {
      const int error = errno;
      throw InputError(destination.string() + ": cannot write: fsync: " + std::strerror(error));
    }
    fs::rename(temporary, destination, ec);
    if (ec) throw InputError(destination.string() + ": cannot write: " + ec.message());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  // And the rename itself is on disk (the directory entry).
  if (!sync_path(parent.empty() ? fs::path(".") : parent, O_DIRECTORY)) {
    const int error = errno;
    throw InputError(destination.string() + ": written, but fsync of its directory failed: " +
                     std::strerror(error));
  }
}

void write_text_file_atomically(const fs::path& destination, std::string_view content) {
  write_file_atomically(destination, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError(destination.string() + ": cannot write: " + std::strerror(errno));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw InputError(destination.string() + ": write failed");
  });
}

namespace {

std::string over_the_limit(const fs::path& file, const std::string& size) {
  return file.string() + ": " + size + ", over the 256 MiB limit of an input file";
}

}  // namespace

void check_input_file_size(const fs::path& file) {
  static_assert(kMaxInputFileBytes == std::uintmax_t(256) << 20, "the messages say 256 MiB");
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return;  // a pipe has no size (read_text_file counts)
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!ec && size > kMaxInputFileBytes) {
    throw InputError(over_the_limit(file, std::to_string(size) + " bytes"));
  }
}

std::string read_text_file(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file.string() + ": is a directory");
  check_input_file_size(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open: " + std::strerror(errno));
  // Read in pieces up to the limit: a pipe or a growing file has no size to check first.
  std::string content;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    content.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (content.size() > kMaxInputFileBytes) {
      throw InputError(
          over_the_limit(file, "more than " + std::to_string(kMaxInputFileBytes) + " bytes"));
    }
  }
  if (in.bad()) throw InputError(file.string() + ": read failed");
  return content;
}

}  // namespace roam_host
