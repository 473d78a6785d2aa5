// The paper's headline motions (issue 16): synthetic demonstrations that first lead away from
// the attractor (roam_demonstrations/synthetic.hpp, "outward") and two-turn spirals ("spiral"),
// learned with the automatic cluster count; rollouts from every demonstration's start must
// follow it, and every start must converge. Plus the generator and the two metrics used.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <roam/learned_model.hpp>

#include "roam_demonstrations/demonstrations.hpp"
#include "roam_demonstrations/synthetic.hpp"
#include "roam_learning/learner.hpp"
#include "roam_learning/metrics.hpp"
#include "roam_schema/errors.hpp"

namespace {

namespace metrics = roam_host::metrics;
constexpr double kPi = 3.14159265358979323846;
constexpr double kArrival = 1.0;  // 2% of the outward start radius

using Vec2 = Eigen::Vector2d;

// Euler rollout (dt 0.01 s, at most 3000 steps) until within kArrival of the attractor.
metrics::Trajectory roll(const roam_host::ModelData& model, const Vec2& start, bool* arrived) {
  const auto view = model.view<2>();
  const std::vector<double> a = model.physical_attractor();
  const Vec2 attractor(a[0], a[1]);
  metrics::Trajectory t{2, {}};
  Vec2 x = start;
  *arrived = false;
  for (int step = 0; step <= 3000; ++step) {
    t.x.push_back(x[0]);
    t.x.push_back(x[1]);
    if ((x - attractor).norm() <= kArrival) {
      *arrived = true;
      break;
    }
    const auto s = roam::evaluate_learned(view, x);
    if (!s.ok()) break;
    x += 0.01 * s.velocity;
  }
  return t;
}

double max_radius(const metrics::Trajectory& t) {
  double r = 0;
  for (std::size_t i = 0; i < t.size(); ++i) r = std::max(r, std::hypot(t.point(i)[0], t.point(i)[1]));
  return r;
}

double extent(const metrics::Trajectory& t) {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Vec2 p(t.point(i)[0], t.point(i)[1]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

struct Learned {
  roam_host::DemonstrationSet set;
  roam_host::ModelData model;
};

Learned learn(roam_host::SyntheticShape shape, const roam_host::LearnOptions& options = {}) {
  roam_host::SyntheticOptions o;
  o.shape = shape;
  Learned l;
  l.set = roam_host::synthetic_demonstrations(o);
  l.model = roam_host::learn_model(l.set, options);
  return l;
}

// ≥ 30 seeded starts in the region of influence (balls around the centers), physical units.
std::vector<Vec2> random_starts(const roam_host::ModelData& m, int count) {
  std::mt19937_64 rng(20261224);
  std::vector<Vec2> out;
  const auto center = [&](int k) { return Vec2(m.centers[std::size_t(2 * k)], m.centers[std::size_t(2 * k + 1)]); };
  while (int(out.size()) < count) {
    const int k = int(rng() % std::uint64_t(m.cluster_count));
    const double angle = 2 * kPi * double(rng() >> 11) / 9007199254740992.0;
    const double r = m.region_radius * std::sqrt(double(rng() >> 11) / 9007199254740992.0);
    const Vec2 xn = center(k) + r * Vec2(std::cos(angle), std::sin(angle));
    out.emplace_back(m.position_mean[0] + m.position_scale[0] * xn[0], m.position_mean[1] + m.position_scale[1] * xn[1]);
  }
  return out;
}

void check_converges_from_random_starts(const roam_host::ModelData& model) {
  for (const Vec2& s : random_starts(model, 30)) {
    bool arrived = false;
    roll(model, s, &arrived);
    CAPTURE(s.transpose());
    CHECK(arrived);
  }
}

// Demonstration i of a learned set and the rollout from its start; CHECKs that it arrives.
struct DemoRollout {
  metrics::Trajectory demo, rollout;
};
DemoRollout roll_from_demo(const Learned& l, std::size_t i) {
  DemoRollout out{{2, l.set.demos[i].position}, {}};
  bool arrived = false;
  out.rollout = roll(l.model, Vec2(out.demo.point(0)[0], out.demo.point(0)[1]), &arrived);
  CHECK(arrived);
  return out;
}

}  // namespace

TEST_CASE("synthetic: the generators are deterministic, seeded and round-trip through CSV") {
  roam_host::SyntheticOptions o;
  for (auto shape : {roam_host::SyntheticShape::outward, roam_host::SyntheticShape::spiral}) {
    o.shape = shape;
    o.seed = 7;
    const auto a = roam_host::synthetic_demonstrations(o);
    const auto b = roam_host::synthetic_demonstrations(o);
    CHECK(a.hash() == b.hash());
    REQUIRE(a.demos.size() == 3);
    o.seed = 8;
    CHECK(roam_host::synthetic_demonstrations(o).hash() != a.hash());
    // Every demo ends at the attractor (the origin) and starts at 10 (outward) or 50 (spiral).
    for (const auto& d : a.demos) {
      CHECK(std::hypot(d.end_position[0], d.end_position[1]) < 1e-9);
      CHECK(std::hypot(d.position[0], d.position[1]) == doctest::Approx(shape == roam_host::SyntheticShape::outward ? 10.0 : 50.0));
    }
    const std::string path = (std::filesystem::temp_directory_path() / ("roam-synth-" + std::to_string(int(shape)) + ".csv")).string();
    roam_host::write_demonstration_csv(path, a);
    const auto back = roam_host::load_demonstration_csv(path, 1);
    std::filesystem::remove(path);
    CHECK(back.hash() == a.hash());
  }
  o.demos = 0;
  CHECK_THROWS_AS(roam_host::synthetic_demonstrations(o), roam_host::InputError);
  CHECK_THROWS_AS(roam_host::parse_synthetic_shape("circle"), roam_host::InputError);
}

TEST_CASE("synthetic: the outward demos go out to 5x the start radius and the spirals wind 4 pi") {
  for (auto shape : {roam_host::SyntheticShape::outward, roam_host::SyntheticShape::spiral}) {
    roam_host::SyntheticOptions o;
    o.shape = shape;
    for (const auto& d : roam_host::synthetic_demonstrations(o).demos) {
      const metrics::Trajectory t{2, d.position};
      if (shape == roam_host::SyntheticShape::outward) {
        CHECK(max_radius(t) == doctest::Approx(50.0).epsilon(0.02));
      } else {
        CHECK(metrics::winding_angle(t, {0.0, 0.0}) == doctest::Approx(4 * kPi).epsilon(0.01));
      }
    }
  }
}

TEST_CASE("metrics: distance to a polyline and winding angle") {
  const metrics::Trajectory line{2, {0, 0, 10, 0}};
  CHECK(metrics::mean_distance_to_polyline(metrics::Trajectory{2, {5, 1, 5, -3, 12, 0}}, line) == doctest::Approx(2.0));
  metrics::Trajectory circle{2, {}};
  for (int i = 0; i <= 400; ++i) {
    circle.x.push_back(std::cos(-4 * kPi * i / 400.0));
    circle.x.push_back(std::sin(-4 * kPi * i / 400.0));
  }
  CHECK(metrics::winding_angle(circle, {0.0, 0.0}) == doctest::Approx(-4 * kPi));
  CHECK(metrics::winding_angle(circle, {5.0, 0.0}) == doctest::Approx(0.0).epsilon(1e-9));
  CHECK_THROWS_AS(metrics::winding_angle(metrics::Trajectory{3, {0, 0, 0}}, {0.0, 0.0}), std::invalid_argument);
}

TEST_CASE("synthetic: rollouts from the outward demos' starts go out as far as the demos and follow them") {
  const Learned l = learn(roam_host::SyntheticShape::outward);
  CHECK(l.model.cluster_count > 12);  // more than the automatic choice's k-means range
  // The splits keep learning reproducible: the same input and seed, the same tables.
  const Learned again = learn(roam_host::SyntheticShape::outward);
  CHECK(again.model.centers == l.model.centers);
  CHECK(again.model.parent == l.model.parent);
  CHECK(again.model.sv_coefficients == l.model.sv_coefficients);
  for (std::size_t i = 0; i < l.set.demos.size(); ++i) {
    CAPTURE(i);
    const DemoRollout d = roll_from_demo(l, i);
    CHECK(metrics::mean_distance_to_polyline(d.rollout, d.demo) <= 0.02 * extent(d.demo));
    CHECK(max_radius(d.rollout) >= 0.95 * max_radius(d.demo));
  }
  check_converges_from_random_starts(l.model);
}

TEST_CASE("synthetic: rollouts from the spirals' starts follow them within 2% and wind at least 3.8 pi of 4 pi") {
  const Learned l = learn(roam_host::SyntheticShape::spiral);
  for (std::size_t i = 0; i < l.set.demos.size(); ++i) {
    CAPTURE(i);
    const DemoRollout d = roll_from_demo(l, i);
    const metrics::Trajectory& r = d.rollout;
    const metrics::Trajectory& demo = d.demo;
    CHECK(metrics::mean_distance_to_polyline(r, demo) <= 0.02 * extent(demo));
    CHECK(metrics::winding_angle(r, {0.0, 0.0}) >= 0.95 * 4 * kPi);
  }
  check_converges_from_random_starts(l.model);
}

TEST_CASE("synthetic: the finer progress split is chosen on the training demonstrations, as the spirals need") {
  // Without the finer gap the outermost spiral start drifts to the middle of the bundle and its
  // rollout cuts the innermost turn; the learner learns both, and the held-out retrace (each
  // half of the demonstrations learned, the other half rolled out) keeps the finer partition.
  roam_host::LearnOptions coarse_only;
  coarse_only.finer_sequence_gap = 0;
  const Learned coarse = learn(roam_host::SyntheticShape::spiral, coarse_only);
  const Learned chosen = learn(roam_host::SyntheticShape::spiral);
  CHECK(chosen.model.centers != coarse.model.centers);
  const DemoRollout c = roll_from_demo(coarse, 2), f = roll_from_demo(chosen, 2);
  CHECK(metrics::winding_angle(c.rollout, {0.0, 0.0}) < 0.95 * 4 * kPi);
  CHECK(metrics::winding_angle(f.rollout, {0.0, 0.0}) >= 0.95 * 4 * kPi);
  CHECK(metrics::mean_distance_to_polyline(f.rollout, f.demo) < metrics::mean_distance_to_polyline(c.rollout, c.demo));
  // Where the finer gap changes nothing (the outward motions) the model is the coarse one, and
  // a finer model with more than twice the cells is never taken.
  roam_host::LearnOptions never = {};
  never.finer_gap_max_cell_ratio = 0;
  CHECK(learn(roam_host::SyntheticShape::spiral, never).model.centers == coarse.model.centers);
  CHECK(learn(roam_host::SyntheticShape::outward).model.centers ==
        learn(roam_host::SyntheticShape::outward, coarse_only).model.centers);
  // Same input and seed, same model.
  CHECK(learn(roam_host::SyntheticShape::spiral).model.sv_coefficients == chosen.model.sv_coefficients);
}

TEST_CASE("synthetic: the finer gap's held-out check never makes learning fail") {
  // One spiral and a demonstration of three samples: the held-out check learns from each alone,
  // and the short one has too few moving samples to learn from. Learning still succeeds and
  // gives the coarse model (there is no evidence for the finer one).
  roam_host::SyntheticOptions so;
  so.shape = roam_host::SyntheticShape::spiral;
  roam_host::DemonstrationSet set = roam_host::synthetic_demonstrations(so);
  set.demos.resize(1);
  roam_host::Demonstration tiny;
  tiny.t = {0.0, 0.01, 0.02};
  tiny.position = {3.0, 0.0, 2.0, 0.0, 0.0, 0.0};
  tiny.velocity = {-100.0, 0.0, -100.0, 0.0, 0.0, 0.0};
  tiny.end_position = {0.0, 0.0};
  set.demos.push_back(tiny);
  roam_host::LearnOptions coarse_only;
  coarse_only.finer_sequence_gap = 0;
  const roam_host::ModelData coarse = roam_host::learn_model(set, coarse_only);
  roam_host::ModelData chosen;
  CHECK_NOTHROW(chosen = roam_host::learn_model(set, roam_host::LearnOptions{}));
  CHECK(chosen.centers == coarse.centers);
}
