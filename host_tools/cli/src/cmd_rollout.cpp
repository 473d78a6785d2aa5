// roam rollout — one trajectory by explicit Euler, of a learned model (with a scene's obstacles)
// or of a scene's own dynamics, as CSV t,x,y[,z],vx,vy[,vz].
//
// Row k (k = 0 … steps, so steps + 1 rows) holds t = k·dt, the state x_k and v_k = f(x_k);
// x_0 is --from and x_{k+1} = x_k + dt·v_k. Every step is taken (no early stop at the
// attractor). A fault gives a zero velocity there (as in roam field) and is counted.
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cli_options.hpp"
#include "commands.hpp"
#include "roam_learning/metrics.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/model_field.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_cli {

namespace {

constexpr int kMaxSteps = 10'000'000;  // beyond this the CSV alone would be gigabytes
constexpr double kReachRadius = 1.0;   // the summary says whether the path came this close

struct RolloutOptions {
  std::string model;
  std::string scene;
  std::string from;
  std::string method;
  std::string out;
  double dt = 0.01;
  int steps = 3000;
};

struct RolloutCounts {
  std::size_t faults = 0;
  std::size_t inside = 0;
};

std::vector<double> parse_start(const std::string& text, int dimension) {
  if (text.empty()) throw roam_host::InputError("--from: required (the start, X,Y or X,Y,Z)");
  std::vector<std::string> names = {"X", "Y"};
  if (dimension == 3) names.push_back("Z");
  return parse_number_list(text, "--from", names);
}

void check_step_options(const RolloutOptions& opts) {
  if (!(opts.dt > 0.0 && std::isfinite(opts.dt))) {
    std::ostringstream got;
    got << opts.dt;
    throw roam_host::InputError("--dt: must be a finite number > 0 (got " + got.str() + ")");
  }
  if (opts.steps < 1 || opts.steps > kMaxSteps) {
    throw roam_host::InputError("--steps: must be 1 to " + std::to_string(kMaxSteps) + " (got " +
                                std::to_string(opts.steps) + ")");
  }
}

// The rollout of `field` (x ↦ roam::Result), faults counted, every step taken.
template <int D, typename Field>
roam_host::metrics::Rollout roll(const Field& field, const std::vector<double>& start,
                                 const RolloutOptions& opts, RolloutCounts* counts) {
  const roam_host::metrics::VectorField f = [&](const double* x, double* v) {
    const roam::Result<double, D> r = field(roam::Vector<double, D>(Eigen::Map<const roam::Vector<double, D>>(x)));
    if (!r.ok()) ++counts->faults;  // velocity zero, as core returns it
    if (r.status & roam::kInfoInsideObstacle) ++counts->inside;
    for (int i = 0; i < D; ++i) v[i] = r.velocity[i];
  };
  // stop_speed 0: never stops early, so the path has steps + 1 points unless a state itself
  // turns non-finite (an overflowing step), which ends it.
  return roam_host::metrics::rollout(f, start, opts.dt, opts.steps, 0.0);
}

std::string format_point(const double* x, int dimension) {
  std::ostringstream s;
  s << std::setprecision(6) << '(';
  for (int i = 0; i < dimension; ++i) s << (i ? ", " : "") << x[i];
  s << ')';
  return s.str();
}

void run_rollout(const RolloutOptions& opts) {
  if (opts.model.empty() && opts.scene.empty()) {
    throw roam_host::InputError("roam rollout: give --model or --scene");
  }
  check_step_options(opts);
  const std::optional<roam_host::AnyScene> scene = load_scene_option(opts.scene, opts.method);

  RolloutCounts counts;
  roam_host::metrics::Rollout result;
  std::vector<double> attractor;
  int dimension = 0;
  if (!opts.model.empty()) {
    const roam_host::ModelData model = roam_host::read_model_file(opts.model);
    dimension = model.dimension;
    if (scene) roam_host::check_scene_for_model(*scene, dimension, opts.scene);
    const std::vector<double> start = parse_start(opts.from, dimension);
    attractor = model.physical_attractor();
    const auto run = [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      const roam_host::Scene<D>* obstacles =
          scene ? &std::get<roam_host::Scene<D>>(*scene) : nullptr;
      result = roll<D>(roam_host::ModelField<D>(model, obstacles), start, opts, &counts);
    };
    if (dimension == 2) {
      run(std::integral_constant<int, 2>{});
    } else {
      run(std::integral_constant<int, 3>{});
    }
  } else {
    dimension = roam_host::dimension_of(*scene);
    const std::vector<double> start = parse_start(opts.from, dimension);
    std::visit(
        [&](const auto& s) {
          constexpr int D = std::decay_t<decltype(s.dynamics.attractor)>::RowsAtCompileTime;
          attractor.assign(s.dynamics.attractor.data(), s.dynamics.attractor.data() + D);
          result = roll<D>([&s](const roam::Vector<double, D>& x) { return roam::evaluate(s, x); },
                           start, opts, &counts);
        },
        *scene);
  }

  roam_host::write_csv(opts.out, roam_host::metrics::rollout_header(dimension),
                       roam_host::metrics::rollout_table(result, opts.dt));

  const std::size_t rows = result.path.size();
  if (rows == 0) throw std::logic_error("rollout: no points (the start was checked finite)");
  const double* last = result.path.point(rows - 1);
  double distance = 0.0;
  for (int i = 0; i < dimension; ++i) distance += std::pow(last[i] - attractor[std::size_t(i)], 2);
  distance = std::sqrt(distance);
  const roam_host::metrics::Reach reach =
      roam_host::metrics::reached(result.path, attractor, kReachRadius);
  std::cerr << "roam rollout: " << rows << " rows (" << rows - 1 << " steps of " << opts.dt
            << " s); final point " << format_point(last, dimension)
            << ", final distance to the attractor " << std::setprecision(6) << distance << " ("
            << (distance <= kReachRadius ? "" : "not ") << "within " << kReachRadius << "); ";
  if (reach.reached) {
    std::cerr << "first within " << kReachRadius << " at t = "
              << static_cast<double>(reach.first_index) * opts.dt;
  } else {
    std::cerr << "never within " << kReachRadius;
  }
  std::cerr << "; " << counts.faults << " faults, " << counts.inside << " inside obstacles\n";
  if (result.end == roam_host::metrics::RolloutEnd::non_finite) {
    std::cerr << "roam rollout: stopped early: the state became non-finite after step "
              << rows - 1 << "\n";
  }
}

}  // namespace

