// roam learn-bench — the benchmark on robot demonstrations (ds-opt MAT-files, 2D or 3D, in the
// data's units): per file, odd-numbered demonstrations train, even-numbered ones test; velocity
// RMSE, ė and DTWD on both; convergence of rollouts from every train and test start and from
// seeded random starts in the region of influence; K, support vectors, table bytes, training
// time. The measurements are lasa-bench's (bench_support.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "commands.hpp"
#include "roam_codegen/export.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/learner.hpp"
#include "roam_schema/errors.hpp"

namespace roam_cli {
namespace {

namespace fs = std::filesystem;

struct LearnBenchOptions {
  std::string data, sets = "all", out;
  std::uint64_t seed = 1;
  int random_starts = 100;
  int subsample = 2;
  double radius = 0.01;      // reached: within 1 cm of the attractor (data in metres)
  double stop_speed = 1e-3;  // DTWD rollouts stop below 1 mm/s (LASA's 0.1 is for its units)
};

struct SetResult {
  std::string name;
  int dimension = 0, train_demos = 0, test_demos = 0, clusters = 0;
  std::size_t support_vectors = 0, table_bytes_float = 0;
  double train_time_s = 0, max_end_shift = 0;
  SplitAccuracy train, test;
  roam_host::metrics::DirectionBound bound;  // the test directions from the position alone
  int train_starts = 0, train_reached = 0, test_starts = 0, test_reached = 0;
  int random_starts = 0, random_reached = 0;
  bool all_converged() const {
    return train_reached == train_starts && test_reached == test_starts &&
           random_reached == random_starts;
  }
};

// The demonstrations of `all` with odd (train) or even (test) 1-based numbers.
roam_host::DemonstrationSet split(const roam_host::DemonstrationSet& all, bool odd) {
  roam_host::DemonstrationSet s;
  s.dimension = all.dimension;
  s.source = all.source;
  for (std::size_t i = odd ? 0 : 1; i < all.demos.size(); i += 2) s.demos.push_back(all.demos[i]);
  return s;
}

SetResult bench_set(const fs::path& file, const LearnBenchOptions& o) {
  const roam_host::DemonstrationSet all = roam_host::load_ds_opt(file.string(), {}, o.subsample);
  if (all.demos.size() < 2) {
    throw roam_host::InputError(file.string() + ": needs at least 2 demonstrations (train and test)");
  }
  // Train: their ends moved to their mean (as roam learn --mat does); test: moved to the same
  // point, the attractor the model learned, so that test errors are of the motion, not of where
  // a demonstration happened to stop.
  roam_host::DemonstrationSet train = split(all, true);
  roam_host::DemonstrationSet test = split(all, false);
  roam_host::align_end_points(train);
  roam_host::align_end_points(test, train.demos.front().end_position);

  roam_host::LearnOptions lo;
  lo.seed = o.seed;
  const roam_host::ModelData model = roam_host::learn_model(train, lo);
  const auto field = learned_field(model);

  SetResult r;
  r.name = file.stem().string();
  r.dimension = all.dimension;
  r.train_demos = int(train.demos.size());
  r.test_demos = int(test.demos.size());
  r.clusters = model.cluster_count;
  r.support_vectors = model.support_vector_count();
  r.table_bytes_float = roam_codegen::table_bytes(model, roam_codegen::ScalarType::float32);
  r.train_time_s = model.training.training_time_s;
  r.max_end_shift = roam_host::largest_end_shift(train);
  r.train = split_accuracy(field, train, o.stop_speed);
  r.test = split_accuracy(field, test, o.stop_speed);
  r.bound = direction_bound(train, test);
  const auto train_starts = demo_starts(train);
  const auto test_starts = demo_starts(test);
  const auto randoms = random_starts(model, o.seed, o.random_starts);
  r.train_starts = int(train_starts.size());
  r.train_reached = count_converged(model, train_starts, o.radius);
  r.test_starts = int(test_starts.size());
  r.test_reached = count_converged(model, test_starts, o.radius);
  r.random_starts = int(randoms.size());
  r.random_reached = count_converged(model, randoms, o.radius);
  return r;
}

// Every .mat file of the directory, by name; or the named ones (file stems, comma-separated).
std::vector<fs::path> selected_files(const LearnBenchOptions& o) {
  if (!fs::is_directory(o.data)) throw roam_host::InputError("--data: not a directory: " + o.data);
  std::vector<fs::path> files;
  if (o.sets == "all") {
    for (const auto& entry : fs::directory_iterator(o.data)) {
      if (entry.is_regular_file() && entry.path().extension() == ".mat") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw roam_host::InputError("--data: no .mat files in " + o.data);
    return files;
  }
  std::stringstream ss(o.sets);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const fs::path file = fs::path(o.data) / (item + ".mat");
    if (!fs::is_regular_file(file)) throw roam_host::InputError("--sets: no file " + file.string());
    files.push_back(file);
  }
  if (files.empty()) throw roam_host::InputError("--sets: no set given");
  return files;
}

void print_row(const SetResult& r) {
  std::printf("%-16s %dD %2d/%-2d %3d %5zu %6zu %6.3f  %6.4f %6.4f  %6.3f %6.3f  %7.3f %7.3f  %d/%d %d/%d %3d/%3d  %6.3f\n",
              r.name.c_str(), r.dimension, r.train_demos, r.test_demos, r.clusters, r.support_vectors,
              r.table_bytes_float, r.train_time_s, r.train.rmse, r.test.rmse, r.train.edot,
              r.test.edot, r.train.dtwd, r.test.dtwd, r.train_reached, r.train_starts,
              r.test_reached, r.test_starts, r.random_reached, r.random_starts, r.bound.edot);
}

void run_learn_bench(const LearnBenchOptions& o) {
  if (o.subsample < 1) throw roam_host::InputError("--subsample: must be >= 1");
  if (!(o.radius > 0)) throw roam_host::InputError("--radius: must be > 0");
  if (!(o.stop_speed >= 0)) throw roam_host::InputError("--stop-speed: must be >= 0");
  const std::vector<fs::path> files = selected_files(o);
  std::printf("%-16s %2s %5s %3s %5s %6s %6s  %6s %6s  %6s %6s  %7s %7s  %s %s %s  %s\n", "set", "D",
              "tr/te", "K", "SVs", "bytes", "train", "RMSEtr", "RMSEte", "edot_tr", "edot_te",
              "DTWDtr", "DTWDte", "train", "test", "random", "edot_te_bound");
  std::vector<SetResult> results;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::fprintf(stderr, "roam learn-bench: [%zu/%zu] %s\n", i + 1, files.size(),
                 files[i].filename().string().c_str());
    results.push_back(bench_set(files[i], o));
    print_row(results.back());
    std::fflush(stdout);
  }
  std::vector<ReportRow> rows;
  for (const SetResult& r : results) {
    rows.push_back({r.name,
                    {double(r.dimension), double(r.train_demos), double(r.test_demos),
                     double(r.clusters), double(r.support_vectors), double(r.table_bytes_float),
                     r.train_time_s, r.max_end_shift, r.train.rmse, r.test.rmse, r.train.edot,
                     r.test.edot, r.train.dtwd, r.test.dtwd, double(r.train_starts),
                     double(r.train_reached), double(r.test_starts), double(r.test_reached),
                     double(r.random_starts), double(r.random_reached),
                     double(r.all_converged()), r.bound.edot, double(r.bound.neighbours)}});
  }
  write_report_csv(o.out,
                   "set,dimension,train_demos,test_demos,clusters,support_vectors,"
                   "table_bytes_float,train_time_s,max_end_shift,rmse_train,rmse_test,edot_train,"
                   "edot_test,dtwd_train,dtwd_test,train_starts,train_reached,test_starts,"
                   "test_reached,random_starts,random_reached,all_converged,edot_test_bound,"
                   "bound_neighbours",
                   rows);
  int converged = 0;
  for (const SetResult& r : results) converged += r.all_converged() ? 1 : 0;
  std::fprintf(stderr, "roam learn-bench: wrote %s; %d of %zu sets converge from every start\n",
               o.out.c_str(), converged, results.size());
}

}  // namespace

