// roam_schema/atomic_file.hpp — outputs appear whole or not at all.
//
// A writer fills a temporary file next to the destination (same directory, so the final
// rename stays on one file system and is atomic); only when it finished without error is the
// temporary synced to disk (fsync) and renamed over the destination, and then the directory
// synced, so that even after a crash the destination is the old file or the whole new one. On
// error the temporary is removed and nothing at the destination changes.
//
// Inputs, too, are bounded here: no reader takes a file over kMaxInputFileBytes (256 MiB).
#ifndef ROAM_SCHEMA_ATOMIC_FILE_HPP_INCLUDED
#define ROAM_SCHEMA_ATOMIC_FILE_HPP_INCLUDED

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace roam_host {

/// Calls `write(temporary_path)`, fsyncs the temporary, renames it to `destination` and fsyncs
/// the directory. Throws InputError naming the destination when its directory is missing or
/// an fsync or the rename fails; exceptions from `write` propagate after the temporary is
/// removed.
void write_file_atomically(const std::filesystem::path& destination,
                           const std::function<void(const std::filesystem::path&)>& write);

/// `content` to `destination`, atomically.
void write_text_file_atomically(const std::filesystem::path& destination, std::string_view content);

/// The largest input file any roam tool reads (scene, model, points, demonstrations, MAT).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t(256) << 20;

/// InputError `file: N bytes, over the 256 MiB limit of an input file` when `file` is a regular
/// file larger than kMaxInputFileBytes; nothing for other files (the reader reports those).
void check_input_file_size(const std::filesystem::path& file);

/// The whole file as bytes; InputError naming the file when it cannot be read or is over
/// kMaxInputFileBytes.
std::string read_text_file(const std::filesystem::path& file);

}  // namespace roam_host

#endif  // ROAM_SCHEMA_ATOMIC_FILE_HPP_INCLUDED
