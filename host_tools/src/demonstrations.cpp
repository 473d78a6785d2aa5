#include "roam_host/demonstrations.hpp"

#include "roam_host/csv_io.hpp"

#include <matio.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <string_view>
#include <system_error>

#include "roam_host/errors.hpp"

namespace roam_host {

namespace fs = std::filesystem;

namespace {

// ---- shared helpers ----------------------------------------------------------------------------

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

[[noreturn]] void fail_at(const std::string& source, std::size_t line, const std::string& what) {
  throw InputError(source + ":" + std::to_string(line) + ": " + what);
}

// %.17g: two different doubles never print the same (matters for "t not increasing").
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

// Samples 0, s, 2s, … of n.
std::size_t subsampled_count(std::size_t n, int subsample) {
  const auto s = static_cast<std::size_t>(subsample);
  return (n + s - 1) / s;
}

// Empty when the `n` samples of a demo, subsampled, leave enough; else what is wrong.
std::string too_few_samples(std::size_t n, int subsample) {
  const std::size_t kept = subsampled_count(n, subsample);
  if (kept >= 2) return "";
  if (subsample == 1) return "has " + std::to_string(n) + " sample(s), needs at least 2";
  return std::to_string(n) + " samples, subsampled by " + std::to_string(subsample) + ", leave " +
         std::to_string(kept) + " (need at least 2)";
}

// Missing files and directories get their own message instead of the reader's vaguer one (a
// directory even "opens" as a stream on Linux and fails only on the first read).
void require_regular_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) fail(path, "no such file");
  if (status.type() == fs::file_type::directory) fail(path, "is a directory, not a file");
}

// ---- MAT-file integrity ------------------------------------------------------------------------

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

// ---- libmatio ----------------------------------------------------------------------------------

// RAII for libmatio handles, so that every error path (all of them throw) frees them. Only
// top-level variables are owned: cells and struct fields belong to their parent variable.
struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct MatVarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, MatVarFreer>;

const char* class_name(matio_classes c) {
  switch (c) {
    case MAT_C_EMPTY:
      return "empty";
    case MAT_C_CELL:
      return "cell";
    case MAT_C_STRUCT:
      return "struct";
    case MAT_C_OBJECT:
      return "object";
    case MAT_C_CHAR:
      return "char";
    case MAT_C_SPARSE:
      return "sparse";
    case MAT_C_DOUBLE:
      return "double";
    case MAT_C_SINGLE:
      return "single";
    case MAT_C_INT8:
      return "int8";
    case MAT_C_UINT8:
      return "uint8";
    case MAT_C_INT16:
      return "int16";
    case MAT_C_UINT16:
      return "uint16";
    case MAT_C_INT32:
      return "int32";
    case MAT_C_UINT32:
      return "uint32";
    case MAT_C_INT64:
      return "int64";
    case MAT_C_UINT64:
      return "uint64";
    case MAT_C_FUNCTION:
      return "function";
    case MAT_C_OPAQUE:
      return "opaque";
  }
  return "unknown";
}

std::string dims_text(const matvar_t& var) {
  if (var.rank <= 0 || var.dims == nullptr) return "0×0";
  std::string text;
  for (int i = 0; i < var.rank; ++i) {
    if (i > 0) text += "×";
    text += std::to_string(var.dims[i]);
  }
  return text;
}

// "3×1000 double", "1×1 struct", "complex 2×1000 double", …
std::string describe(const matvar_t* var) {
  if (var == nullptr) return "nothing";
  if (var->class_type == MAT_C_EMPTY) return "an empty value";
  std::string kind = var->isLogical ? "logical" : class_name(var->class_type);
  return (var->isComplex ? "complex " : "") + dims_text(*var) + " " + kind;
}

bool has_shape(const matvar_t& var, std::size_t rows, std::size_t columns) {
  return var.rank == 2 && var.dims != nullptr && var.dims[0] == rows && var.dims[1] == columns;
}

