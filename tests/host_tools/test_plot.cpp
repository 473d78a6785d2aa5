// Plots: the default range, streamlines that avoid obstacles and reach the attractor, and a
// PNG that is a PNG.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "roam_host/atomic_file.hpp"
#include "roam_host/errors.hpp"
#include "roam_host/plot.hpp"
#include "roam_host/scene_io.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kScenes = fs::path(ROAM_SOURCE_DIR) / "examples" / "scenes";

roam_host::Scene2d load_2d(const char* name) {
  return std::get<roam_host::Scene2d>(roam_host::load_scene(kScenes / name));
}

double min_gamma(const roam_host::Scene2d& scene, const roam::Vector<double, 2>& x) {
  double g = 1e300;
  for (const auto& obs : scene.obstacles) g = std::min(g, roam::gamma_at(obs, x));
  return g;
}

}  // namespace

TEST_CASE("the default range holds the obstacles and the attractor") {
  const roam_host::Scene2d scene = load_2d("ellipse_box_2d.json");
  const roam_host::PlotRange r = roam_host::default_plot_range(scene);
  CHECK(r.contains(4.0, 1.0));  // attractor
  // The ellipse (center (1, 0.5), semi-axes 1 and 2, rotated 30°) spans x ∈ ±1.32, y ∈ ±1.80;
  // the box reaches down to about y = −3.2.
  CHECK(r.xmin < 1.0 - 1.32);
  CHECK(r.ymax > 0.5 + 1.80);
  CHECK(r.ymin < -3.2);
  CHECK(r.xmax > 4.0);

  // With a hull, the hull's box (5×3 ellipse rotated 0.2 rad), padded a little.
  const roam_host::PlotRange h = roam_host::default_plot_range(load_2d("boundary_2d.json"));
  CHECK(h.xmin < -4.9);
  CHECK(h.xmin > -6.0);
  CHECK(h.ymax > 3.1);
  CHECK(h.ymax < 4.0);
}

TEST_CASE("streamlines stay outside obstacles and converge to the attractor") {
  for (const char* name : {"ellipse_box_2d.json", "boundary_2d.json", "wide_radius_2d.json"}) {
    CAPTURE(name);
    const roam_host::Scene2d scene = load_2d(name);
    const roam_host::PlotRange range = roam_host::default_plot_range(scene);
    const std::vector<roam_host::Polyline> lines =
        roam_host::trace_streamlines(scene, range, roam_host::StreamlineOptions{});
    CHECK(lines.size() >= 20);
    int at_attractor = 0;
    for (const roam_host::Polyline& line : lines) {
      for (std::size_t k = 0; k + 1 < line.size(); ++k) {  // the last point may leave the range
        CHECK(min_gamma(scene, line[k]) >= 1.0);
      }
      if ((line.back() - scene.dynamics.attractor).norm() < 1e-12) ++at_attractor;
    }
    CHECK(at_attractor >= 1);

    // Unthinned, every seed's forward line runs on: most must end at the attractor.
    roam_host::StreamlineOptions full;
    full.thin = false;
    full.backward = false;
    full.seeds_x = 8;
    full.seeds_y = 6;
    const std::vector<roam_host::Polyline> all = roam_host::trace_streamlines(scene, range, full);
    int converged = 0;
    for (const roam_host::Polyline& line : all) {
      if ((line.back() - scene.dynamics.attractor).norm() < 1e-12) ++converged;
    }
    CAPTURE(all.size());
    CHECK(converged >= static_cast<int>(0.7 * static_cast<double>(all.size())));
  }
}

TEST_CASE("plot_field_png writes a PNG") {
  const fs::path out =
      fs::temp_directory_path() / ("roam-host-tests-" + std::to_string(::getpid()) + "-plot.png");
  roam_host::PlotOptions options;
  options.width = 320;
  options.height = 240;
  options.quiver = true;
  roam_host::plot_field_png(load_2d("boundary_2d.json"), options, out);
  const std::string png = roam_host::read_text_file(out);
  CHECK(png.size() > 1000);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  fs::remove(out);

  options.width = 10;
  CHECK_THROWS_AS(roam_host::plot_field_png(load_2d("ellipse_2d.json"), options, out),
                  roam_host::InputError);
  CHECK_FALSE(fs::exists(out));
}
