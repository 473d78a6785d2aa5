// LASA handwriting .mat files: integrity check, then libmatio, variables by name.
#include <cmath>
#include <string>
#include <vector>

#include "loader_support.hpp"
#include "matio_reader.hpp"
#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host {

using namespace detail;

DemonstrationSet load_lasa(const std::string& path, const std::vector<int>& demos, int subsample) {
  check_subsample(subsample);
  const CheckedMatFile file = open_checked_mat_file(path);
  const MatVar cells = read_checked_variable(path, file, "demos");
  if (!cells) {
    fail(path, "no variable \"demos\" (" + holdings(file.mat.get()) +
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

  const std::vector<int> selected = select_demos(path, demos, available);

  DemonstrationSet set;
  set.dimension = 2;
  set.source = path;
  const std::size_t dim = 2;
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
    // Column-major 2×n: sample k is data[2k], data[2k+1].
    MatSamples samples;
    samples.position = pos.data;
    samples.velocity = vel.data;
    samples.stride = dim;
    samples.t = t.data;
    samples.count = pos.columns;
    Demonstration demo = subsample_demo(samples, dim, subsample);
    set.demos.push_back(std::move(demo));
  }
  return set;
}

}  // namespace roam_host
