// roam plot — a PNG of a 2D field: a scene's (obstacles, attractor, streamlines of the avoided
// field) or a learned model's (its regions, cluster tree, demonstrations and rollouts too); of
// a 3D model, three orthographic views of its demonstrations, rollouts and cluster tree.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_options.hpp"
#include "commands.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_plot/plot.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/model_field.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_cli {

namespace {

struct PlotCommandOptions {
  std::string model;
  std::string lasa;
  std::string csv;
  std::string scene;
  std::string out;
  std::string method;
  std::string range;
  roam_host::PlotOptions plot;
  bool forward_only = false;
  bool no_rollouts = false;
};

// Whether demonstration i (0-based) of `file` is one the model was trained on: the same file
// name, and listed in the model's training demos (or all when it lists none).
bool trained_on(const std::string& file, std::size_t i, const roam_host::ModelData& model) {
  const bool same_file = std::filesystem::path(file).filename() ==
                         std::filesystem::path(model.training.source).filename();
  const std::vector<int>& used = model.training.demos;
  return same_file &&
         (used.empty() || std::find(used.begin(), used.end(), static_cast<int>(i) + 1) != used.end());
}

// All demonstrations of the file (MAT-file or CSV), those the model was trained on marked.
std::vector<roam_host::PlotDemonstration> plot_demonstrations(const std::string& file,
                                                              const roam_host::DemonstrationSet& set,
                                                              const roam_host::ModelData& model) {
  if (set.dimension != 2) {
    throw roam_host::InputError(file + ": " + std::to_string(set.dimension) +
                                "D demonstrations, but the model is 2D");
  }
  std::vector<roam_host::PlotDemonstration> demos;
  for (std::size_t i = 0; i < set.demos.size(); ++i) {
    const roam_host::Demonstration& d = set.demos[i];
    roam_host::PlotDemonstration demo;
    for (std::size_t k = 0; k < d.size(); ++k) {
      demo.path.emplace_back(d.position[2 * k], d.position[2 * k + 1]);
    }
    demo.trained = trained_on(file, i, model);
    demos.push_back(std::move(demo));
  }
  return demos;
}

// 3D: the demonstrations moved to end at the model's attractor, as the learner (training
// demonstrations, ends aligned) and learn-bench (test demonstrations) saw them.
std::vector<roam_host::PlotDemonstration3d> plot_demonstrations_3d(const std::string& file,
                                                                   roam_host::DemonstrationSet set,
                                                                   const roam_host::ModelData& model) {
  if (set.dimension != 3) {
    throw roam_host::InputError(file + ": " + std::to_string(set.dimension) +
                                "D demonstrations, but the model is 3D");
  }
  roam_host::align_end_points(set, model.physical_attractor());
  std::vector<roam_host::PlotDemonstration3d> demos;
  for (std::size_t i = 0; i < set.demos.size(); ++i) {
    const roam_host::Demonstration& d = set.demos[i];
    roam_host::PlotDemonstration3d demo;
    for (std::size_t k = 0; k < d.size(); ++k) {
      demo.path.emplace_back(d.position[3 * k], d.position[3 * k + 1], d.position[3 * k + 2]);
    }
    demo.trained = trained_on(file, i, model);
    demos.push_back(std::move(demo));
  }
  return demos;
}

// The demonstrations named by --mat or --csv (none: empty set, dimension 0).
roam_host::DemonstrationSet demonstration_option(const PlotCommandOptions& opts) {
  if (!opts.lasa.empty() && !opts.csv.empty()) {
    throw roam_host::InputError("roam plot: give at most one of --mat (--lasa) and --csv");
  }
  if (!opts.lasa.empty()) return roam_host::load_mat(opts.lasa, {}, 1);
  if (!opts.csv.empty()) return roam_host::load_demonstration_csv(opts.csv, 1);
  roam_host::DemonstrationSet none;
  none.dimension = 0;
  return none;
}

void run_model_plot_3d(const PlotCommandOptions& opts, const roam_host::ModelData& model) {
  if (!opts.scene.empty()) throw roam_host::InputError("--scene: the 3D views draw no obstacles");
  roam_host::ModelPlot3d plot;
  plot.model = &model;
  const roam_host::DemonstrationSet set = demonstration_option(opts);
  const std::string& file = opts.lasa.empty() ? opts.csv : opts.lasa;
  if (set.dimension != 0) plot.demonstrations = plot_demonstrations_3d(file, set, model);
  plot.rollouts = !opts.no_rollouts;
  roam_host::plot_model_3d_png(plot, opts.plot, opts.out);
}

void run_model_plot(const PlotCommandOptions& opts) {
  const roam_host::ModelData model = roam_host::read_model_file(opts.model);
  if (model.dimension == 3) {
    if (opts.plot.range) throw roam_host::InputError("--range: only for 2D models (3D: the views fit the data)");
    run_model_plot_3d(opts, model);
    return;
  }
  const std::optional<roam_host::AnyScene> scene = load_scene_option(opts.scene, opts.method);
  if (scene) roam_host::check_scene_for_model(*scene, model.dimension, opts.scene);
  roam_host::ModelPlot plot;
  plot.model = &model;
  if (scene) plot.scene = &std::get<roam_host::Scene2d>(*scene);
  const roam_host::DemonstrationSet set = demonstration_option(opts);
  const std::string& file = opts.lasa.empty() ? opts.csv : opts.lasa;
  if (set.dimension != 0) plot.demonstrations = plot_demonstrations(file, set, model);
  plot.rollouts = !opts.no_rollouts;
  roam_host::plot_model_png(plot, opts.plot, opts.out);
}

void run_plot(PlotCommandOptions opts) {
  if (!opts.range.empty()) opts.plot.range = parse_range_option(opts.range, "--range");
  opts.plot.streamlines.backward = !opts.forward_only;
  if (!opts.model.empty()) {
    run_model_plot(opts);
    return;
  }
  if (opts.scene.empty()) throw roam_host::InputError("roam plot: give --model or --scene");
  if (!opts.lasa.empty()) throw roam_host::InputError("--mat: only with --model");
  if (!opts.csv.empty()) throw roam_host::InputError("--csv: only with --model");
  roam_host::AnyScene scene = roam_host::load_scene(opts.scene);
  apply_method_option(scene, opts.method);
  if (roam_host::dimension_of(scene) != 2) {
    throw roam_host::InputError(opts.scene + ": is a " +
                                std::to_string(roam_host::dimension_of(scene)) +
                                "D scene; roam plot draws 2D scenes only");
  }
  roam_host::plot_field_png(std::get<roam_host::Scene2d>(scene), opts.plot, opts.out);
}

}  // namespace