// The number of elements the dimensions claim; false if it overflows.
bool element_count(const matvar_t& var, std::uintmax_t& count) {
  count = 1;
  if (var.rank > 0 && var.dims == nullptr) return false;
  for (int i = 0; i < var.rank; ++i) {
    const std::uintmax_t extent = var.dims[i];
    if (extent != 0 && count > std::numeric_limits<std::uintmax_t>::max() / extent) return false;
    count *= extent;
  }
  return true;
}

// Whether `var.data` holds `pointers` child pointers, as cells and structs keep their children.
bool child_pointers_present(const matvar_t& var, std::uintmax_t pointers) {
  return var.data != nullptr && var.nbytes / sizeof(matvar_t*) >= pointers;
}

// Mat_VarGetCell and Mat_VarGetStructFieldByName trust their argument: given a cell array
// without its cells, or a struct without its fields or field names — as libmatio may read them
// from a damaged uncompressed file, which no checksum protects — they dereference NULL. These
// say whether the containers are whole before anything is looked up in them.
bool cells_present(const matvar_t& cells) {
  std::uintmax_t count = 0;
  return element_count(cells, count) && child_pointers_present(cells, count);
}

bool struct_fields_present(matvar_t& var) {
  const unsigned fields = Mat_VarGetNumberOfFields(&var);
  char* const* names = Mat_VarGetStructFieldnames(&var);
  std::uintmax_t count = 0;
  if (fields == 0 || names == nullptr || !element_count(var, count)) return false;
  if (count > std::numeric_limits<std::uintmax_t>::max() / fields) return false;
  if (!child_pointers_present(var, count * fields)) return false;
  for (unsigned i = 0; i < fields; ++i) {
    if (names[i] == nullptr) return false;
  }
  return true;
}

// libmatio allocates what a variable's dimensions claim before it reads the data, so in an
// uncompressed file (no checksum) one damaged dimension makes it allocate gigabytes and hand
// back uninitialised numbers. Walked on the header-only tree of Mat_VarReadInfo: every element
// stored takes at least one byte, so no variable may claim more elements than `limit`, the
// bytes of the largest data element of the file.
void check_claimed_sizes(const std::string& path, matvar_t& var, const std::string& where,
                         std::uintmax_t limit) {
  if (var.rank < 0 || (var.rank > 0 && var.dims == nullptr)) {
    fail(path, "damaged MAT-file: " + where + " has no dimensions");
  }
  std::uintmax_t elements = 1;
  bool too_many = false;
  for (int i = 0; i < var.rank; ++i) {
    const std::uintmax_t extent = var.dims[i];
    if (extent != 0 && elements > limit / extent) {
      too_many = true;
    } else {
      elements *= extent;
    }
  }
  if (!too_many && var.class_type == MAT_C_STRUCT) {
    const unsigned fields = Mat_VarGetNumberOfFields(&var);
    too_many = fields != 0 && elements > limit / fields;
  }
  if (too_many || elements > limit) {
    fail(path, "damaged MAT-file: " + where + " claims to be " + dims_text(var) + " " +
                   class_name(var.class_type) + ", more than the file's " + std::to_string(limit) +
                   " bytes of data can hold");
  }
  if (var.class_type == MAT_C_CELL && cells_present(var)) {
    for (std::uintmax_t i = 0; i < elements; ++i) {
      matvar_t* cell = static_cast<matvar_t**>(var.data)[i];
      if (cell != nullptr) {
        check_claimed_sizes(path, *cell, where + "{" + std::to_string(i + 1) + "}", limit);
      }
    }
  } else if (var.class_type == MAT_C_STRUCT && struct_fields_present(var)) {
    const unsigned fields = Mat_VarGetNumberOfFields(&var);
    char* const* names = Mat_VarGetStructFieldnames(&var);
    for (std::uintmax_t i = 0; i < elements; ++i) {
      for (unsigned f = 0; f < fields; ++f) {
        matvar_t* field = static_cast<matvar_t**>(var.data)[i * fields + f];
        const std::string index = elements == 1 ? "" : "(" + std::to_string(i + 1) + ")";
        if (field != nullptr) {
          check_claimed_sizes(path, *field, where + index + "." + names[f], limit);
        }
      }
    }
  }
}

