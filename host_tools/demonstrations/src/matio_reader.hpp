// matio_reader.hpp — libmatio for the MAT-file loaders (LASA, ds-opt): handles that free themselves, a variable
// described for messages, and checks that a container read from a file is whole before
// libmatio's accessors (which trust their argument) are called. Private to roam_demonstrations.
#ifndef ROAM_DEMONSTRATIONS_MATIO_READER_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_MATIO_READER_HPP_INCLUDED

#include <matio.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace roam_host::detail {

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

/// "3×1000 double", "1×1 struct", "complex 2×1000 double", … ("nothing" for NULL).
std::string describe(const matvar_t* var);
/// A rank-2 variable of `rows` × `columns`.
bool has_shape(const matvar_t& var, std::size_t rows, std::size_t columns);

/// Mat_VarGetCell and Mat_VarGetStructFieldByName trust their argument: given a cell array
/// without its cells, or a struct without its fields or field names — as libmatio may read
/// them from a damaged uncompressed file, which no checksum protects — they dereference NULL.
/// These say whether the containers are whole before anything is looked up in them.
bool cells_present(const matvar_t& cells);
bool struct_fields_present(matvar_t& var);

/// InputError (naming `path` and `where`) when `var`, or anything inside it, claims more
/// elements than `limit` bytes can hold (see matio_reader.cpp).
void check_claimed_sizes(const std::string& path, matvar_t& var, const std::string& where,
                         std::uintmax_t limit);

/// A real double matrix of `rows` × n as libmatio read it (column-major).
struct DoubleMatrix {
  const double* data = nullptr;
  std::size_t columns = 0;
};


/// `var` as a real double matrix of `rows` × n, or InputError naming `source` and `where`
/// (e.g. "demos{3}.pos"); `expected` (e.g. "a 2×N double matrix") says what it should be.
DoubleMatrix double_matrix(const std::string& source, const std::string& where, const matvar_t* var,
                           std::size_t rows, const std::string& expected);
/// InputError naming the first non-finite element, MATLAB-style `where(row,column)`.
void require_finite(const std::string& source, const std::string& where, const DoubleMatrix& matrix,
                    std::size_t rows);

/// A MAT-file opened for reading after check_mat_file_integrity (mat_integrity.hpp) passed;
/// `limit` is the bound it returned. InputError naming `path` when it cannot be opened.
struct CheckedMatFile {
  MatFile mat;
  std::uintmax_t limit = 0;
};
CheckedMatFile open_checked_mat_file(const std::string& path);
/// Whether the file has a top-level variable `name` (headers only, nothing read).
bool has_variable(const CheckedMatFile& file, const char* name);
/// Reads the variable `name` after check_claimed_sizes passed on its headers; null when absent.
MatVar read_checked_variable(const std::string& path, const CheckedMatFile& file,
                             const char* name);

/// The names of the top-level variables, for the "no variable demos" message.
std::string variable_names(mat_t* mat);
/// "the file holds: a, b" or "the file holds no readable variables", for those messages.
std::string holdings(mat_t* mat);

}  // namespace roam_host::detail

#endif  // ROAM_DEMONSTRATIONS_MATIO_READER_HPP_INCLUDED
