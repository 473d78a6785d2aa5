// Plots: the default range, streamlines that avoid obstacles and reach the attractor, and a
// PNG that is a PNG; for learned models also the regions' outlines and the rollouts.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "host_checks.hpp"
#include "roam_plot/plot.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/scene_io.hpp"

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

// ---- learned models ---------------------------------------------------------------------------

namespace {

// Two clusters on the x̂ axis, centers (∓0.5, 0), region radius 1, no support vectors (no
// deviation, constant speed): cluster 0 is the root and holds the attractor (−0.5, 0); cluster
// 1's local attractor lies just across the face x̂ = 0. Physical x = mean + scale ⊙ x̂.
roam_host::ModelData two_cluster_model(const roam::Vector<double, 2>& mean,
                                       const roam::Vector<double, 2>& scale) {
  roam_host::ModelData m;
  m.dimension = 2;
  m.cluster_count = 2;
  m.position_mean = {mean[0], mean[1]};
  m.position_scale = {scale[0], scale[1]};
  m.attractor = {-0.5, 0.0};
  m.centers = {-0.5, 0.0, 0.5, 0.0};
  m.parent = {-1, 0};
  m.local_attractor = {-0.5, 0.0, -0.05, 0.0};
  m.region_radius = 1.0;
  m.shell_width = 0.5;
  m.gamma_power = 1.0;
  m.max_deviation = 1.0;
  m.min_speed = 1.0;
  m.max_speed = 2.0;
  m.fade_radius = 0.2;
  m.sv_begin = {0, 0, 0, 0, 0};
  m.svr_bias = {0.0, 0.0, 0.0, 0.0};
  m.svr_gamma = {1.0, 1.0, 1.0, 1.0};
  return m;
}

}  // namespace

TEST_CASE("a region's outline is its Voronoi cell cut by the ball, corners exact") {
  const roam::Vector<double, 2> mean(1.0, -2.0);
  const roam::Vector<double, 2> scale(2.0, 0.5);
  const roam_host::ModelData model = two_cluster_model(mean, scale);
  REQUIRE(roam::model_is_valid(model.view<2>()));
  const roam_host::Polyline outline = roam_host::region_outline(model, 0);
  REQUIRE(outline.size() > 100);
  const double corner_y = std::sqrt(0.75);  // the face x̂ = 0 meets the ball at ŷ = ±√0.75
  bool top = false;
  bool bottom = false;
  for (const roam::Vector<double, 2>& p : outline) {
    const roam::Vector<double, 2> n = (p - mean).cwiseQuotient(scale);
    CHECK(n[0] <= 1e-12);                                   // never across the face
    CHECK((n - roam::Vector<double, 2>(-0.5, 0.0)).norm() <= 1.0 + 1e-12);  // inside the ball
    const bool on_face = std::abs(n[0]) < 1e-12;
    const bool on_ball = std::abs((n - roam::Vector<double, 2>(-0.5, 0.0)).norm() - 1.0) < 1e-9;
    CHECK((on_face || on_ball));
    if (on_face && std::abs(n[1] - corner_y) < 1e-9) top = true;
    if (on_face && std::abs(n[1] + corner_y) < 1e-9) bottom = true;
  }
  CHECK(top);
  CHECK(bottom);
  CHECK_THROWS_AS(roam_host::region_outline(model, 2), std::invalid_argument);
}

TEST_CASE("a learned model's streamlines and rollouts reach its attractor; its PNG is a PNG") {
  const roam_host::ModelData model =
      two_cluster_model(roam::Vector<double, 2>(0.0, 0.0), roam::Vector<double, 2>(1.0, 1.0));
  const roam::Vector<double, 2> attractor(-0.5, 0.0);
  roam_host::ModelPlot plot;
  plot.model = &model;
  const roam_host::PlotRange range = roam_host::default_plot_range(plot);
  CHECK(range.contains(-1.5, 0.0));  // the regions' box, padded
  CHECK(range.contains(1.5, 0.9));

  roam_host::StreamlineOptions full;
  full.thin = false;
  full.backward = false;
  full.seeds_x = 6;
  full.seeds_y = 4;
  const std::vector<roam_host::Polyline> lines =
      roam_host::trace_streamlines(model, nullptr, range, full);
  REQUIRE(lines.size() >= 10);  // seeds near the attractor give lines too short to keep
  int converged = 0;
  for (const roam_host::Polyline& line : lines) {
    if ((line.back() - attractor).norm() < 1e-12) ++converged;
  }
  CAPTURE(lines.size());
  CHECK(converged == static_cast<int>(lines.size()));

  const roam_host::Polyline path =
      roam_host::model_rollout(model, nullptr, roam::Vector<double, 2>(1.2, 0.4));
  REQUIRE(path.size() >= 2);
  CHECK((path.back() - attractor).norm() < 0.05);

  // With an obstacle in the way the rollout goes around it.
  roam_host::Scene2d scene;
  roam::Obstacle<double, 2> obs;
  obs.center = roam::Vector<double, 2>(0.3, 0.0);
  obs.semi_axes = roam::Vector<double, 2>(0.15, 0.15);
  scene.obstacles.push_back(obs);
  const roam_host::Polyline around =
      roam_host::model_rollout(model, &scene, roam::Vector<double, 2>(1.0, 0.05));
  for (const roam::Vector<double, 2>& p : around) CHECK(roam::gamma_at(obs, p) >= 1.0);
  CHECK((around.back() - attractor).norm() < 0.05);

  plot.scene = &scene;
  plot.demonstrations.push_back({{roam::Vector<double, 2>(1.2, 0.4), roam::Vector<double, 2>(-0.5, 0.0)}, true});
  const fs::path out =
      fs::temp_directory_path() / ("roam-host-tests-" + std::to_string(::getpid()) + "-model.png");
  roam_host::PlotOptions options;
  options.width = 320;
  options.height = 240;
  roam_host::plot_model_png(plot, options, out);
  const std::string png = roam_host::read_text_file(out);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  fs::remove(out);

  roam_host::ModelData three_d = model;
  three_d.dimension = 3;
  plot.model = &three_d;
  CHECK_THROWS_AS(roam_host::plot_model_png(plot, options, out), roam_host::InputError);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("the 3D views need a 3D model and fit their own range") {
  const roam_host::ModelData model =
      two_cluster_model(roam::Vector<double, 2>(0.0, 0.0), roam::Vector<double, 2>(1.0, 1.0));
  using roam_test::contains;
  using roam_test::error_of;
  const fs::path dir = roam_test::scratch_directory("plot3d");
  roam_host::ModelPlot3d plot;
  plot.model = &model;
  CHECK(contains(error_of([&] { roam_host::plot_model_3d_png(plot, {}, dir / "a.png"); }),
                 "the model is 2D; the 3D views need a 3D model"));
  CHECK(contains(error_of([&] { (void)roam_host::model_rollout_3d(model, {0, 0, 0}); }), "not 3D"));
  CHECK(!fs::exists(dir / "a.png"));
  fs::remove_all(dir);
}
