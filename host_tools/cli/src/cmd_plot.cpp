// roam plot — a PNG of a 2D field: a scene's (obstacles, attractor, streamlines of the avoided
// field) or a learned model's (its regions, cluster tree, demonstrations and rollouts too).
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

// All demonstrations of the file (LASA .mat or CSV); those the model was trained on (same file
// name, and listed in the model's training demos, or all when it lists none) are marked.
std::vector<roam_host::PlotDemonstration> plot_demonstrations(const std::string& file,
                                                              const roam_host::DemonstrationSet& set,
                                                              const roam_host::ModelData& model) {
  if (set.dimension != 2) {
    throw roam_host::InputError(file + ": " + std::to_string(set.dimension) +
                                "D demonstrations; roam plot draws 2D ones only");
  }
  const bool same_file = std::filesystem::path(file).filename() ==
                         std::filesystem::path(model.training.source).filename();
  std::vector<roam_host::PlotDemonstration> demos;
  for (std::size_t i = 0; i < set.demos.size(); ++i) {
    const roam_host::Demonstration& d = set.demos[i];
    roam_host::PlotDemonstration demo;
    for (std::size_t k = 0; k < d.size(); ++k) {
      demo.path.emplace_back(d.position[2 * k], d.position[2 * k + 1]);
    }
    const std::vector<int>& used = model.training.demos;
    demo.trained = same_file && (used.empty() || std::find(used.begin(), used.end(),
                                                           static_cast<int>(i) + 1) != used.end());
    demos.push_back(std::move(demo));
  }
  return demos;
}

void run_model_plot(const PlotCommandOptions& opts) {
  const roam_host::ModelData model = roam_host::read_model_file(opts.model);
  if (model.dimension != 2) {
    throw roam_host::InputError(opts.model + ": is a " + std::to_string(model.dimension) +
                                "D model; roam plot draws 2D models only");
  }
  const std::optional<roam_host::AnyScene> scene = load_scene_option(opts.scene, opts.method);
  if (scene) roam_host::check_scene_for_model(*scene, model.dimension, opts.scene);
  roam_host::ModelPlot plot;
  plot.model = &model;
  if (scene) plot.scene = &std::get<roam_host::Scene2d>(*scene);
  if (!opts.lasa.empty() && !opts.csv.empty()) {
    throw roam_host::InputError("roam plot: give at most one of --lasa and --csv");
  }
  if (!opts.lasa.empty()) {
    plot.demonstrations =
        plot_demonstrations(opts.lasa, roam_host::load_lasa(opts.lasa, {}, 1), model);
  }
  if (!opts.csv.empty()) {
    plot.demonstrations =
        plot_demonstrations(opts.csv, roam_host::load_demonstration_csv(opts.csv, 1), model);
  }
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
  if (!opts.lasa.empty()) throw roam_host::InputError("--lasa: only with --model");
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
      "a model's demonstrations, else its regions (and the obstacles); padded.\n");
  cmd->add_option("--model", opts->model, "Learned model file (JSON, from roam learn), 2D");
  cmd->add_option("--scene", opts->scene,
                  "Scene file (JSON), 2D: the field to draw, or with --model extra obstacles");
  cmd->add_option("--lasa", opts->lasa, "With --model: LASA .mat file whose demonstrations to draw");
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