void add_plot_command(CLI::App& roam) {
  auto opts = std::make_shared<PlotCommandOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "plot", "PNG of a 2D scene, or of a learned model, with streamlines of its field");
  cmd->footer(
      "With --scene alone: the scene's obstacles, attractor and avoided field. With --model: "
      "the learned field's streamlines, the regions (each cluster's Voronoi cell cut by its "
      "ball, pale with a thin border), the centers (numbered dots), the cluster tree (arrows "
      "from each center to its local attractor), the attractor (star), and with --lasa all "
      "demonstrations of the file (orange: trained on, grey: the others) and red rollouts from "
      "each one's first sample. An optional --scene adds obstacles (and its avoidance "
      "parameters; its dynamics is ignored). Default range: a scene's obstacles and attractor; "
      "a model's demonstrations, else its regions (and the obstacles); padded. A 3D model is "
      "drawn as three orthographic views (x-y, x-z, y-z) of its demonstrations (moved to end at "
      "the attractor), rollouts, centers, tree and attractor.\n");
  cmd->add_option("--model", opts->model, "Learned model file (JSON, from roam learn), 2D or 3D");
  cmd->add_option("--scene", opts->scene,
                  "Scene file (JSON), 2D: the field to draw, or with --model extra obstacles");
  cmd->add_option("--mat,--lasa", opts->lasa,
                  "With --model: MAT-file (LASA or ds-opt layout) whose demonstrations to draw");
  cmd->add_option("--csv", opts->csv, "With --model: CSV demonstrations to draw (as roam learn --csv)");
  cmd->add_option("--out", opts->out, "Output PNG")->required();
  add_method_option(cmd, &opts->method);
  cmd->add_option("--width", opts->plot.width, "Picture width in pixels")->capture_default_str();
  cmd->add_option("--height", opts->plot.height, "Picture height in pixels")->capture_default_str();
  cmd->add_option("--range", opts->range,
                  "XMIN,XMAX,YMIN,YMAX (default: see below)");
  cmd->add_option("--seeds-x", opts->plot.streamlines.seeds_x, "Streamline seeds across")
      ->capture_default_str()
      ->check(CLI::Range(1, 500));
  cmd->add_option("--seeds-y", opts->plot.streamlines.seeds_y, "Streamline seeds up")
      ->capture_default_str()
      ->check(CLI::Range(1, 500));
  cmd->add_flag("--quiver", opts->plot.quiver, "Faint direction arrows under the streamlines");
  cmd->add_flag("--forward-only", opts->forward_only,
                "Integrate streamlines only forward from their seeds");
  cmd->add_flag(
      "--no-thinning", [opts](std::int64_t) { opts->plot.streamlines.thin = false; },
      "Draw every seed's line in full (no even spacing)");
  cmd->add_flag("--no-rollouts", opts->no_rollouts,
                "With --model --lasa: no rollouts from the demonstrations' starts");
  cmd->callback([opts] { run_plot(*opts); });
}

}  // namespace roam_cli
