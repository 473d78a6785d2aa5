// roam synth-demos — writes synthetic demonstrations (roam_demonstrations/synthetic.hpp) as CSV.
// roam synth-bench — learns them (automatic K) and measures whether the rollouts from every
// demonstration's start follow it: the mean distance to the demonstration up to arrival over its
// extent, how far out it goes (outward), how far it winds (spiral), and convergence from the
// demonstration starts and from seeded random starts in the region of influence.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "commands.hpp"
#include "roam_demonstrations/synthetic.hpp"
#include "roam_learning/learner.hpp"
#include "roam_learning/metrics.hpp"
#include "roam_schema/errors.hpp"

namespace roam_cli {
namespace {

namespace metrics = roam_host::metrics;

struct SynthOptions {
  std::string shape = "outward", out;
  int demos = 3, samples = 400, clusters = 0;
  std::uint64_t seed = 1;
  double noise = 0.0, spacing_deg = 0.0;
};

roam_host::SyntheticOptions synthetic_options(const SynthOptions& o, const std::string& shape) {
  roam_host::SyntheticOptions s;
  s.shape = roam_host::parse_synthetic_shape(shape);
  s.demos = o.demos;
  s.seed = o.seed;
  s.noise = o.noise;
  s.samples = o.samples;
  s.spacing_deg = o.spacing_deg;
  return s;
}

void add_shared_options(CLI::App* cmd, SynthOptions* o) {
  cmd->add_option("--demos", o->demos, "Number of demonstrations, 1..12")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the start angles and the noise (and of learning)")->capture_default_str();
  cmd->add_option("--noise", o->noise, "Gaussian position noise, standard deviation")->capture_default_str();
  cmd->add_option("--spacing", o->spacing_deg, "Degrees between the starts (0: outward 360/demos, spiral 20)")->capture_default_str();
  cmd->add_option("--samples", o->samples, "Samples per demonstration (dt 0.01 s)")->capture_default_str();
  cmd->add_option("--out", o->out, "Output CSV")->required();
}

// Arrival: within 1 unit of the attractor (2% of the start radius of `outward`), as lasa-bench.
constexpr double kArrivalRadius = 1.0;

struct Following {
  double distance_ratio = 0, radius_ratio = 0, winding_rad = 0, demo_winding_rad = 0;
  bool reached = false;
};

metrics::Trajectory until_arrival(const metrics::Trajectory& t, const std::vector<double>& attractor) {
  const metrics::Reach r = metrics::reached(t, attractor, kArrivalRadius);
  const std::size_t n = r.reached ? r.first_index + 1 : t.size();
  metrics::Trajectory out{t.dim, {}};
  out.x.assign(t.x.begin(), t.x.begin() + std::ptrdiff_t(n * std::size_t(t.dim)));
  return out;
}

double max_radius(const metrics::Trajectory& t, const std::vector<double>& c) {
  double r = 0;
  for (std::size_t i = 0; i < t.size(); ++i) r = std::max(r, std::hypot(t.point(i)[0] - c[0], t.point(i)[1] - c[1]));
  return r;
}

Following follow(const roam_host::ModelData& model, const roam_host::Demonstration& demo) {
  const std::vector<double> attractor = model.physical_attractor();
  const metrics::Trajectory path{2, demo.position};
  const std::vector<double> start(demo.position.begin(), demo.position.begin() + 2);
  const metrics::Rollout r = metrics::rollout(learned_field(model), start, 0.01, 3000, 0.0);
  const metrics::Trajectory rolled = until_arrival(r.path, attractor);
  const metrics::Trajectory demo_part = until_arrival(path, attractor);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (std::size_t i = 0; i < path.size(); ++i) {
    for (int c = 0; c < 2; ++c) {
      lo[c] = std::min(lo[c], path.point(i)[c]);
      hi[c] = std::max(hi[c], path.point(i)[c]);
    }
  }
  Following f;
  f.distance_ratio = metrics::mean_distance_to_polyline(rolled, path) / std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  f.radius_ratio = max_radius(rolled, attractor) / max_radius(path, attractor);
  f.winding_rad = metrics::winding_angle(rolled, attractor);
  f.demo_winding_rad = metrics::winding_angle(demo_part, attractor);
  f.reached = metrics::reached(r.path, attractor, kArrivalRadius).reached;
  return f;
}

void run_synth_demos(const SynthOptions& o) {
  roam_host::write_demonstration_csv(o.out, roam_host::synthetic_demonstrations(synthetic_options(o, o.shape)));
}

void run_synth_bench(const SynthOptions& o) {
  std::vector<std::string> shapes;
  if (o.shape == "all") {
    shapes = {"outward", "spiral"};
  } else {
    roam_host::parse_synthetic_shape(o.shape);
    shapes = {o.shape};
  }
  std::vector<ReportRow> rows;
  bool all = true;
  std::printf("%-10s %4s %3s %9s %7s %8s %8s %5s %s\n", "shape", "demo", "K", "dist/ext", "r_max", "wind/pi",
              "demo/pi", "reach", "random");
  for (const std::string& shape : shapes) {
    const roam_host::DemonstrationSet set = roam_host::synthetic_demonstrations(synthetic_options(o, shape));
    roam_host::LearnOptions lo;
    lo.seed = o.seed;
    lo.clusters = o.clusters;
    const roam_host::ModelData model = roam_host::learn_model(set, lo);
    const auto randoms = random_starts(model, o.seed, 100);
    const int random_reached = count_converged(model, randoms, kArrivalRadius);
    all &= random_reached == int(randoms.size());
    for (std::size_t i = 0; i < set.demos.size(); ++i) {
      const Following f = follow(model, set.demos[i]);
      all &= f.reached;
      std::printf("%-10s %4zu %3d %9.4f %7.3f %8.3f %8.3f %5s %d/%zu\n", shape.c_str(), i + 1, model.cluster_count,
                  f.distance_ratio, f.radius_ratio, f.winding_rad / 3.14159265358979323846,
                  f.demo_winding_rad / 3.14159265358979323846, f.reached ? "yes" : "NO", random_reached,
                  randoms.size());
      rows.push_back({shape,
                      {double(i + 1), double(model.cluster_count), model.training.training_time_s, f.distance_ratio,
                       f.radius_ratio, f.winding_rad, f.demo_winding_rad, double(f.reached), double(randoms.size()),
                       double(random_reached)}});
    }
  }
  write_report_csv(o.out,
                   "shape,demo,clusters,train_time_s,distance_over_extent,max_radius_ratio,winding_rad,"
                   "demo_winding_rad,demo_start_reached,random_starts,random_reached",
                   rows);
  std::fprintf(stderr, "roam synth-bench: wrote %s; convergence %s\n", o.out.c_str(), all ? "100%" : "NOT 100%");
}

}  // namespace

void add_synth_demos_command(CLI::App& roam) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* cmd = roam.add_subcommand("synth-demos", "Write synthetic demonstrations (outward, spiral) as CSV");
  cmd->add_option("--shape", o->shape, "outward or spiral")->capture_default_str();
  add_shared_options(cmd, o.get());
  cmd->callback([o] { run_synth_demos(*o); });
}

void add_synth_bench_command(CLI::App& roam) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* cmd = roam.add_subcommand("synth-bench", "Learn the synthetic motions and measure how the rollouts follow them");
  o->shape = "all";
  cmd->add_option("--shape", o->shape, "all, outward or spiral")->capture_default_str();
  cmd->add_option("--clusters", o->clusters, "0: automatic, else the number of k-means clusters (1..64)")
      ->check(CLI::Range(0, 64))->capture_default_str();
  add_shared_options(cmd, o.get());
  cmd->callback([o] { run_synth_bench(*o); });
}

}  // namespace roam_cli