/// A real double matrix of `rows` × n as libmatio read it (column-major).
struct DoubleMatrix {
  const double* data = nullptr;
  std::size_t columns = 0;
};

// `where` is e.g. "demos{3}.pos"; `expected` e.g. "a 2×N double matrix".
DoubleMatrix double_matrix(const std::string& source, const std::string& where, const matvar_t* var,
                           std::size_t rows, const std::string& expected) {
  if (var == nullptr) fail(source, where + ": missing (expected " + expected + ")");
  const bool is_real_double =
      var->class_type == MAT_C_DOUBLE && var->isComplex == 0 && var->isLogical == 0;
  if (!is_real_double || var->rank != 2 || var->dims == nullptr || var->dims[0] != rows) {
    fail(source, where + ": expected " + expected + ", got " + describe(var));
  }
  DoubleMatrix matrix;
  matrix.columns = var->dims[1];
  const std::size_t count = rows * matrix.columns;
  if (count == 0) return matrix;
  // The data must be there and really be doubles (libmatio converts on read; a variable it
  // failed to read has no data — the integrity check should have caught that already).
  if (var->data == nullptr || var->data_type != MAT_T_DOUBLE ||
      var->nbytes < count * sizeof(double)) {
    fail(source, where + ": " + dims_text(*var) +
                     " double without its data (is the file truncated or damaged?)");
  }
  matrix.data = static_cast<const double*>(var->data);
  return matrix;
}

void require_finite(const std::string& source, const std::string& where, const DoubleMatrix& matrix,
                    std::size_t rows) {
  for (std::size_t k = 0; k < matrix.columns; ++k) {
    for (std::size_t r = 0; r < rows; ++r) {
      const double value = matrix.data[k * rows + r];
      if (!std::isfinite(value)) {
        fail(source, where + "(" + std::to_string(r + 1) + "," + std::to_string(k + 1) +
                         "): not finite (" + number_text(value) + ")");
      }
    }
  }
}

// The names of the top-level variables, for the "no variable demos" message.
std::string variable_names(mat_t* mat) {
  std::string names;
  if (Mat_Rewind(mat) != 0) return names;
  while (MatVar var{Mat_VarReadNextInfo(mat)}) {
    if (!names.empty()) names += ", ";
    names += var->name != nullptr ? var->name : "(unnamed)";
  }
  return names;
}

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

// ---- CSV ---------------------------------------------------------------------------------------

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split_cells(std::string_view text) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(text.substr(start)));
      return cells;
    }
    cells.push_back(trim(text.substr(start, comma - start)));
    start = comma + 1;
  }
}

// from_chars refuses the leading '+' that strtod and spreadsheets write ("+-1" stays refused).
const char* skip_plus(std::string_view text) {
  const bool plus = text.size() >= 2 && text[0] == '+' && text[1] != '-';
  return plus ? text.data() + 1 : text.data();
}

// Names the column in messages: `column 3 (x): not a number "abc"`.
std::string column_text(std::size_t column, std::string_view name) {
  return "column " + std::to_string(column + 1) + " (" + std::string(name) + "): ";
}

long long parse_demo_id(std::string_view cell, const std::string& source, std::size_t line) {
  const std::string where = column_text(0, "demo");
  if (cell.empty()) fail_at(source, line, where + "empty cell");
  long long id = 0;
  const char* end = cell.data() + cell.size();
  const auto result = std::from_chars(skip_plus(cell), end, id);
  if (result.ec != std::errc() || result.ptr != end) {
    fail_at(source, line, where + "demo id must be an integer (got \"" + std::string(cell) + "\")");
  }
  return id;
}

double parse_number(std::string_view cell, const std::string& source, std::size_t line,
                    std::size_t column, std::string_view name) {
  return parse_csv_number(cell, source, line, column_text(column, name));
}

struct CsvLayout {
  int dimension = 0;
  bool has_velocity = false;
  std::vector<std::string> columns;
};

// The four accepted headers.
const std::vector<CsvLayout>& csv_layouts() {
  static const std::vector<CsvLayout> layouts = {
      {2, false, {"demo", "t", "x", "y"}},
      {3, false, {"demo", "t", "x", "y", "z"}},
      {2, true, {"demo", "t", "x", "y", "vx", "vy"}},
      {3, true, {"demo", "t", "x", "y", "z", "vx", "vy", "vz"}},
  };
  return layouts;
}

