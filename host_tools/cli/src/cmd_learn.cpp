// roam learn — a K-Means cluster model from demonstrations (MAT-file: LASA or ds-opt layout; or
// CSV), as a model file.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/learner.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"

namespace roam_cli {
namespace {

struct LearnCommandOptions {
  std::string mat, csv, demos, clusters = "auto", out;
  int subsample = 2;
  std::uint64_t seed = 1;
};

int parse_clusters(const std::string& text) {
  if (text == "auto") return 0;
  std::size_t used = 0;
  int k = 0;
  try {
    k = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || k < 1 || k > 64) {
    throw roam_host::InputError("--clusters: expected auto or a number of clusters 1..64 (got \"" + text + "\")");
  }
  return k;
}

void run_learn(const LearnCommandOptions& o) {
  if (o.mat.empty() == o.csv.empty()) {
    throw roam_host::InputError("roam learn: give exactly one of --mat (or --lasa) and --csv");
  }
  if (o.subsample < 1) throw roam_host::InputError("--subsample: must be >= 1");
  roam_host::LearnOptions lo;
  lo.clusters = parse_clusters(o.clusters);
  lo.seed = o.seed;
  std::vector<int> demos;
  roam_host::DemonstrationSet set;
  if (!o.mat.empty()) {
    if (!o.demos.empty()) demos = roam_host::parse_demo_list(o.demos);
    set = roam_host::load_mat(o.mat, demos, o.subsample);
  } else {
    if (!o.demos.empty()) throw roam_host::InputError("--demos: only with --mat");
    set = roam_host::load_demonstration_csv(o.csv, o.subsample);
  }
  roam_host::ModelData model = roam_host::learn_model(set, lo);
  model.training.demos = demos;
  model.training.subsample = o.subsample;
  roam_host::write_model_file(model, o.out);
  std::cerr << "roam learn: " << set.demos.size() << " demonstrations, " << model.training.samples
            << " samples -> " << model.cluster_count << " clusters, " << model.support_vector_count()
            << " support vectors (progress split " << model.training.sequence_gap << "), "
            << model.training.training_time_s << " s; ";
  if (!set.end_shift.empty()) std::cerr << "ends shifted to their mean (at most " << roam_host::largest_end_shift(set) << "); ";
  std::cerr << "attractor (";
  const std::vector<double> a = model.physical_attractor();
  for (std::size_t i = 0; i < a.size(); ++i) std::cerr << (i ? ", " : "") << a[i];
  std::cerr << "); wrote " << o.out << "\n";
}

}  // namespace

void add_learn_command(CLI::App& roam) {
  auto o = std::make_shared<LearnCommandOptions>();
  CLI::App* cmd = roam.add_subcommand("learn", "Learn a K-Means cluster model from demonstrations");
  cmd->add_option("--mat,--lasa", o->mat,
                  "MAT-file: LASA layout (struct array demos) or ds-opt layout (cell array data of "
                  "[position; velocity] rows, optional dt); demonstrations ending at different "
                  "points are shifted to end at their mean");
  cmd->add_option("--csv", o->csv, "CSV demonstrations: demo,t,x,y[,z][,vx,vy[,vz]]");
  cmd->add_option("--demos", o->demos, "With --mat: demonstrations to learn from, 1-based (default: all)");
  cmd->add_option("--subsample", o->subsample, "Keep every n-th sample")->capture_default_str();
  cmd->add_option("--clusters", o->clusters, "auto, or a fixed number of clusters")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the clustering (same input and seed: same model)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Model file to write (JSON)")->required();
  cmd->callback([o] { run_learn(*o); });
}

}  // namespace roam_cli
