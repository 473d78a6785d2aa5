// make_mat_seeds — writes the synthetic seed corpus of the lasa_mat fuzz target: small MATLAB v5
// files with the layout roam_host::load_lasa reads (a 1×N cell array `demos` of 1×1 structs
// with `pos` 2×n, `t` 1×n, `vel` 2×n, plus the `dt` and `acc` the LASA files carry), files in
// ds-opt's layout (an N×1 or 1×N cell array `data` of [position; velocity] 2D×n matrices,
// optional `dt`, ends apart), and a few near misses (a missing field, a wrong shape, a NaN, a
// v7.3 file, a 5-row matrix). The LASA files themselves
// may not be redistributed, so the corpus is generated, not copied: the curves are made up
// here.
//   make_mat_seeds OUT_DIR     (then minimize with fuzz_lasa_mat -merge=1)
#include <matio.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFree>;

Var matrix(const char* name, std::size_t rows, std::size_t columns, const std::vector<double>& data) {
  std::size_t dims[2] = {rows, columns};
  // MAT_F_DONT_COPY_DATA is not used: libmatio copies, so `data` may go.
  return Var{Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                           const_cast<double*>(data.data()), 0)};
}

struct Demo {
  std::vector<double> pos, vel, t;  // column-major 2×n, 2×n, 1×n
  std::size_t n = 0;
  bool with_acc = true;
  bool drop_vel = false;
  std::size_t pos_rows = 2;
};

// A spiral-ish curve of n samples ending at the origin, dt = 0.1.
Demo curve(std::size_t n, double turn, double scale) {
  Demo d;
  d.n = n;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = double(n - 1 - k) / double(n - 1);
    d.pos.push_back(scale * s * std::cos(turn * s));
    d.pos.push_back(scale * s * std::sin(turn * s));
    d.t.push_back(0.1 * double(k));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const bool last = k + 1 == n;
    for (int i = 0; i < 2; ++i) {
      d.vel.push_back(last ? 0.0 : (d.pos[2 * (k + 1) + i] - d.pos[2 * k + i]) / 0.1);
    }
  }
  return d;
}

Var demo_struct(const Demo& d) {
  std::vector<const char*> fields = {"pos", "t"};
  if (!d.drop_vel) fields.push_back("vel");
  if (d.with_acc) fields.push_back("acc");
  fields.push_back("dt");
  fields.push_back(nullptr);
  std::size_t dims[2] = {1, 1};
  Var s{Mat_VarCreateStruct2(nullptr, 2, dims, fields.data())};
  const auto set = [&](const char* name, Var v) { Mat_VarSetStructFieldByName(s.get(), name, 0, v.release()); };
  const std::size_t pos_columns = d.pos.size() / d.pos_rows;
  set("pos", matrix("pos", d.pos_rows, pos_columns, d.pos));
  set("t", matrix("t", 1, d.n, d.t));
  if (!d.drop_vel) set("vel", matrix("vel", 2, d.n, d.vel));
  if (d.with_acc) set("acc", matrix("acc", 2, d.n, std::vector<double>(2 * d.n, 0.0)));
  set("dt", matrix("dt", 1, 1, {0.1}));
  return s;
}

bool write(const std::string& file, const std::vector<Demo>& demos, matio_compression compression,
           mat_ft version = MAT_FT_MAT5, bool dt_first = true) {
  mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, version);
  if (mat == nullptr) return false;
  bool ok = true;
  if (dt_first) {
    Var dt = matrix("dt", 1, 1, {0.1});
    ok = Mat_VarWrite(mat, dt.get(), compression) == 0;
  }
  std::size_t dims[2] = {1, demos.size()};
  Var cell{Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)};
  for (std::size_t i = 0; i < demos.size(); ++i) Mat_VarSetCell(cell.get(), int(i), demo_struct(demos[i]).release());
  ok = ok && Mat_VarWrite(mat, cell.get(), compression) == 0;
  Mat_Close(mat);
  std::printf("%s: %s\n", ok ? "wrote" : "FAILED", file.c_str());
  return ok;
}

