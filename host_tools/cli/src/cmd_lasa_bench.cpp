// roam lasa-bench — the LASA protocol of docs (ds-opt's, for SEDS): per shape, learn on demos
// 1–4 (subsample 2, raw units), measure velocity RMSE and ė at the demonstration states and the
// DTW distance of rollouts from sample 20 (train 1–4, test 5–7); plus convergence of rollouts
// from the 7 demonstration starts and from 100 seeded random starts in the region of influence.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "roam_codegen/export.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/learner.hpp"
#include "roam_learning/metrics.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"

namespace roam_cli {
namespace {

namespace metrics = roam_host::metrics;

const char* const kSingleShapes[] = {
    "Angle",    "BendedLine", "CShape", "DoubleBendedLine", "GShape",  "heee",   "JShape",
    "JShape_2", "Khamesh",    "Leaf_1", "Leaf_2",           "Line",    "LShape", "NShape",
    "PShape",   "RShape",     "Saeghe", "Sharpc",           "Sine",    "Snake",  "Spoon",
    "Sshape",   "Trapezoid",  "Worm",   "WShape",           "Zshape"};
const char* const kMultiShapes[] = {"Multi_Models_1", "Multi_Models_2", "Multi_Models_3",
                                    "Multi_Models_4"};

struct BenchOptions {
  std::string data, shapes = "all", out;
  std::uint64_t seed = 1;
  int random_starts = 100;
};

struct ShapeResult {
  std::string name;
  bool multi = false;
  int clusters = 0;
  std::size_t support_vectors = 0;
  std::size_t table_bytes_float = 0;  // what `roam export --scalar float` puts into flash
  double train_time_s = 0, rmse_train = 0, rmse_test = 0, edot_train = 0, edot_test = 0;
  double dtwd_train = 0, dtwd_test = 0;
  int demo_starts = 0, demo_reached = 0, random_starts = 0, random_reached = 0;
};

metrics::Trajectory stack(const roam_host::DemonstrationSet& set, bool velocity) {
  metrics::Trajectory t;
  t.dim = set.dimension;
  for (const auto& d : set.demos) {
    const auto& v = velocity ? d.velocity : d.position;
    t.x.insert(t.x.end(), v.begin(), v.end());
  }
  return t;
}

std::vector<metrics::Trajectory> each(const roam_host::DemonstrationSet& set) {
  std::vector<metrics::Trajectory> out;
  for (const auto& d : set.demos) out.push_back(metrics::Trajectory{set.dimension, d.position});
  return out;
}

double mean_dtwd(const metrics::VectorField& f, const roam_host::DemonstrationSet& set) {
  const auto results = metrics::dtwd_split(f, each(set));
  double sum = 0;
  for (const auto& r : results) sum += r.value;
  return sum / double(results.size());
}

// Reached = within 1 unit of the attractor within 3000 Euler steps of 0.01 s.
bool converges(const roam::LearnedModel<double, 2>& m, roam::Vector<double, 2> x,
               const roam::Vector<double, 2>& attractor) {
  for (int step = 0; step < 3000; ++step) {
    if ((x - attractor).norm() <= 1.0) return true;
    const auto s = roam::evaluate_learned(m, x);
    if (!s.ok()) return false;
    x += 0.01 * s.velocity;
  }
  return (x - attractor).norm() <= 1.0;
}

ShapeResult bench_shape(const std::string& dir, const std::string& name, bool multi,
                        const BenchOptions& o) {
  const std::string path = (std::filesystem::path(dir) / (name + ".mat")).string();
  const auto train = roam_host::load_lasa(path, {1, 2, 3, 4}, 2);
  const auto test = roam_host::load_lasa(path, {5, 6, 7}, 2);
  const auto all = roam_host::load_lasa(path, {}, 2);
  roam_host::LearnOptions lo;
  lo.seed = o.seed;
  const roam_host::ModelData model = roam_host::learn_model(train, lo);
  const auto view = model.view<2>();
  const metrics::VectorField field = [&view](const double* x, double* v) {
    const auto s = roam::evaluate_learned(view, roam::Vector<double, 2>(x[0], x[1]));
    v[0] = s.velocity[0];
    v[1] = s.velocity[1];
  };
  ShapeResult r;
  r.name = name;
  r.multi = multi;
  r.clusters = model.cluster_count;
  r.support_vectors = model.support_vector_count();
  r.table_bytes_float = roam_codegen::table_bytes(model, roam_codegen::ScalarType::float32);
  r.train_time_s = model.training.training_time_s;
  r.rmse_train = metrics::velocity_rmse(field, stack(train, false), stack(train, true));
  r.rmse_test = metrics::velocity_rmse(field, stack(test, false), stack(test, true));
  r.edot_train = metrics::edot(field, stack(train, false), stack(train, true));
  r.edot_test = metrics::edot(field, stack(test, false), stack(test, true));
  r.dtwd_train = mean_dtwd(field, train);
  r.dtwd_test = mean_dtwd(field, test);

  const auto a = model.physical_attractor();
  const roam::Vector<double, 2> attractor(a[0], a[1]);
  for (const auto& d : all.demos) {
    ++r.demo_starts;
    if (converges(view, roam::Vector<double, 2>(d.position[0], d.position[1]), attractor)) ++r.demo_reached;
  }
  // Random starts, uniform over the union of the regions of influence.
  std::mt19937_64 rng(o.seed * 7919 + 17);
  roam::Vector<double, 2> lo_n = roam::Vector<double, 2>::Constant(1e300), hi_n = -lo_n;
  for (int k = 0; k < model.cluster_count; ++k) {
    const roam::Vector<double, 2> c(model.centers[2 * k], model.centers[2 * k + 1]);
    lo_n = lo_n.cwiseMin(c - roam::Vector<double, 2>::Constant(model.region_radius));
    hi_n = hi_n.cwiseMax(c + roam::Vector<double, 2>::Constant(model.region_radius));
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int tries = 0; r.random_starts < o.random_starts && tries < 1000 * o.random_starts; ++tries) {
    const roam::Vector<double, 2> xn(lo_n[0] + u(rng) * (hi_n[0] - lo_n[0]), lo_n[1] + u(rng) * (hi_n[1] - lo_n[1]));
    double best = 1e300;
    for (int k = 0; k < model.cluster_count; ++k) {
      best = std::min(best, (xn - roam::Vector<double, 2>(model.centers[2 * k], model.centers[2 * k + 1])).norm());
    }
    if (best > model.region_radius) continue;
    const roam::Vector<double, 2> x(model.position_mean[0] + model.position_scale[0] * xn[0],
                                    model.position_mean[1] + model.position_scale[1] * xn[1]);
    ++r.random_starts;
    if (converges(view, x, attractor)) ++r.random_reached;
  }
  return r;
}

std::vector<std::pair<std::string, bool>> selected_shapes(const std::string& text) {
  std::vector<std::pair<std::string, bool>> out;
  if (text == "all") {
    for (const char* s : kSingleShapes) out.emplace_back(s, false);
    for (const char* s : kMultiShapes) out.emplace_back(s, true);
    return out;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    bool known = false;
    for (const char* s : kSingleShapes) known |= item == s;
    bool multi = false;
    for (const char* s : kMultiShapes) multi |= item == s;
    if (!known && !multi) throw roam_host::InputError("--shapes: unknown LASA shape \"" + item + "\"");
    out.emplace_back(item, multi);
  }
  if (out.empty()) throw roam_host::InputError("--shapes: no shape given");
  return out;
}

void print_row(const ShapeResult& r) {
  std::printf("%-17s %3d %5zu %6.3f  %6.2f %6.2f  %6.3f %6.3f  %7.0f %7.0f  %d/%d %3d/%3d\n", r.name.c_str(),
              r.clusters, r.support_vectors, r.train_time_s, r.rmse_train, r.rmse_test, r.edot_train,
              r.edot_test, r.dtwd_train, r.dtwd_test, r.demo_reached, r.demo_starts, r.random_reached,
              r.random_starts);
}

void print_mean(const std::vector<ShapeResult>& rs, const char* label) {
  if (rs.empty()) return;
  ShapeResult m;
  m.name = label;
  double k = 0, sv = 0;
  for (const auto& r : rs) {
    k += r.clusters;
    sv += double(r.support_vectors);
    m.train_time_s += r.train_time_s;
    m.rmse_train += r.rmse_train;
    m.rmse_test += r.rmse_test;
    m.edot_train += r.edot_train;
    m.edot_test += r.edot_test;
    m.dtwd_train += r.dtwd_train;
    m.dtwd_test += r.dtwd_test;
    m.demo_starts += r.demo_starts;
    m.demo_reached += r.demo_reached;
    m.random_starts += r.random_starts;
    m.random_reached += r.random_reached;
  }
  const double n = double(rs.size());
  std::printf("%-17s %5.1f %5.0f %6.3f  %6.2f %6.2f  %6.3f %6.3f  %7.0f %7.0f  %d/%d %d/%d\n", label, k / n, sv / n,
              m.train_time_s / n, m.rmse_train / n, m.rmse_test / n, m.edot_train / n, m.edot_test / n,
              m.dtwd_train / n, m.dtwd_test / n, m.demo_reached, m.demo_starts, m.random_reached, m.random_starts);
}

void run_bench(const BenchOptions& o) {
  if (!std::filesystem::is_directory(o.data)) throw roam_host::InputError("--data: not a directory: " + o.data);
  const auto shapes = selected_shapes(o.shapes);
  std::vector<ShapeResult> results;
  std::printf("%-17s %3s %5s %6s  %6s %6s  %6s %6s  %7s %7s  %s %s\n", "shape", "K", "SVs", "train", "RMSEtr",
              "RMSEte", "edot_tr", "edot_te", "DTWDtr", "DTWDte", "demo", "random");
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    std::fprintf(stderr, "roam lasa-bench: [%zu/%zu] %s\n", i + 1, shapes.size(), shapes[i].first.c_str());
    results.push_back(bench_shape(o.data, shapes[i].first, shapes[i].second, o));
    print_row(results.back());
    std::fflush(stdout);
  }
  std::vector<ShapeResult> single, multi;
  for (const auto& r : results) (r.multi ? multi : single).push_back(r);
  print_mean(single, "mean (single)");
  print_mean(multi, "mean (multi)");