const CsvLayout& csv_layout_of(std::string_view header, const std::string& source) {
  const std::vector<std::string_view> cells = split_cells(header);
  for (const CsvLayout& layout : csv_layouts()) {
    if (cells.size() != layout.columns.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < cells.size() && same; ++i) same = cells[i] == layout.columns[i];
    if (same) return layout;
  }
  fail_at(source, 1,
          "header must be \"demo,t,x,y[,z]\" or \"demo,t,x,y[,z],vx,vy[,vz]\" (2D or 3D "
          "demonstrations; got \"" +
              std::string(header) + "\")");
}

// A demo being read: its rows so far and where they started.
struct CsvDemo {
  long long id = 0;
  std::size_t first_line = 0;
  Demonstration samples;
};

// Checks a complete demo, computes velocities if the file had none, subsamples. The rows of a
// demo are contiguous and blank lines only trail, so row i is on line first_line + i.
Demonstration finish_csv_demo(CsvDemo demo, const CsvLayout& layout, const std::string& source,
                              int subsample) {
  const std::size_t n = demo.samples.size();
  const auto dim = static_cast<std::size_t>(layout.dimension);
  const std::string name = "demo " + std::to_string(demo.id);
  if (n < 2) {
    fail_at(source, demo.first_line,
            name + " has a single row (a demonstration needs at least 2 samples)");
  }
  if (!layout.has_velocity) {
    // Forward differences; the last sample's velocity stays zero, as in the LASA files.
    std::vector<double>& v = demo.samples.velocity;
    const std::vector<double>& p = demo.samples.position;
    const std::vector<double>& t = demo.samples.t;
    v.assign(n * dim, 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (std::size_t d = 0; d < dim; ++d) {
        v[i * dim + d] = (p[(i + 1) * dim + d] - p[i * dim + d]) / (t[i + 1] - t[i]);
        if (!std::isfinite(v[i * dim + d])) {
          fail_at(source, demo.first_line + i,
                  name + ": the velocity to the next row is not finite (time step " +
                      number_text(t[i + 1] - t[i]) + " too small?)");
        }
      }
    }
  }
  const std::string too_few = too_few_samples(n, subsample);
  if (!too_few.empty()) fail_at(source, demo.first_line, name + ": " + too_few);
  demo.samples.end_position.assign(demo.samples.position.end() - std::ptrdiff_t(dim),
                                   demo.samples.position.end());
  if (subsample == 1) return std::move(demo.samples);
  Demonstration out;
  out.end_position = demo.samples.end_position;
  const auto step = static_cast<std::size_t>(subsample);
  for (std::size_t i = 0; i < n; i += step) {
    out.t.push_back(demo.samples.t[i]);
    for (std::size_t d = 0; d < dim; ++d) {
      out.position.push_back(demo.samples.position[i * dim + d]);
      out.velocity.push_back(demo.samples.velocity[i * dim + d]);
    }
  }
  return out;
}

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

// ---- LASA --------------------------------------------------------------------------------------

