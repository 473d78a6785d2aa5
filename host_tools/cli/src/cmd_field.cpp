// roam field — the avoided velocity at given points (a CSV list, or a 2D grid), as CSV: of a
// scene's own dynamics (--scene), or of a learned model (--model) with a scene's obstacles.
// A --points file streams: each row is evaluated and written as it is read (constant memory).
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cli_options.hpp"
#include "commands.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/model_field.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_cli {

namespace {

struct FieldOptions {
  std::string model;
  std::string scene;
  std::string points;
  std::string grid;
  std::string out;
  std::string method;
};

struct FieldCounts {
  std::size_t points = 0;
  std::size_t faults = 0;
  std::size_t inside = 0;
  std::size_t outside_regions = 0;  // learned models only
};

// NX×NY points spanning [XMIN, XMAX]×[YMIN, YMAX] corners included, x varying fastest.
roam_host::NumberTable grid_points(const std::string& text) {
  const std::string option = "--grid";
  const std::vector<double> v =
      parse_number_list(text, option, {"XMIN", "XMAX", "YMIN", "YMAX", "NX", "NY"});
  constexpr double kMaxPoints = 1e8;  // beyond this the CSV alone would be gigabytes
  const auto count = [&](double n, const char* name) {
    if (!(n >= 2 && n == std::floor(n) && n <= kMaxPoints)) {
      throw roam_host::InputError(option + ": " + name + " must be an integer >= 2 (got \"" + text +
                                  "\")");
    }
    return static_cast<std::size_t>(n);
  };
  const std::size_t nx = count(v[4], "NX");
  const std::size_t ny = count(v[5], "NY");
  if (!(v[0] < v[1] && v[2] < v[3])) {
    throw roam_host::InputError(option + ": needs XMIN < XMAX and YMIN < YMAX (got \"" + text +
                                "\")");
  }
  if (static_cast<double>(nx) * static_cast<double>(ny) > kMaxPoints) {
    throw roam_host::InputError(option + ": too many points (NX*NY at most 1e8)");
  }
  roam_host::NumberTable points;
  points.columns = 2;
  points.values.reserve(2 * nx * ny);
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      points.values.push_back(v[0] +
                              (v[1] - v[0]) * static_cast<double>(i) / static_cast<double>(nx - 1));
      points.values.push_back(v[2] +
                              (v[3] - v[2]) * static_cast<double>(j) / static_cast<double>(ny - 1));
    }
  }
  return points;
}

// Where the points come from: a grid (made up front, at most 1e8 points) or a CSV file, read
// row by row while the output is written, so a file of millions of rows takes constant memory.
struct PointSource {
  roam_host::NumberTable grid;
  std::ifstream file;
  std::string file_name;

  void for_each(int dimension, const std::function<void(const double* point)>& visit) {
    if (file_name.empty()) {
      for (std::size_t r = 0; r < grid.rows(); ++r) visit(grid.row(r));
    } else {
      roam_host::for_each_point(file, file_name, dimension, visit);
    }
  }
};

PointSource input_points(const FieldOptions& opts, int dimension, const std::string& what) {
  PointSource source;
  if (!opts.grid.empty()) {
    if (dimension != 2) {
      throw roam_host::InputError("--grid: " + what + " is " + std::to_string(dimension) +
                                  "D; --grid is for 2D, use --points");
    }
    source.grid = grid_points(opts.grid);
  } else {
    source.file = roam_host::open_points_csv(opts.points);
    source.file_name = opts.points;
  }
  return source;
}