// ds-opt's layout: `data`, one (2·dim)×n matrix per demonstration (positions, then velocities;
// column-major), optional `dt`. Demonstration i ends at (i, 0, …) · 0.01: the ends are apart.
bool write_ds_opt(const std::string& file, int dim, const std::vector<std::size_t>& lengths, bool with_dt,
                  bool column_cell, std::size_t rows_override = 0) {
  mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  if (mat == nullptr) return false;
  bool ok = true;
  if (with_dt) {
    Var dt = matrix("dt", 1, 1, {0.02});
    ok = Mat_VarWrite(mat, dt.get(), MAT_COMPRESSION_ZLIB) == 0;
  }
  std::size_t dims[2] = {column_cell ? lengths.size() : 1, column_cell ? 1 : lengths.size()};
  Var cell{Mat_VarCreate("data", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0)};
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const std::size_t n = lengths[i], rows = rows_override ? rows_override : std::size_t(2 * dim);
    std::vector<double> m(rows * n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const double s = double(n - 1 - k) / double(n - 1);
      for (std::size_t r = 0; r < rows; ++r) {
        const double end = r == 0 ? 0.01 * double(i) : 0.0;
        m[k * rows + r] = r < std::size_t(dim) ? end + s * std::cos(double(r + 1) * s) : -std::sin(s);
      }
    }
    Mat_VarSetCell(cell.get(), int(i), matrix("", rows, n, m).release());
  }
  ok = ok && Mat_VarWrite(mat, cell.get(), MAT_COMPRESSION_ZLIB) == 0;
  Mat_Close(mat);
  std::printf("%s: %s\n", ok ? "wrote" : "FAILED", file.c_str());
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_mat_seeds OUT_DIR\n");
    return 2;
  }
  const std::string out = std::string(argv[1]) + "/";
  bool ok = true;
  ok &= write(out + "one_demo_zlib.mat", {curve(5, 1.0, 10.0)}, MAT_COMPRESSION_ZLIB);
  ok &= write(out + "one_demo_plain.mat", {curve(4, 2.0, 3.0)}, MAT_COMPRESSION_NONE);
  ok &= write(out + "three_demos_zlib.mat", {curve(3, 0.5, 1.0), curve(6, 1.5, 20.0), curve(2, 0.0, 5.0)},
              MAT_COMPRESSION_ZLIB);
  ok &= write(out + "two_demos_plain_no_dt.mat", {curve(3, 1.0, 2.0), curve(3, -1.0, 2.0)},
              MAT_COMPRESSION_NONE, MAT_FT_MAT5, false);
  Demo no_vel = curve(3, 1.0, 1.0);
  no_vel.drop_vel = true;
  ok &= write(out + "missing_vel.mat", {no_vel}, MAT_COMPRESSION_ZLIB);
  Demo nan = curve(3, 1.0, 1.0);
  nan.vel[1] = std::nan("");
  ok &= write(out + "nan_vel.mat", {nan}, MAT_COMPRESSION_NONE);
  Demo wrong = curve(4, 1.0, 1.0);
  wrong.pos_rows = 4;  // 4×2 instead of 2×4
  ok &= write(out + "wrong_shape.mat", {wrong}, MAT_COMPRESSION_ZLIB);
  ok &= write(out + "v73.mat", {curve(3, 1.0, 1.0)}, MAT_COMPRESSION_NONE, MAT_FT_MAT73);
  ok &= write_ds_opt(out + "ds_opt_3d_dt.mat", 3, {5, 4, 6}, true, true);
  ok &= write_ds_opt(out + "ds_opt_2d_row.mat", 2, {4, 3}, false, false);
  ok &= write_ds_opt(out + "ds_opt_five_rows.mat", 3, {4}, false, true, 5);
  return ok ? 0 : 1;
}
