// libmatio, wrapped: RAII handles, descriptions for messages, and the checks that keep
// libmatio from trusting a damaged file.
#include "matio_reader.hpp"

#include <cmath>
#include <limits>

#include "loader_support.hpp"
#include "mat_integrity.hpp"

namespace roam_host::detail {

namespace {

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

}  // namespace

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

CheckedMatFile open_checked_mat_file(const std::string& path) {
  require_regular_file(path);
  CheckedMatFile file;
  file.limit = check_mat_file_integrity(path);
  file.mat.reset(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!file.mat) fail(path, "libmatio cannot open it as a MAT-file (damaged header?)");
  return file;
}

bool has_variable(const CheckedMatFile& file, const char* name) {
  return MatVar{Mat_VarReadInfo(file.mat.get(), name)} != nullptr;
}

// Headers first (no data): they must not claim more than the file holds.
MatVar read_checked_variable(const std::string& path, const CheckedMatFile& file,
                             const char* name) {
  if (const MatVar info{Mat_VarReadInfo(file.mat.get(), name)}) {
    check_claimed_sizes(path, *info, name, file.limit);
  }
  return MatVar{Mat_VarRead(file.mat.get(), name)};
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

std::string holdings(mat_t* mat) {
  const std::string names = variable_names(mat);
  return names.empty() ? std::string("the file holds no readable variables")
                       : "the file holds: " + names;
}

}  // namespace roam_host::detail
