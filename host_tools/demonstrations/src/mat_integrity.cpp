#include "mat_integrity.hpp"

#include <matio.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "loader_support.hpp"

namespace roam_host::detail {

namespace fs = std::filesystem;

namespace {

// A variable bigger than this (inflated) is no LASA demonstration file (those hold ~1 MB).
constexpr std::size_t kMaxCheckedElement = std::size_t(256) << 20;

// Inflates one miCOMPRESSED element to its end: zlib's own checks (valid codes, the Adler-32 of
// the whole stream) and the inflated size; its first kMaxCheckedElement bytes are kept in
// `kept` for the structure check. Empty string when it is intact.
std::string zlib_stream_problem(const std::vector<unsigned char>& compressed,
                                std::uintmax_t& inflated_size, std::vector<unsigned char>& kept) {
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) return "zlib: cannot start";
  std::vector<unsigned char> scratch(1 << 16);
  stream.next_in = const_cast<unsigned char*>(compressed.data());  // zlib's API is not const
  stream.avail_in = static_cast<uInt>(compressed.size());
  int status = Z_OK;
  while (status == Z_OK) {
    stream.next_out = scratch.data();
    stream.avail_out = static_cast<uInt>(scratch.size());
    status = inflate(&stream, Z_NO_FLUSH);
    // The first kMaxCheckedElement bytes are kept for elements_structure_problem.
    const std::size_t produced = scratch.size() - stream.avail_out;
    const std::size_t room = kMaxCheckedElement > kept.size() ? kMaxCheckedElement - kept.size() : 0;
    kept.insert(kept.end(), scratch.begin(), scratch.begin() + std::ptrdiff_t(std::min(produced, room)));
  }
  std::string problem;
  if (status == Z_BUF_ERROR) {
    problem = "the compressed stream stops before its end";  // input used up: cut short
  } else if (status != Z_STREAM_END) {
    problem = std::string("zlib: ") + (stream.msg != nullptr ? stream.msg : zError(status));
  }
  inflated_size = stream.total_out;
  inflateEnd(&stream);
  return problem;
}

// libmatio sizes allocations from a variable's own numbers before it reads the data behind
// them (Mat_VarReadInfo included): a damaged sub-element length (of a name, of the dimensions)
// or dimensions that claim more cells or fields than the variable's bytes can hold make it
// allocate gigabytes, and no checksum guards an uncompressed file (or a well-formed compressed
// one written that way). So every data element inside a miMATRIX must fit its parent, nested
// matrices (cells, struct fields) alike, and a cell array or struct may claim no more children
// than its bytes can hold (each child is a tagged element of at least 8 bytes). Empty when the
// `size` bytes at `data` — the contents of one miMATRIX element — are sound; else what is not.
std::string matrix_structure_problem(const unsigned char* data, std::size_t size, bool swapped,
                                     int depth) {
  if (depth > 32) return "matrices nested more than 32 deep";
  const auto u32 = [&](std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t byte = swapped ? at + 3 - i : at + i;
      value |= static_cast<std::uint32_t>(data[byte]) << (8 * i);
    }
    return value;
  };
  std::uint32_t array_class = 0;
  std::uintmax_t elements = 1;  // product of the dimensions
  std::uint32_t field_name_length = 0;
  std::uintmax_t children = 0;  // cells, or elements × fields
  std::size_t offset = 0;
  for (int index = 0; offset < size; ++index) {
    // Array flags: libmatio reads them as tag + 8 bytes whatever length they claim, and takes
    // the class from their first word; what follows starts after those 16 bytes.
    if (index == 0) {
      if (size - offset < 16) return "array flags cut short";
      array_class = u32(offset + 8) & 0xFFu;
      offset += 16;
      continue;
    }
    if (size - offset < 8) return "a data element tag cut short";
    std::uint32_t type = u32(offset);
    std::size_t length = 0;
    std::size_t payload = offset + 8;
    std::size_t next = 0;
    if ((type >> 16) != 0) {  // small data element: 2-byte length, 2-byte type, 4 bytes of data
      length = type >> 16;
      type &= 0xFFFFu;
      if (length > 4) return "a small data element of " + std::to_string(length) + " bytes";
      payload = offset + 4;
      next = offset + 8;
    } else {
      length = u32(offset + 4);
      if (length > size - offset - 8) {
        return "a data element of " + std::to_string(length) + " bytes where " +
               std::to_string(size - offset - 8) + " remain";
      }
      next = offset + 8 + ((length + 7) & ~std::size_t(7));
    }
    if (index == 1) {  // dimensions
      for (std::size_t i = 0; i + 4 <= length; i += 4) {
        const std::uintmax_t extent = u32(payload + i);
        // Saturated just above what any child count may be: the test below fails either way.
        if (extent != 0 && elements > std::uintmax_t(size) / extent) {
          elements = std::uintmax_t(size) + 1;
        } else {
          elements *= extent;
        }
      }
    }
    if (array_class == MAT_C_STRUCT && index == 3 && payload + 4 <= size) {
      field_name_length = u32(payload);
    }
    if (array_class == MAT_C_STRUCT && index == 4 && field_name_length > 0) {
      const std::uintmax_t fields = length / field_name_length;
      children = fields != 0 && elements > std::uintmax_t(size) / fields ? std::uintmax_t(size) + 1
                                                                          : elements * fields;
    }
    if (array_class == MAT_C_CELL && index == 1) children = elements;
    if (type == MAT_T_MATRIX && length > 0) {
      const std::string problem =
          matrix_structure_problem(data + offset + 8, length, swapped, depth + 1);
      if (!problem.empty()) return problem;
    }
    offset = std::max(next, offset + 8);
  }
  if (children > size / 8) {
    return "a " + std::string(array_class == MAT_C_CELL ? "cell array" : "struct") +
           " that claims " + std::to_string(children) + " children in " + std::to_string(size) +
           " bytes";
  }
  return "";
}

