// ds-opt .mat files (cell array `data` of [position; velocity] matrices), the layout detection
// of load_mat, and ds-opt's end point alignment.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "loader_support.hpp"
#include "matio_reader.hpp"
#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host {

using namespace detail;

namespace {

// Seconds per sample: the file's `dt` when it has one, else ds-opt's 0.01 s.
double sample_time(const std::string& path, const CheckedMatFile& file) {
  if (!has_variable(file, "dt")) return 0.01;
  const MatVar dt = read_checked_variable(path, file, "dt");
  const DoubleMatrix m = double_matrix(path, "dt", dt.get(), 1, "a positive 1×1 double");
  if (m.columns != 1 || !(m.data[0] > 0) || !(m.data[0] < 1e300)) {
    fail(path, "dt: expected a positive 1×1 double, got " +
                   (m.columns == 1 ? number_text(m.data[0]) : describe(dt.get())));
  }
  return m.data[0];
}

}  // namespace

DemonstrationSet load_ds_opt(const std::string& path, const std::vector<int>& demos,
                             int subsample) {
  check_subsample(subsample);
  const CheckedMatFile file = open_checked_mat_file(path);
  const MatVar cells = read_checked_variable(path, file, "data");
  if (!cells) {
    fail(path, "no variable \"data\" (" + holdings(file.mat.get()) + "); expected a ds-opt file");
  }
  const bool vector_shape = cells->rank == 2 && cells->dims != nullptr &&
                            (cells->dims[0] == 1 || cells->dims[1] == 1) &&
                            cells->dims[0] * cells->dims[1] > 0;
  if (cells->class_type != MAT_C_CELL || !vector_shape) {
    fail(path, "data: expected an N×1 or 1×N cell array, got " + describe(cells.get()));
  }
  const std::size_t available = cells->dims[0] * cells->dims[1];
  if (!cells_present(*cells)) {
    fail(path, "data: a cell array of " + std::to_string(available) +
                   " without its cells (is the file damaged?)");
  }
  const double dt = sample_time(path, file);
  const std::vector<int> selected = select_demos(path, demos, available);

  DemonstrationSet set;
  set.source = path;
  std::string first;  // the cell that fixed the dimension, for the message of a later one
  for (int index : selected) {
    const std::string name = "data{" + std::to_string(index) + "}";
    const matvar_t* cell = Mat_VarGetCell(cells.get(), index - 1);  // owned by `cells`
    const std::size_t rows =
        cell != nullptr && cell->rank == 2 && cell->dims != nullptr ? cell->dims[0] : 0;
    if (first.empty()) {
      if (rows != 4 && rows != 6) {
        fail(path, name + ": expected a 4×T or 6×T double matrix (position rows, then velocity "
                          "rows), got " + describe(cell));
      }
      set.dimension = static_cast<int>(rows / 2);
      first = name;
    }
    const std::size_t dim = static_cast<std::size_t>(set.dimension);
    const std::string expected =
        "a " + std::to_string(2 * dim) + "×T double matrix (" + std::to_string(dim) + "D like " +
        first + ")";
    const DoubleMatrix m = double_matrix(path, name, cell, 2 * dim, expected);
    require_finite(path, name, m, 2 * dim);
    const std::string too_few = too_few_samples(m.columns, subsample);
    if (!too_few.empty()) fail(path, name + ": " + too_few);
    MatSamples samples;
    samples.position = m.data;
    samples.velocity = m.data + dim;
    samples.stride = 2 * dim;
    samples.dt = dt;
    samples.count = m.columns;
    set.demos.push_back(subsample_demo(samples, dim, subsample));
  }
  return set;
}

DemonstrationSet load_mat(const std::string& path, const std::vector<int>& demos, int subsample) {
  check_subsample(subsample);
  bool lasa = false, ds_opt = false;
  {
    const CheckedMatFile file = open_checked_mat_file(path);
    lasa = has_variable(file, "demos");
    ds_opt = !lasa && has_variable(file, "data");
    if (!lasa && !ds_opt) {
      fail(path, "neither \"demos\" (LASA layout) nor \"data\" (ds-opt layout) (" +
                     holdings(file.mat.get()) + ")");
    }
  }
  DemonstrationSet set =
      lasa ? load_lasa(path, demos, subsample) : load_ds_opt(path, demos, subsample);
  align_end_points(set);
  return set;
}

void align_end_points(DemonstrationSet& set) {
  if (set.demos.empty()) return;
  const auto dim = static_cast<std::size_t>(set.dimension);
  bool all_equal = true;
  for (const Demonstration& demo : set.demos) {
    all_equal = all_equal && demo.end_position == set.demos.front().end_position;
  }
  if (all_equal) return;
  std::vector<double> mean(dim, 0.0);
  for (const Demonstration& demo : set.demos) {
    for (std::size_t d = 0; d < dim; ++d) mean[d] += demo.end_position[d];
  }
  for (double& m : mean) m /= static_cast<double>(set.demos.size());
  align_end_points(set, mean);
}

void align_end_points(DemonstrationSet& set, const std::vector<double>& target) {
  const auto dim = static_cast<std::size_t>(set.dimension);
  if (target.size() != dim) {
    throw std::invalid_argument("align_end_points: target of the wrong dimension");
  }
  set.end_shift.clear();
  bool any = false;
  for (Demonstration& demo : set.demos) {
    for (std::size_t d = 0; d < dim; ++d) {
      const double shift = target[d] - demo.end_position[d];
      any = any || shift != 0.0;
      set.end_shift.push_back(shift);
      for (std::size_t k = 0; k < demo.size(); ++k) demo.position[k * dim + d] += shift;
      demo.end_position[d] = target[d];
    }
  }
  if (!any) set.end_shift.clear();
}

double largest_end_shift(const DemonstrationSet& set) {
  const auto dim = static_cast<std::size_t>(set.dimension);
  double largest = 0;
  for (std::size_t i = 0; dim > 0 && i + dim <= set.end_shift.size(); i += dim) {
    double sq = 0;
    for (std::size_t d = 0; d < dim; ++d) sq += set.end_shift[i + d] * set.end_shift[i + d];
    largest = std::max(largest, std::sqrt(sq));
  }
  return largest;
}

}  // namespace roam_host