void add_learn_bench_command(CLI::App& roam) {
  auto o = std::make_shared<LearnBenchOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "learn-bench", "Benchmark on robot demonstrations (ds-opt MAT-files): accuracy, DTWD, convergence");
  cmd->footer(
      "Per MAT-file (ds-opt layout): odd-numbered demonstrations train, even-numbered test. Ends are "
      "aligned: train to their mean end point, test to the same point. Metrics in the data's units.\n");
  cmd->add_option("--data", o->data, "Directory of ds-opt .mat files")->required();
  cmd->add_option("--sets", o->sets, "all, or file names without .mat separated by commas")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Report CSV")->required();
  cmd->add_option("--seed", o->seed, "Seed of learning and of the random starts")->capture_default_str();
  cmd->add_option("--random-starts", o->random_starts, "Random starts per set")->capture_default_str();
  cmd->add_option("--subsample", o->subsample, "Keep every n-th sample")->capture_default_str();
  cmd->add_option("--radius", o->radius, "Reached: this close to the attractor (data units)")
      ->capture_default_str();
  cmd->add_option("--stop-speed", o->stop_speed, "DTWD rollouts stop below this speed (data units/s)")
      ->capture_default_str();
  cmd->callback([o] { run_learn_bench(*o); });
}

}  // namespace roam_cli
