#include "roam_schema/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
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
    fs::rename(temporary, destination, ec);
    if (ec) throw InputError(destination.string() + ": cannot write: " + ec.message());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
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

std::string read_text_file(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file.string() + ": is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw InputError(file.string() + ": read failed");
  return content.str();
}

}  // namespace roam_host
