// LASA handwriting .mat files: integrity check, then libmatio, variables by name.
#include <cmath>
#include <string>
#include <vector>

#include "loader_support.hpp"
#include "mat_integrity.hpp"
#include "matio_reader.hpp"
#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host {

using namespace detail;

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

}  // namespace roam_host