// Positions and velocities side by side, x, y[, z], vx, vy[, vz], written to `out` atomically
// as the points are read. `field(x)` gives a roam::Result (zero velocity on a fault, as core
// returns it).
template <int D, typename Field>
void write_field(const Field& field, PointSource& points, const std::string& out,
                 FieldCounts* counts) {
  std::vector<std::string> header = {"x", "y", "vx", "vy"};
  if (D == 3) header = {"x", "y", "z", "vx", "vy", "vz"};
  roam_host::write_file_atomically(out, [&](const std::filesystem::path& temporary) {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file) throw roam_host::InputError(out + ": cannot write: " + std::strerror(errno));
    std::string text = roam_host::csv_header_line(header);
    const auto flush = [&] {
      file.write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    };
    points.for_each(D, [&](const double* p) {
      const roam::Vector<double, D> x = Eigen::Map<const roam::Vector<double, D>>(p);
      const roam::Result<double, D> result = field(x);
      ++counts->points;
      if (!result.ok()) ++counts->faults;
      if (result.status & roam::kInfoInsideObstacle) ++counts->inside;
      if (result.status & roam::kInfoOutsideRegions) ++counts->outside_regions;
      double row[2 * D];
      for (int i = 0; i < D; ++i) row[i] = x[i];
      for (int i = 0; i < D; ++i) row[D + i] = result.velocity[i];
      roam_host::append_csv_row(text, row, 2 * D);
      if (text.size() >= (std::size_t(1) << 16)) flush();
    });
    flush();
    file.close();
    if (!file) throw roam_host::InputError(out + ": write failed");
  });
}

void run_field(const FieldOptions& opts) {
  if (opts.model.empty() && opts.scene.empty()) {
    throw roam_host::InputError("roam field: give --model or --scene");
  }
  if (opts.points.empty() == opts.grid.empty()) {
    throw roam_host::InputError("roam field: give exactly one of --points and --grid");
  }
  const std::optional<roam_host::AnyScene> scene = load_scene_option(opts.scene, opts.method);

  FieldCounts counts;
  if (!opts.model.empty()) {
    const roam_host::ModelData model = roam_host::read_model_file(opts.model);
    const int dimension = model.dimension;
    if (scene) roam_host::check_scene_for_model(*scene, dimension, opts.scene);
    PointSource points = input_points(opts, dimension, opts.model);
    const auto run = [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      const roam_host::Scene<D>* obstacles = scene ? &std::get<roam_host::Scene<D>>(*scene) : nullptr;
      write_field<D>(roam_host::ModelField<D>(model, obstacles), points, opts.out, &counts);
    };
    if (dimension == 2) {
      run(std::integral_constant<int, 2>{});
    } else {
      run(std::integral_constant<int, 3>{});
    }
  } else {
    PointSource points = input_points(opts, roam_host::dimension_of(*scene), opts.scene);
    std::visit(
        [&](const auto& s) {
          constexpr int D = std::decay_t<decltype(s.dynamics.attractor)>::RowsAtCompileTime;
          write_field<D>([&s](const roam::Vector<double, D>& x) { return roam::evaluate(s, x); },
                         points, opts.out, &counts);
        },
        *scene);
  }

  std::cerr << "roam field: " << counts.points << " points, " << counts.faults << " faults, "
            << counts.inside << " inside obstacles";
  if (!opts.model.empty()) std::cerr << ", " << counts.outside_regions << " outside the regions";
  std::cerr << "\n";
}

}  // namespace

void add_field_command(CLI::App& roam) {
  auto opts = std::make_shared<FieldOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "field", "Velocity at points of a scene's avoided dynamics, or of a learned model with a "
               "scene's obstacles; CSV x,y[,z],vx,vy[,vz]");
  cmd->footer(
      "Give --scene alone for the scene's own dynamics, or --model (with an optional --scene) "
      "for the learned field. With --model the scene only adds its obstacles and its "
      "`avoidance` parameters (avoided by rotation; method none leaves them out); its "
      "`dynamics` is ignored and its dimension must be the model's. A fault (e.g. a "
      "non-finite point) gives a zero velocity and is counted in the summary on stderr.\n");
  cmd->add_option("--model", opts->model, "Learned model file (JSON, from roam learn)");
  cmd->add_option("--scene", opts->scene,
                  "Scene file (JSON): the dynamics to evaluate, or with --model extra obstacles");
  cmd->add_option("--points", opts->points, "CSV of points, header x,y or x,y,z");
  cmd->add_option("--grid", opts->grid, "2D grid instead of --points: XMIN,XMAX,YMIN,YMAX,NX,NY");
  cmd->add_option("--out", opts->out, "Output CSV")->required();
  add_method_option(cmd, &opts->method);
  cmd->callback([opts] { run_field(*opts); });
}

}  // namespace roam_cli
