// roam lasa-bench — the LASA protocol of docs (ds-opt's, for SEDS): per shape, learn on demos
// 1–4 (subsample 2, raw units), measure velocity RMSE and ė at the demonstration states and the
// DTW distance of rollouts from sample 20 (train 1–4, test 5–7); plus convergence of rollouts
// from the 7 demonstration starts and from 100 seeded random starts in the region of influence.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "commands.hpp"
#include "roam_codegen/export.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/learner.hpp"
#include "roam_learning/metrics.hpp"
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
  // The split: the protocol's 1–4 / 5–7, or e.g. 1,2,3 / 4 to judge a change of the learner on
  // the training demonstrations alone (docs/algorithm.md §6.6).
  std::string train_demos = "1,2,3,4", test_demos = "5,6,7";
  std::vector<int> train_list, test_list;  // parsed from the two above
};

// parse_demo_list, its message naming `option`.
std::vector<int> demo_list(const std::string& option, const std::string& text) {
  try {
    return roam_host::parse_demo_list(text);
  } catch (const roam_host::InputError& e) {
    std::string what = e.what();
    if (what.rfind("--demos", 0) == 0) what = option + what.substr(7);
    throw roam_host::InputError(what);
  }
}

struct ShapeResult {
  std::string name;
  bool multi = false;
  int clusters = 0;
  std::size_t support_vectors = 0;
  std::size_t table_bytes_float = 0;  // what `roam export --scalar float` puts into flash
  double train_time_s = 0, rmse_train = 0, rmse_test = 0, edot_train = 0, edot_test = 0;
  double dtwd_train = 0, dtwd_test = 0;
  double edot_test_bound = 0;  // the test directions from the position alone (bench_support.hpp)
  int bound_neighbours = 0;
  int demo_starts = 0, demo_reached = 0, random_starts = 0, random_reached = 0;
};

ShapeResult bench_shape(const std::string& dir, const std::string& name, bool multi,
                        const BenchOptions& o) {
  const std::string path = (std::filesystem::path(dir) / (name + ".mat")).string();
  const auto train = roam_host::load_lasa(path, o.train_list, 2);
  const auto test = roam_host::load_lasa(path, o.test_list, 2);
  const auto all = roam_host::load_lasa(path, {}, 2);
  roam_host::LearnOptions lo;
  lo.seed = o.seed;
  const roam_host::ModelData model = roam_host::learn_model(train, lo);
  const metrics::VectorField field = learned_field(model);
  ShapeResult r;
  r.name = name;
  r.multi = multi;
  r.clusters = model.cluster_count;
  r.support_vectors = model.support_vector_count();
  r.table_bytes_float = roam_codegen::table_bytes(model, roam_codegen::ScalarType::float32);
  r.train_time_s = model.training.training_time_s;
  const SplitAccuracy on_train = split_accuracy(field, train, 0.1);
  const SplitAccuracy on_test = split_accuracy(field, test, 0.1);
  r.rmse_train = on_train.rmse;
  r.rmse_test = on_test.rmse;
  r.edot_train = on_train.edot;
  r.edot_test = on_test.edot;
  r.dtwd_train = on_train.dtwd;
  r.dtwd_test = on_test.dtwd;
  const auto bound = direction_bound(train, test);
  r.edot_test_bound = bound.edot;
  r.bound_neighbours = bound.neighbours;

  // Reached = within 1 unit (LASA's millimetre-like units) of the attractor.
  const auto starts = demo_starts(all);
  r.demo_starts = int(starts.size());
  r.demo_reached = count_converged(model, starts, 1.0);
  const auto randoms = random_starts(model, o.seed, o.random_starts);
  r.random_starts = int(randoms.size());
  r.random_reached = count_converged(model, randoms, 1.0);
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
  std::printf("%-17s %3d %5zu %6.3f  %6.2f %6.2f  %6.3f %6.3f  %7.0f %7.0f  %d/%d %3d/%3d  %6.3f\n", r.name.c_str(),
              r.clusters, r.support_vectors, r.train_time_s, r.rmse_train, r.rmse_test, r.edot_train,
              r.edot_test, r.dtwd_train, r.dtwd_test, r.demo_reached, r.demo_starts, r.random_reached,
              r.random_starts, r.edot_test_bound);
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
    m.edot_test_bound += r.edot_test_bound;
    m.demo_starts += r.demo_starts;
    m.demo_reached += r.demo_reached;
    m.random_starts += r.random_starts;
    m.random_reached += r.random_reached;
  }
  const double n = double(rs.size());
  std::printf("%-17s %5.1f %5.0f %6.3f  %6.2f %6.2f  %6.3f %6.3f  %7.0f %7.0f  %d/%d %d/%d  %6.3f\n", label, k / n, sv / n,
              m.train_time_s / n, m.rmse_train / n, m.rmse_test / n, m.edot_train / n, m.edot_test / n,
              m.dtwd_train / n, m.dtwd_test / n, m.demo_reached, m.demo_starts, m.random_reached, m.random_starts,
              m.edot_test_bound / n);
}

void run_bench(BenchOptions o) {
  o.train_list = demo_list("--train-demos", o.train_demos);
  o.test_list = demo_list("--test-demos", o.test_demos);
  if (!std::filesystem::is_directory(o.data)) throw roam_host::InputError("--data: not a directory: " + o.data);
  const auto shapes = selected_shapes(o.shapes);
  std::vector<ShapeResult> results;
  std::printf("%-17s %3s %5s %6s  %6s %6s  %6s %6s  %7s %7s  %s %s  %s\n", "shape", "K", "SVs", "train", "RMSEtr",
              "RMSEte", "edot_tr", "edot_te", "DTWDtr", "DTWDte", "demo", "random", "edot_te_bound");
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

  std::vector<ReportRow> rows;
  for (const auto& r : results) {
    rows.push_back({r.name,
                    {double(r.multi), double(r.clusters), double(r.support_vectors), r.train_time_s,
                     r.rmse_train, r.rmse_test, r.edot_train, r.edot_test, r.dtwd_train, r.dtwd_test,
                     double(r.demo_starts), double(r.demo_reached), double(r.random_starts),
                     double(r.random_reached),
                     double(r.demo_reached == r.demo_starts && r.random_reached == r.random_starts),
                     double(r.table_bytes_float), r.edot_test_bound, double(r.bound_neighbours)}});
  }
  write_report_csv(o.out,
                   "shape,multi_model,clusters,support_vectors,train_time_s,rmse_train,rmse_test,"
                   "edot_train,edot_test,dtwd_train,dtwd_test,demo_starts,demo_reached,"
                   "random_starts,random_reached,all_converged,table_bytes_float,edot_test_bound,"
                   "bound_neighbours",
                   rows);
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
  cmd->add_option("--train-demos", o->train_demos, "Demonstrations to learn from, 1-based")
      ->capture_default_str();
  cmd->add_option("--test-demos", o->test_demos, "Demonstrations to test on, 1-based")
      ->capture_default_str();
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace roam_cli