  roam_host::NumberTable table;
  table.columns = 16;
  std::vector<std::string> names;
  for (const auto& r : results) {
    names.push_back(r.name);
    for (double v : {double(r.multi), double(r.clusters), double(r.support_vectors), r.train_time_s, r.rmse_train,
                     r.rmse_test, r.edot_train, r.edot_test, r.dtwd_train, r.dtwd_test, double(r.demo_starts),
                     double(r.demo_reached), double(r.random_starts), double(r.random_reached),
                     double(r.demo_reached == r.demo_starts && r.random_reached == r.random_starts),
                     double(r.table_bytes_float)}) {
      table.values.push_back(v);
    }
  }
  // The shape name is not a number: write the report by hand, atomically via csv writer rows.
  std::ostringstream csv;
  csv << "shape,multi_model,clusters,support_vectors,train_time_s,rmse_train,rmse_test,edot_train,edot_test,"
         "dtwd_train,dtwd_test,demo_starts,demo_reached,random_starts,random_reached,all_converged,"
         "table_bytes_float\n";
  for (std::size_t r = 0; r < results.size(); ++r) {
    csv << names[r];
    for (std::size_t c = 0; c < std::size_t(table.columns); ++c) {
      char buf[40];
      std::snprintf(buf, sizeof buf, ",%.10g", table.values[r * std::size_t(table.columns) + c]);
      csv << buf;
    }
    csv << "\n";
  }
  roam_host::write_text_file_atomically(o.out, csv.str());
  bool all = true;
  for (const auto& r : results) all &= r.demo_reached == r.demo_starts && r.random_reached == r.random_starts;
  std::fprintf(stderr, "roam lasa-bench: wrote %s; convergence %s\n", o.out.c_str(), all ? "100%" : "NOT 100%");
}

}  // namespace

void add_lasa_bench_command(CLI::App& roam) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = roam.add_subcommand("lasa-bench", "The LASA benchmark: accuracy, DTW distance, convergence");
  cmd->add_option("--data", o->data, "Directory of the LASA .mat files")->required();
  cmd->add_option("--shapes", o->shapes, "all, or shape names separated by commas")->capture_default_str();
  cmd->add_option("--out", o->out, "Report CSV")->required();
  cmd->add_option("--seed", o->seed, "Seed of learning and of the random starts")->capture_default_str();
  cmd->add_option("--random-starts", o->random_starts, "Random starts per shape")->capture_default_str();
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace roam_cli