DemonstrationSet load_lasa(const std::string& path, const std::vector<int>& demos, int subsample) {
  check_subsample(subsample);
  require_regular_file(path);
  const std::uintmax_t limit = check_mat_file_integrity(path);

  const MatFile mat{Mat_Open(path.c_str(), MAT_ACC_RDONLY)};
  if (!mat) fail(path, "libmatio cannot open it as a MAT-file (damaged header?)");
  // Headers first (no data): they must not claim more than the file holds.
  if (const MatVar info{Mat_VarReadInfo(mat.get(), "demos")}) {
    check_claimed_sizes(path, *info, "demos", limit);
  }
  const MatVar cells{Mat_VarRead(mat.get(), "demos")};
  if (!cells) {
    const std::string names = variable_names(mat.get());
    fail(path, "no variable \"demos\" (" +
                   (names.empty() ? std::string("the file holds no readable variables")
                                  : "the file holds: " + names) +
                   "); expected a LASA handwriting file");
  }
  if (cells->class_type != MAT_C_CELL || cells->rank != 2 || cells->dims == nullptr ||
      cells->dims[0] != 1 || cells->dims[1] == 0) {
    fail(path, "demos: expected a 1×N cell array, got " + describe(cells.get()));
  }
  const std::size_t available = cells->dims[1];
  if (!cells_present(*cells)) {
    fail(path, "demos: a 1×" + std::to_string(available) +
                   " cell array without its cells (is the file damaged?)");
  }

  std::vector<int> selected = demos;
  if (selected.empty()) {
    for (std::size_t i = 1; i <= available; ++i) selected.push_back(static_cast<int>(i));
  }
  std::vector<bool> seen(available, false);
  for (int index : selected) {
    if (index < 1 || static_cast<std::size_t>(index) > available) {
      fail(path, "demo " + std::to_string(index) + " out of range: the file has " +
                     std::to_string(available) + " demos (1.." + std::to_string(available) + ")");
    }
    if (seen[static_cast<std::size_t>(index - 1)]) {
      fail(path, "demo " + std::to_string(index) + " selected twice");
    }
    seen[static_cast<std::size_t>(index - 1)] = true;
  }

  DemonstrationSet set;
  set.dimension = 2;
  set.source = path;
  const std::size_t dim = 2;
  const auto step = static_cast<std::size_t>(subsample);
  for (int index : selected) {
    const std::string name = "demos{" + std::to_string(index) + "}";
    matvar_t* cell = Mat_VarGetCell(cells.get(), index - 1);  // owned by `cells`
    if (cell == nullptr || cell->class_type != MAT_C_STRUCT || !has_shape(*cell, 1, 1)) {
      fail(path, name + ": expected a 1×1 struct, got " + describe(cell));
    }
    if (!struct_fields_present(*cell)) {
      fail(path, name + ": a struct without fields (is the file damaged?)");
    }
    const auto field = [&](const char* field_name) {
      return Mat_VarGetStructFieldByName(cell, field_name, 0);  // owned by `cells`
    };
    const DoubleMatrix pos =
        double_matrix(path, name + ".pos", field("pos"), dim, "a 2×N double matrix");
    const DoubleMatrix vel =
        double_matrix(path, name + ".vel", field("vel"), dim, "a 2×N double matrix");
    const DoubleMatrix t = double_matrix(path, name + ".t", field("t"), 1, "a 1×N double vector");
    const std::string columns = std::to_string(pos.columns);
    if (vel.columns != pos.columns) {
      fail(path, name + ".vel: expected 2×" + columns + " like " + name + ".pos, got 2×" +
                     std::to_string(vel.columns));
    }
    if (t.columns != pos.columns) {
      fail(path, name + ".t: expected 1×" + columns + " like " + name + ".pos, got 1×" +
                     std::to_string(t.columns));
    }
    require_finite(path, name + ".pos", pos, dim);
    require_finite(path, name + ".vel", vel, dim);
    require_finite(path, name + ".t", t, 1);
    for (std::size_t k = 1; k < t.columns; ++k) {
      if (!(t.data[k] > t.data[k - 1])) {
        fail(path, name + ".t(" + std::to_string(k + 1) + "): not increasing (t(" +
                       std::to_string(k) + ") = " + number_text(t.data[k - 1]) + ", t(" +
                       std::to_string(k + 1) + ") = " + number_text(t.data[k]) + ")");
      }
    }
    const std::string too_few = too_few_samples(pos.columns, subsample);
    if (!too_few.empty()) fail(path, name + ": " + too_few);
    const std::size_t kept = subsampled_count(pos.columns, subsample);

    // Column-major 2×n is already row-major [n][2]: sample k is data[2k], data[2k+1].
    Demonstration demo;
    demo.end_position.assign(pos.data + (pos.columns - 1) * dim, pos.data + pos.columns * dim);
    demo.t.reserve(kept);
    demo.position.reserve(kept * dim);
    demo.velocity.reserve(kept * dim);
    for (std::size_t k = 0; k < pos.columns; k += step) {
      demo.t.push_back(t.data[k]);
      for (std::size_t d = 0; d < dim; ++d) {
        demo.position.push_back(pos.data[k * dim + d]);
        demo.velocity.push_back(vel.data[k * dim + d]);
      }
    }
    set.demos.push_back(std::move(demo));
  }
  return set;
}