void add_rollout_command(CLI::App& roam) {
  auto opts = std::make_shared<RolloutOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "rollout", "One explicit-Euler trajectory of a learned model or a scene; CSV "
                 "t,x,y[,z],vx,vy[,vz]");
  cmd->footer(
      "Writes steps + 1 rows: row k = 0..steps has t = k*dt, the state x_k and its velocity "
      "v_k = f(x_k), with x_0 = --from and x_(k+1) = x_k + dt*v_k; all steps are taken (no "
      "stop at the attractor; fewer rows only if a state overflows to non-finite, which the "
      "summary says). Give --model (with an optional --scene for extra obstacles: "
      "its avoidance parameters are used, its dynamics ignored, its dimension must be the "
      "model's) or --scene alone for the scene's own dynamics. A fault gives a zero velocity "
      "(as in roam field) and is counted. The summary on stderr gives the final distance to "
      "the attractor and whether the path came within 1 unit of it.\n");
  cmd->add_option("--model", opts->model, "Learned model file (JSON, from roam learn)");
  cmd->add_option("--scene", opts->scene,
                  "Scene file (JSON): the dynamics to roll out, or with --model extra obstacles");
  cmd->add_option("--from", opts->from, "Start X,Y or X,Y,Z (the model's or scene's dimension)")
      ->required();
  cmd->add_option("--dt", opts->dt, "Euler time step in seconds, > 0")->capture_default_str();
  cmd->add_option("--steps", opts->steps, "Number of Euler steps, >= 1 (rows: steps + 1)")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "Output CSV")->required();
  add_method_option(cmd, &opts->method);
  cmd->callback([opts] { run_rollout(*opts); });
}

}  // namespace roam_cli
