// roam plot — a PNG of a 2D scene: obstacles, attractor and streamlines of the avoided field.
#include <memory>

#include "cli_options.hpp"
#include "commands.hpp"
#include "roam_host/errors.hpp"
#include "roam_host/plot.hpp"
#include "roam_host/scene_io.hpp"

namespace roam_cli {

namespace {

struct PlotCommandOptions {
  std::string scene;
  std::string out;
  std::string method;
  std::string range;
  roam_host::PlotOptions plot;
  bool forward_only = false;
};

void run_plot(PlotCommandOptions opts) {
  roam_host::AnyScene scene = roam_host::load_scene(opts.scene);
  apply_method_option(scene, opts.method);
  if (roam_host::dimension_of(scene) != 2) {
    throw roam_host::InputError(opts.scene + ": is a " +
                                std::to_string(roam_host::dimension_of(scene)) +
                                "D scene; roam plot draws 2D scenes only");
  }
  if (!opts.range.empty()) opts.plot.range = parse_range_option(opts.range, "--range");
  opts.plot.streamlines.backward = !opts.forward_only;
  roam_host::plot_field_png(std::get<roam_host::Scene2d>(scene), opts.plot, opts.out);
}

}  // namespace

void add_plot_command(CLI::App& roam) {
  auto opts = std::make_shared<PlotCommandOptions>();
  CLI::App* cmd = roam.add_subcommand("plot", "PNG of a 2D scene with streamlines of its field");
  cmd->add_option("--scene", opts->scene, "Scene file (JSON), 2D")->required();
  cmd->add_option("--out", opts->out, "Output PNG")->required();
  add_method_option(cmd, &opts->method);
  cmd->add_option("--width", opts->plot.width, "Picture width in pixels")->capture_default_str();
  cmd->add_option("--height", opts->plot.height, "Picture height in pixels")->capture_default_str();
  cmd->add_option("--range", opts->range,
                  "XMIN,XMAX,YMIN,YMAX (default: obstacles and attractor, padded)");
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
  cmd->callback([opts] { run_plot(*opts); });
}

}  // namespace roam_cli