// ---- CSV ---------------------------------------------------------------------------------------

DemonstrationSet parse_demonstration_csv(std::istream& in, const std::string& source,
                                         int subsample) {
  check_subsample(subsample);
  DemonstrationSet set;
  set.source = source;
  const CsvLayout* layout = nullptr;

  std::map<long long, std::size_t> finished;  // demo id → the last line of its rows
  CsvDemo current;
  bool reading = false;  // `current` holds rows
  std::size_t previous_line = 0;
  std::size_t first_blank_line = 0;  // a blank line is fine only if nothing follows it
  std::string raw;
  std::size_t line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string_view text = raw;
    if (line == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    text = trim(text);
    if (line == 1) {
      layout = &csv_layout_of(text, source);
      set.dimension = layout->dimension;
      continue;
    }
    if (text.empty()) {
      if (first_blank_line == 0) first_blank_line = line;
      continue;
    }
    if (first_blank_line != 0) fail_at(source, first_blank_line, "blank line between rows");

    const std::vector<std::string_view> cells = split_cells(text);
    if (cells.size() != layout->columns.size()) {
      fail_at(source, line,
              "expected " + std::to_string(layout->columns.size()) +
                  " columns like the header (got " + std::to_string(cells.size()) + ")");
    }
    const long long id = parse_demo_id(cells[0], source, line);
    std::vector<double> values(cells.size(), 0.0);
    for (std::size_t c = 1; c < cells.size(); ++c) {
      values[c] = parse_number(cells[c], source, line, c, layout->columns[c]);
    }

    if (!reading || id != current.id) {
      if (reading) {
        finished[current.id] = previous_line;
        set.demos.push_back(finish_csv_demo(std::move(current), *layout, source, subsample));
      }
      const auto earlier = finished.find(id);
      if (earlier != finished.end()) {
        fail_at(source, line,
                "demo " + std::to_string(id) + " again: its rows ended on line " +
                    std::to_string(earlier->second) + " (a demo's rows must be contiguous)");
      }
      current = CsvDemo{};
      current.id = id;
      current.first_line = line;
      reading = true;
    } else if (!(values[1] > current.samples.t.back())) {
      fail_at(source, line,
              "t must increase within demo " + std::to_string(id) + " (" + number_text(values[1]) +
                  " after " + number_text(current.samples.t.back()) + " on line " +
                  std::to_string(previous_line) + ")");
    }
    const auto dim = static_cast<std::size_t>(layout->dimension);
    current.samples.t.push_back(values[1]);
    for (std::size_t d = 0; d < dim; ++d) {
      current.samples.position.push_back(values[2 + d]);
      if (layout->has_velocity) current.samples.velocity.push_back(values[2 + dim + d]);
    }
    previous_line = line;
  }
  if (in.bad()) fail(source, "read failed");
  if (line == 0) fail_at(source, 1, "empty file, expected a header such as \"demo,t,x,y\"");
  if (!reading) fail(source, "no demonstration rows after the header");
  set.demos.push_back(finish_csv_demo(std::move(current), *layout, source, subsample));
  return set;
}

DemonstrationSet load_demonstration_csv(const std::string& path, int subsample) {
  check_subsample(subsample);
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  return parse_demonstration_csv(in, path, subsample);
}

// ---- --demos -----------------------------------------------------------------------------------

std::vector<int> parse_demo_list(const std::string& text) {
  const auto failure = [&](const std::string& what) {
    throw InputError("--demos: " + what + " (expected 1-based demo numbers such as 1,2,5, got \"" +
                     text + "\")");
  };
  if (trim(text).empty()) failure("no demo numbers");
  std::vector<int> list;
  for (const std::string_view item : split_cells(text)) {
    if (item.empty()) failure("empty item");
    int value = 0;
    const char* end = item.data() + item.size();
    const auto result = std::from_chars(skip_plus(item), end, value);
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