// The same for a sequence of top-level data elements (what a compressed element inflates to).
std::string elements_structure_problem(const std::vector<unsigned char>& bytes, bool swapped) {
  // One miMATRIX element: its tag, then its contents.
  if (bytes.size() < 8) return "";
  std::uint32_t type = 0, length = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    type |= static_cast<std::uint32_t>(bytes[swapped ? 3 - i : i]) << (8 * i);
    length |= static_cast<std::uint32_t>(bytes[swapped ? 7 - i : 4 + i]) << (8 * i);
  }
  if (type != MAT_T_MATRIX) return "";
  if (length > bytes.size() - 8) {
    return bytes.size() >= kMaxCheckedElement ? "a variable larger than " +
                                                    std::to_string(kMaxCheckedElement >> 20) + " MB"
                                              : "a variable of " + std::to_string(length) +
                                                    " bytes inflates to only " +
                                                    std::to_string(bytes.size() - 8);
  }
  return matrix_structure_problem(bytes.data() + 8, length, swapped, 0);
}

}  // namespace

// The integrity of a MATLAB v5 file, checked before libmatio sees it. libmatio reads a damaged
// file without complaint: after a cut or a garbled stretch of compressed data, the rest comes
// back as empty cells and missing fields, or — when the damage falls into a field we do not
// read, such as the last demo's `acc` — goes unnoticed. Worse, a garbled byte can inflate to
// plausible numbers. So: walk the top-level data elements (8-byte tag: type, byte count), which
// finds every cut, and inflate each compressed one completely: invalid codes and the Adler-32
// of the whole stream catch garbled bytes. It costs one extra decompression of a ~350 kB file.
// v7.3 (HDF5) files are refused: nothing here can vouch for their structure, and HDF5 1.10
// reads out of bounds on damaged ones (found by tests/fuzz/lasa_mat); the LASA files are v5.
// MAT v4 files, which have no header, are refused too: they cannot hold the `demos` cell array,
// and libmatio's v4 fallback "opens" any small file.
// Returns the most bytes any one variable of the file holds (inflated), the bound of
// check_claimed_sizes.
std::uintmax_t check_mat_file_integrity(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read its size (" + ec.message() + ")");
  if (size == 0) fail(path, "empty file, not a MAT-file");

  constexpr std::size_t kHeaderSize = 128;  // 116 text, 8 subsystem offset, 2 version, 2 endian
  std::array<unsigned char, kHeaderSize> header{};
  const std::string not_mat = "not a MATLAB v5 MAT-file (";
  if (size < kHeaderSize) {
    fail(path,
         not_mat + std::to_string(size) + " bytes, shorter than the 128-byte MAT-file header)");
  }
  if (!in.read(reinterpret_cast<char*>(header.data()), kHeaderSize)) fail(path, "read failed");
  // The endian indicator is the 16-bit value 'M'<<8 | 'I' as the writer stored it.
  bool swapped = false;
  if (header[126] == 'M' && header[127] == 'I') {
    swapped = true;
  } else if (!(header[126] == 'I' && header[127] == 'M')) {
    fail(path, not_mat + "no MAT-file header)");
  }
  const auto u16 = [&](std::size_t at) {
    return static_cast<unsigned>(swapped ? header[at] << 8 | header[at + 1]
                                         : header[at] | header[at + 1] << 8);
  };
  const unsigned version = u16(124);
  if (version == 0x0200) {
    fail(path, "a MATLAB v7.3 (HDF5) MAT-file, which roam does not read; save it as v7 or "
               "older (save(..., '-v7')), like the LASA files");
  }
  if (version != 0x0100) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%04x", version);
    fail(path, not_mat + "unknown MAT-file version 0x" + hex + ")");
  }

  std::uintmax_t largest = 0;
  std::uintmax_t offset = kHeaderSize;
  while (offset < size) {
    std::array<unsigned char, 8> tag{};
    if (size - offset < tag.size()) {
      fail(path, "truncated or damaged MAT-file: it ends inside the data element tag at byte " +
                     std::to_string(offset));
    }
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(tag.data()), tag.size())) fail(path, "read failed");
    const auto u32 = [&](std::size_t at) {
      std::uint32_t value = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        const std::size_t byte = swapped ? at + 3 - i : at + i;
        value |= static_cast<std::uint32_t>(tag[byte]) << (8 * i);
      }
      return value;
    };
    const std::uint32_t type = u32(0);
    // A "small data element" packs type and size into the first 4 bytes, data into the next 4.
    const std::uintmax_t length = (type >> 16) != 0 ? 8 : 8 + std::uintmax_t{u32(4)};
    if (length > size - offset) {
      fail(path, "truncated or damaged MAT-file: the data element at byte " +
                     std::to_string(offset) + " runs to byte " + std::to_string(offset + length) +
                     ", but the file has only " + std::to_string(size) + " bytes");
    }
    if (type == MAT_T_COMPRESSED) {
      std::vector<unsigned char> compressed(static_cast<std::size_t>(length - tag.size()));
      if (!in.read(reinterpret_cast<char*>(compressed.data()),
                   static_cast<std::streamsize>(compressed.size()))) {
        fail(path, "read failed");
      }
      std::uintmax_t inflated = 0;
      std::vector<unsigned char> contents;
      const std::string problem = zlib_stream_problem(compressed, inflated, contents);
      if (!problem.empty()) {
        fail(path, "damaged MAT-file: the compressed data element at byte " +
                       std::to_string(offset) + " does not decompress (" + problem + ")");
      }
      const std::string structure = elements_structure_problem(contents, swapped);
      if (!structure.empty()) {
        fail(path, "damaged MAT-file: the compressed data element at byte " +
                       std::to_string(offset) + " holds " + structure);
      }
      largest = std::max(largest, inflated);
    } else {
      if (type == MAT_T_MATRIX && length > tag.size()) {
        std::vector<unsigned char> contents(static_cast<std::size_t>(length - tag.size()));
        if (!in.read(reinterpret_cast<char*>(contents.data()),
                     static_cast<std::streamsize>(contents.size()))) {
          fail(path, "read failed");
        }
        const std::string structure =
            matrix_structure_problem(contents.data(), contents.size(), swapped, 0);
        if (!structure.empty()) {
          fail(path, "damaged MAT-file: the data element at byte " + std::to_string(offset) +
                         " holds " + structure);
        }
      }
      largest = std::max(largest, length);
    }
    offset += length;
  }
  return largest;
}

}  // namespace roam_host::detail
