// The learned-model evaluator (roam/learned_model.hpp) on small hand-built tables whose every
// value can be worked out on paper: three clusters on a line, root first.
//
//   centers      c0 = (0, 0)  c1 = (2, 0)  c2 = (4, 0)      (normalized = physical: mean 0,
//   parents      −1           0            1                  scale 1, unless a test says so)
//   local attr.  (−0.5, 0)    (0.9, 0)     (2.9, 0)         just across the parent faces
//   faces        x = 1 between 0 and 1, x = 3 between 1 and 2, x = 2 between 0 and 2
//   region       ball of radius 2.5 around each center, shell 1.25 beyond it
// No support vectors unless a test adds some: deviation = its bias, speed = its bias.
#include <doctest/doctest.h>

#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

using V2 = roam::Vector<double, 2>;
using V3 = roam::Vector<double, 3>;

constexpr double kPi = 3.14159265358979323846;

template <typename S, int D>
struct Tables {
  std::uint32_t schema_version = roam::kModelSchemaVersion;
  int k = 0;
  std::vector<S> mean, scale, attractor, centers, local;
  std::vector<std::int32_t> parent;
  std::vector<std::uint32_t> sv_begin;
  std::vector<S> sv, coef, bias, gamma;
  S region_radius = S(2.5), shell_width = S(1.25), gamma_power = S(2);
  S max_deviation = S(0.4 * kPi), min_speed = S(0.5), max_speed = S(2), fade_radius = S(0.2);

  roam::LearnedModel<S, D> view() const {
    roam::LearnedModel<S, D> m;
    m.schema_version = schema_version;
    m.cluster_count = k;
    m.position_mean = mean.data();
    m.position_scale = scale.data();
    m.attractor = attractor.data();
    m.centers = centers.data();
    m.parent = parent.data();
    m.local_attractor = local.data();
    m.region_radius = region_radius;
    m.shell_width = shell_width;
    m.gamma_power = gamma_power;
    m.max_deviation = max_deviation;
    m.min_speed = min_speed;
    m.max_speed = max_speed;
    m.fade_radius = fade_radius;
    m.sv_begin = sv_begin.data();
    m.support_vectors = sv.empty() ? nullptr : sv.data();
    m.sv_coefficients = coef.empty() ? nullptr : coef.data();
    m.svr_bias = bias.data();
    m.svr_gamma = gamma.data();
    return m;
  }

  // Bias of output o (0: deviation, D − 1: speed) of cluster c.
  S& bias_of(int c, int o) { return bias[std::size_t(c * D + o)]; }
};

// The three clusters on a line, deviation `deviation` and speed `speed` everywhere.
template <typename S = double>
Tables<S, 2> line_model(double deviation = 0.0, double speed = 1.0) {
  Tables<S, 2> t;
  t.k = 3;
  t.mean = {S(0), S(0)};
  t.scale = {S(1), S(1)};
  t.attractor = {S(-0.5), S(0)};
  t.centers = {S(0), S(0), S(2), S(0), S(4), S(0)};
  t.parent = {-1, 0, 1};
  t.local = {S(-0.5), S(0), S(0.9), S(0), S(2.9), S(0)};
  t.sv_begin.assign(7, 0u);
  for (int c = 0; c < 3; ++c) {
    t.bias.push_back(S(deviation));
    t.bias.push_back(S(speed));
  }
  t.gamma.assign(6, S(1));
  return t;
}

// Adds support vectors to regressor (c, o); must be called in increasing (c, o) order.
template <typename S, int D>
void add_support_vectors(Tables<S, D>* t, int c, int o, const std::vector<std::vector<double>>& points,
                         const std::vector<double>& coefficients, double gamma) {
  const int idx = c * D + o;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int j = 0; j < D; ++j) t->sv.push_back(S(points[i][std::size_t(j)]));
    t->coef.push_back(S(coefficients[i]));
  }
  t->gamma[std::size_t(idx)] = S(gamma);
  for (std::size_t i = std::size_t(idx) + 1; i < t->sv_begin.size(); ++i) {
    t->sv_begin[i] = std::uint32_t(t->coef.size());
  }
}

V2 unit(const V2& v) { return v / v.norm(); }

double signed_angle(const V2& from, const V2& to) { return roam::signed_angle<double>(unit(from), unit(to)); }

// Direction toward cluster c's local attractor from x.
V2 toward_local(const Tables<double, 2>& t, int c, const V2& x) {
  return unit(V2(t.local[std::size_t(2 * c)], t.local[std::size_t(2 * c + 1)]) - x);
}

}  // namespace

TEST_CASE("learned cell: Γ is 1 on a wall and on the ball, > 1 on the transparent parent face") {
  const auto t = line_model();
  const auto m = t.view();
  REQUIRE(roam::model_is_valid(m));
  using roam::detail::cell_surface;
  const double in = 1e-9;  // just inside a wall: the projected point lies beyond that wall only

  // Cluster 1, face x = 3 toward its child 2: a wall.
  auto s = cell_surface(m, 1, V2(3, 0.5));
  CHECK(s.gamma == doctest::Approx(1.0).epsilon(1e-12));
  CHECK((s.reference_direction - unit(V2(-1, -0.5))).norm() < 1e-12);  // toward the center
  s = cell_surface(m, 1, V2(3 - in, 0.5));
  CHECK(s.gamma == doctest::Approx(1.0).epsilon(1e-7));
  CHECK((s.normal - V2(-1, 0)).norm() < 1e-12);  // the face's, into the cell

  // Cluster 1 on its ball, straight up: no face along u = (0, 1).
  s = cell_surface(m, 1, V2(2, 2.5));
  CHECK(s.gamma == 1.0);
  CHECK((s.normal - V2(0, -1)).norm() < 1e-12);
  s = cell_surface(m, 1, V2(2, 2.5 - in));
  CHECK((s.normal - V2(0, -1)).norm() < 1e-12);

  // Cluster 1 on its parent face x = 1 at (1, 0.5): transparent, the wall along u is the ball,
  // Γ = (2.5 / ‖(−1, 0.5)‖)² = 6.25 / 1.25 = 5; the normal is the ball's, −u.
  s = cell_surface(m, 1, V2(1, 0.5));
  CHECK(s.gamma == doctest::Approx(5.0).epsilon(1e-12));
  CHECK((s.normal - (-unit(V2(-1, 0.5)))).norm() < 1e-12);

  // Cluster 2 looking back at x = 3 (its parent face): the next wall along −x is the mid-plane
  // x = 2 with cluster 0, which is not its parent: Γ = (2/1)² = 4.
  s = cell_surface(m, 2, V2(3, 0));
  CHECK(s.gamma == doctest::Approx(4.0).epsilon(1e-12));
  CHECK((s.normal - V2(1, 0)).norm() < 1e-12);

  // The root has no parent: both its faces are walls.
  s = cell_surface(m, 0, V2(1 - in, -0.7));
  CHECK(s.gamma == doctest::Approx(1.0).epsilon(1e-7));
  CHECK((s.normal - V2(-1, 0)).norm() < 1e-12);
  s = cell_surface(m, 0, V2(-2.5, 0));
  CHECK(s.gamma == 1.0);
  CHECK((s.normal - V2(1, 0)).norm() < 1e-12);

  // Near the corner of face x = 3 and the ball of cluster 1, both walls weigh by how far the
  // projected point x̌ = c + u R²/ρ lies beyond them. At (2.95, 2.2): ρ = 2.39635, R = 2.5
  // (the ball is nearer along u than the face), ‖x̌ − c‖ = 6.25/ρ; beyond the ball by
  // 6.25/ρ − 2.5, beyond the face by (6.25/ρ) u_x − 1; the outward normal is u turned toward
  // (1, 0) by the face's share of the angle between them.
  const V2 corner(2.95, 2.2);
  const double rho = (corner - V2(2, 0)).norm();
  const V2 u = (corner - V2(2, 0)) / rho;
  const double ball = 6.25 / rho - 2.5, face = 6.25 / rho * u[0] - 1;
  REQUIRE(ball > 0);
  REQUIRE(face > 0);
  s = cell_surface(m, 1, corner);
  CHECK(s.gamma == doctest::Approx(std::pow(2.5 / rho, 2)).epsilon(1e-12));
  CHECK(signed_angle(u, -s.normal) == doctest::Approx(face / (face + ball) * signed_angle(u, V2(1, 0))).epsilon(1e-9));
}

TEST_CASE("learned cell: Γ grows toward the center along every ray, and the normal points inward") {
  const auto t = line_model();
  const auto m = t.view();
  using roam::detail::cell_surface;
  // Along c1 + s (1, 0.5): the wall x = 3 is met at s = 1, so Γ = (1/s)². While the projected
  // point stays inside the ball (s > ‖(1, 0.5)‖ / 2.5 = 0.447) only the face weighs.
  for (double sc : {1.0 - 1e-9, 0.75, 0.5, 0.25, 0.1}) {
    const auto s = cell_surface(m, 1, V2(V2(2, 0) + sc * V2(1, 0.5)));
    CAPTURE(sc);
    CHECK(s.gamma == doctest::Approx(1.0 / (sc * sc)).epsilon(1e-8));
    if (sc > 0.45) {
      CHECK((s.normal - V2(-1, 0)).norm() < 1e-12);
    } else {  // the ball weighs too: the normal turns from −(1, 0) toward −u
      const double a = signed_angle(V2(1, 0), -s.normal);
      CHECK(a > 1e-3);
      CHECK(a < signed_angle(V2(1, 0), V2(1, 0.5)));
    }
  }
  CHECK(cell_surface(m, 1, V2(2, 0)).gamma == roam::detail::gamma_max<double>());

  // Monotone on random rays of every cluster; just inside the wall along the ray Γ → 1, the
  // normal points into the cell and a step along it raises Γ.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < 3; ++k) {
    const V2 c(t.centers[std::size_t(2 * k)], 0);
    for (int i = 0; i < 50; ++i) {
      const double phi = angle(rng);
      const V2 u(std::cos(phi), std::sin(phi));
      double previous = 0;
      for (double rho = 2.4; rho > 0.01; rho *= 0.8) {
        const double g = cell_surface(m, k, V2(c + rho * u)).gamma;
        CHECK(g > previous);
        previous = g;
      }
      // The wall along u: Γ = (reach/ρ)², so reach = ρ √Γ.
      const double reach = 0.3 * std::sqrt(cell_surface(m, k, V2(c + 0.3 * u)).gamma);
      CHECK(cell_surface(m, k, V2(c + reach * u)).gamma == doctest::Approx(1.0).epsilon(1e-9));
      const V2 x = c + reach * (1 - 1e-7) * u;
      const auto s = cell_surface(m, k, x);
      CAPTURE(k);
      CAPTURE(phi);
      CHECK(s.gamma > 1.0);
      CHECK(s.gamma < 1.0 + 1e-6);
      CHECK(s.normal.dot(c - x) > 0.0);
      CHECK(std::abs(s.normal.norm() - 1) < 1e-12);
      CHECK(cell_surface(m, k, V2(x + 1e-3 * s.normal)).gamma > s.gamma);
    }
  }
}

TEST_CASE("learned velocity: without deviation it heads for the local attractor") {
  const auto t = line_model(0.0, 1.0);
  const auto m = t.view();
  // Where ĉ points away from the wall along u (|θc| ≥ π/2) the cell leaves ĉ untouched (away
  // from the transparent faces x = 1 and x = 3, whose bands reach 0.3 into each side).
  for (const V2& x : {V2(2.5, 0.3), V2(2, 2.4), V2(3.4, -1.9), V2(4.7, 1.1), V2(0.5, 0.5),
                      V2(-1.0, -1.0)}) {
    const auto r = roam::evaluate_learned(m, x);
    CAPTURE(x.transpose());
    REQUIRE(r.ok());
    CHECK(r.status == roam::kStatusOk);
    CHECK((unit(r.velocity) - toward_local(t, r.cluster, x)).norm() < 1e-12);
    CHECK((unit(r.convergence) - toward_local(t, r.cluster, x)).norm() < 1e-12);
    CHECK(r.velocity.norm() == doctest::Approx(1.0).epsilon(1e-12));
  }
  CHECK(roam::evaluate_learned(m, V2(2.5, 0.3)).cluster == 1);
  CHECK(roam::evaluate_learned(m, V2(4.7, 1.1)).cluster == 2);
  CHECK(roam::evaluate_learned(m, V2(0.5, 0.5)).cluster == 0);
  // Toward the transparent parent face the virtual wall behind it (the ball, Γ > 1) pulls ĉ
  // toward its tangent by at most w ≤ 1/Γ of the remaining angle, never beyond π/2.
  for (const V2& x : {V2(1.5, 0.2), V2(1.35, -0.8), V2(3.5, 0.1)}) {
    const auto r = roam::evaluate_learned(m, x);
    const int k = r.cluster;
    const double gamma = roam::detail::cell_surface(m, k, x).gamma;
    CAPTURE(x.transpose());
    CHECK(std::abs(signed_angle(toward_local(t, k, x), r.velocity)) <= kPi / 2 / gamma + 1e-12);
  }
}

TEST_CASE("learned velocity: a constant deviation turns ĉ in the cell middle, not at a wall") {
  const auto t = line_model(0.3, 1.0);
  const auto m = t.view();
  // Near the center Γ ≥ 10⁴: the direction is ĉ turned counter-clockwise by 0.3 rad.
  for (const V2& x : {V2(2.01, 0.005), V2(3.99, -0.01), V2(-0.01, 0.01)}) {
    const auto r = roam::evaluate_learned(m, x);
    CAPTURE(x.transpose());
    CHECK(signed_angle(toward_local(t, r.cluster, x), r.velocity) == doctest::Approx(0.3).epsilon(1e-3));
    // The convergence (reference) velocity is ĉ itself, at the same speed.
    CHECK((unit(r.convergence) - toward_local(t, r.cluster, x)).norm() < 1e-12);
    CHECK(r.convergence.norm() == doctest::Approx(r.velocity.norm()));
  }
  // On a wall (the ball of cluster 1 and of the root) Γ = 1: ĉ exactly.
  for (const V2& x : {V2(2, 2.5 - 1e-12), V2(2, -2.5 + 1e-12), V2(0, 2.5 - 1e-12)}) {
    const auto r = roam::evaluate_learned(m, x);
    CAPTURE(x.transpose());
    CHECK(std::abs(signed_angle(toward_local(t, r.cluster, x), r.velocity)) < 1e-9);
  }
  // On a transparent face (x = 1 between the root and cluster 1, x = 3 between 1 and 2) both
  // sides give the same g, within π/2 of both reference directions, crossing into the parent.
  for (const V2& x : {V2(1, 0.4), V2(3, 0.5), V2(3, -1.2)}) {
    const int child = x[0] > 2 ? 2 : 1;
    const V2 before = unit(roam::evaluate_learned(m, V2(x[0] - 1e-12, x[1])).velocity);
    const V2 after = unit(roam::evaluate_learned(m, V2(x[0] + 1e-12, x[1])).velocity);
    CAPTURE(x.transpose());
    CHECK((before - after).norm() < 1e-6);
    CHECK(before[0] < 0);  // toward the parent (smaller x)
    CHECK(before.dot(toward_local(t, child, x)) > 0);
    CHECK(before.dot(toward_local(t, child - 1, x)) > 0);
  }
  // In between, the turn grows monotonically from the ball inward (cluster 1, x = 2).
  double previous = -1;
  for (double y = 2.499; y > 0.05; y -= 0.05) {
    const V2 p(2, y);
    const double turn = signed_angle(toward_local(t, 1, p), roam::evaluate_learned(m, p).velocity);
    CHECK(turn >= previous - 1e-12);
    CHECK(turn <= 0.3 + 1e-12);
    previous = turn;
  }
}

TEST_CASE("learned velocity: the deviation is clipped at max_deviation (2D and 3D)") {
  for (double bias : {1.2, -1.2, 5.0}) {
    auto t = line_model(bias, 1.0);
    t.max_deviation = 0.5;
    const auto m = t.view();
    const V2 x(2.01, 0.005);
    const double turn = signed_angle(toward_local(t, 1, x), roam::evaluate_learned(m, x).velocity);
    CHECK(turn == doctest::Approx(bias > 0 ? 0.5 : -0.5).epsilon(1e-3));
  }
  // 3D: two clusters on the x axis; the tangent (0.3, 0.4) in the basis of ĉ has norm 0.5.
  Tables<double, 3> t;
  t.k = 2;
  t.mean = {0, 0, 0};
  t.scale = {1, 1, 1};
  t.attractor = {-0.5, 0, 0};
  t.centers = {0, 0, 0, 2, 0, 0};
  t.parent = {-1, 0};
  t.local = {-0.5, 0, 0, 0.9, 0, 0};
  t.sv_begin.assign(7, 0u);
  t.bias = {0.3, 0.4, 1.0, 0.3, 0.4, 1.0};
  t.gamma.assign(6, 1.0);
  for (double max_dev : {1.0, 0.4}) {
    t.max_deviation = max_dev;
    const auto m = t.view();
    REQUIRE(roam::model_is_valid(m));
    const V3 x(2.001, 0.0005, -0.0007);
    const auto r = roam::evaluate_learned(m, x);
    REQUIRE(r.ok());
    CHECK(r.cluster == 1);
    const V3 c_hat = (V3(0.9, 0, 0) - x).normalized();
    CHECK(roam::angle_between<double, 3>(c_hat, r.velocity.normalized()) ==
          doctest::Approx(std::min(0.5, max_dev)).epsilon(1e-3));
    // The tangent's direction is kept: the same as the unclipped one.
    const auto basis = roam::orthogonal_basis<double, 3>(c_hat);
    const V3 tangent = roam::log_map<double, 3>(c_hat, r.velocity.normalized());
    CHECK(std::atan2(tangent.dot(basis.col(2)), tangent.dot(basis.col(1))) ==
          doctest::Approx(std::atan2(0.4, 0.3)).epsilon(1e-3));
  }
}

TEST_CASE("learned regressors: bias plus RBF sums, per cluster and output") {
  auto t = line_model(0.1, 1.0);
  add_support_vectors(&t, 1, 0, {{2.0, 0.0}, {2.2, 0.1}}, {0.2, -0.05}, 1.5);  // deviation
  add_support_vectors(&t, 1, 1, {{2.5, 0.3}}, {0.4}, 2.0);                     // speed
  const auto m = t.view();
  REQUIRE(roam::model_is_valid(m));
  const auto rbf = [](const V2& x, const V2& sv, double g) { return std::exp(-g * (x - sv).squaredNorm()); };
  const V2 x(2.01, 0.005);
  const double theta = 0.1 + 0.2 * rbf(x, V2(2.0, 0.0), 1.5) - 0.05 * rbf(x, V2(2.2, 0.1), 1.5);
  CHECK(roam::detail::svr_value(m, 1, 0, x) == doctest::Approx(theta).epsilon(1e-14));
  CHECK(roam::detail::svr_value(m, 1, 1, x) == doctest::Approx(1.0 + 0.4 * rbf(x, V2(2.5, 0.3), 2.0)).epsilon(1e-14));
  // Other clusters keep their plain biases.
  CHECK(roam::detail::svr_value(m, 2, 0, x) == 0.1);
  CHECK(roam::detail::svr_value(m, 0, 1, x) == 1.0);
  const auto r = roam::evaluate_learned(m, x);
  CHECK(signed_angle(toward_local(t, 1, x), r.velocity) == doctest::Approx(theta).epsilon(1e-3));
  CHECK(r.velocity.norm() == doctest::Approx(1.0 + 0.4 * rbf(x, V2(2.5, 0.3), 2.0)).epsilon(1e-12));
  CHECK(roam::evaluate_learned(m, V2(2.5, 0.3)).velocity.norm() == doctest::Approx(1.4).epsilon(1e-12));
}

TEST_CASE("learned speed: clamped to [min, max], faded to exactly zero at the attractor") {
  const V2 x(2.5, 0.3);
  for (const auto& [bias, expected] : {std::pair{5.0, 2.0}, {0.1, 0.5}, {-3.0, 0.5}, {1.3, 1.3}}) {
    const auto t = line_model(0.0, bias);
    const auto r = roam::evaluate_learned(t.view(), x);
    CAPTURE(bias);
    CHECK(r.velocity.norm() == doctest::Approx(expected).epsilon(1e-12));
  }
  const auto t = line_model(0.0, 1.0);
  const auto m = t.view();
  const V2 a(-0.5, 0);
  // Within fade_radius = 0.2 of the attractor: speed × distance / 0.2 (below min_speed too).
  for (double d : {0.15, 0.1, 0.05, 1e-6}) {
    const auto r = roam::evaluate_learned(m, V2(a + d * unit(V2(1, 2))));
    CAPTURE(d);
    CHECK(r.velocity.norm() == doctest::Approx(d / 0.2).epsilon(1e-9));
    CHECK(r.velocity.dot(a - (a + d * unit(V2(1, 2)))) > 0);
  }
  const auto at = roam::evaluate_learned(m, a);
  CHECK(at.ok());
  CHECK(at.cluster == 0);
  CHECK(at.velocity == V2::Zero());
  CHECK(at.convergence == V2::Zero());
  // Outside the fade radius: the clamped speed, whatever the distance.
  CHECK(roam::evaluate_learned(m, V2(-0.5, 0.25)).velocity.norm() == doctest::Approx(1.0));
}

TEST_CASE("learned speed and direction come out in physical units") {
  auto t = line_model(0.0, 1.0);
  t.mean = {10, -5};
  t.scale = {2, 0.5};
  const auto m = t.view();
  // Normalized (2.5, 0.3) = physical (15, −4.85); ĉ (normalized) = (0.9, 0) − (2.5, 0.3).
  const auto r = roam::evaluate_learned(m, V2(15, -4.85));
  REQUIRE(r.ok());
  CHECK(r.cluster == 1);
  const V2 c_hat = toward_local(t, 1, V2(2.5, 0.3));
  CHECK((unit(r.velocity) - unit(c_hat.cwiseProduct(V2(2, 0.5)))).norm() < 1e-12);
  CHECK(r.velocity.norm() == doctest::Approx(1.0).epsilon(1e-12));
  // The parts: speed times unit directions.
  CHECK(r.speed == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.direction.norm() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.convergence_direction.norm() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.velocity == V2(r.speed * r.direction));
  CHECK(r.convergence == V2(r.speed * r.convergence_direction));
  // The attractor (−0.5, 0) normalized is physical (9, −5).
  CHECK(roam::evaluate_learned(m, V2(9, -5)).velocity == V2::Zero());
  // One scale for both axes (what the learner writes): the direction is the model frame's.
  t.scale = {2, 2};
  const auto one = t.view();
  const auto r1 = roam::evaluate_learned(one, V2(15, -4.4));  // normalized (2.5, 0.3)
  REQUIRE(r1.ok());
  CHECK((unit(r1.velocity) - unit(c_hat)).norm() < 1e-12);
  CHECK(r1.velocity.norm() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(roam::evaluate_learned(one, V2(9, -5)).velocity == V2::Zero());
}

TEST_CASE("learned velocity outside the regions: flagged, continuous at the border, then inward") {
  const auto t = line_model(0.3, 1.0);
  const auto m = t.view();
  // Far above cluster 1 (beyond border + shell): straight toward its center.
  const auto far = roam::evaluate_learned(m, V2(2, 10));
  CHECK(far.ok());
  CHECK((far.status & roam::kInfoOutsideRegions) != 0);
  CHECK(far.cluster == 1);
  CHECK((unit(far.velocity) - V2(0, -1)).norm() < 1e-12);
  CHECK(far.velocity.norm() == doctest::Approx(1.0));
  const auto very_far = roam::evaluate_learned(m, V2(-1e6, 3e5));
  CHECK(very_far.ok());
  CHECK((unit(very_far.velocity) - unit(V2(1e6, -3e5))).norm() < 1e-9);
  // Inside a region the bit is clear.
  CHECK((roam::evaluate_learned(m, V2(2, 2.4)).status & roam::kInfoOutsideRegions) == 0);

  // Across the border (Γ = 1 there, so ĉ on both sides).
  for (const V2& u : {V2(0, 1), unit(V2(-1, -2)), unit(V2(1, 3))}) {
    const int k = u[0] < 0 ? 0 : (u[0] > 0 ? 2 : 1);
    const V2 c(t.centers[std::size_t(2 * k)], 0);
    const auto in = roam::evaluate_learned(m, V2(c + (2.5 - 1e-9) * u));
    const auto out = roam::evaluate_learned(m, V2(c + (2.5 + 1e-9) * u));
    CAPTURE(u.transpose());
    CHECK((in.status & roam::kInfoOutsideRegions) == 0);
    CHECK((out.status & roam::kInfoOutsideRegions) != 0);
    CHECK((in.velocity - out.velocity).norm() < 1e-6);
  }
  // Halfway through the shell: halfway (in angle) from ĉ to the inward direction.
  const V2 x(2, 2.5 + 0.625);
  const double full = signed_angle(toward_local(t, 1, x), V2(0, -1));
  CHECK(signed_angle(toward_local(t, 1, x), roam::evaluate_learned(m, x).velocity) ==
        doctest::Approx(0.5 * full).epsilon(1e-9));
}

TEST_CASE("learned velocity: non-finite positions are faults with zero velocity") {
  const auto t = line_model(0.3, 1.0);
  const auto m = t.view();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const V2& x : {V2(nan, 0), V2(0, inf), V2(-inf, 1), V2(nan, nan)}) {
    const auto r = roam::evaluate_learned(m, x);
    CHECK_FALSE(r.ok());
    CHECK((r.status & roam::kFaultNonFiniteInput) != 0);
    CHECK(r.velocity == V2::Zero());
    CHECK(r.convergence == V2::Zero());
    const auto combined = roam::evaluate<4>(m, roam::ObstacleView<double, 2>{}, roam::RoamParams<double>{}, x);
    CHECK_FALSE(combined.ok());
    CHECK(combined.velocity == V2::Zero());
  }
  // Huge but finite positions are fine.
  for (const V2& x : {V2(1e300, -1e300), V2(-1e150, 1e-300), V2(1e6, 1e6)}) {
    const auto r = roam::evaluate_learned(m, x);
    CAPTURE(x.transpose());
    CHECK(r.ok());
    CHECK(roam::math::all_finite(r.velocity));
  }
}

TEST_CASE("model_is_valid rejects every broken table") {
  const auto base = line_model(0.1, 1.0);
  REQUIRE(roam::model_is_valid(base.view()));
  struct Case {
    const char* name;
    void (*breaks)(Tables<double, 2>*);
  };
  const Case cases[] = {
      {"schema version", [](Tables<double, 2>* t) { t->schema_version = roam::kModelSchemaVersion + 1; }},
      {"no clusters", [](Tables<double, 2>* t) { t->k = 0; }},
      {"two roots", [](Tables<double, 2>* t) { t->parent = {-1, -1, 1}; }},
      {"no root", [](Tables<double, 2>* t) { t->parent = {1, 0, 1}; }},
      {"parent out of range", [](Tables<double, 2>* t) { t->parent = {-1, 0, 3}; }},
      {"parent below -1", [](Tables<double, 2>* t) { t->parent = {-1, -2, 1}; }},
      {"own parent", [](Tables<double, 2>* t) { t->parent = {-1, 1, 1}; }},
      {"sv_begin not from 0", [](Tables<double, 2>* t) { t->sv_begin = {1, 1, 1, 1, 1, 1, 1}; }},
      {"sv_begin decreasing",
       [](Tables<double, 2>* t) {
         t->sv = {0, 0, 1, 1};
         t->coef = {1, 1};
         t->sv_begin = {0, 2, 1, 2, 2, 2, 2};
       }},
      {"support vectors missing", [](Tables<double, 2>* t) { t->sv_begin = {0, 1, 1, 1, 1, 1, 1}; }},
      {"max_deviation = pi/2", [](Tables<double, 2>* t) { t->max_deviation = roam::math::pi<double>() / 2; }},
      {"max_deviation > pi/2", [](Tables<double, 2>* t) { t->max_deviation = 2.0; }},
      {"max_deviation 0", [](Tables<double, 2>* t) { t->max_deviation = 0; }},
      {"scale 0", [](Tables<double, 2>* t) { t->scale = {1, 0}; }},
      {"scale negative", [](Tables<double, 2>* t) { t->scale = {-1, 1}; }},
      {"scale nan", [](Tables<double, 2>* t) { t->scale = {std::nan(""), 1}; }},
      {"mean inf", [](Tables<double, 2>* t) { t->mean = {0, HUGE_VAL}; }},
      {"region radius 0", [](Tables<double, 2>* t) { t->region_radius = 0; }},
      {"shell width negative", [](Tables<double, 2>* t) { t->shell_width = -1; }},
      {"gamma power 0", [](Tables<double, 2>* t) { t->gamma_power = 0; }},
      {"min speed 0", [](Tables<double, 2>* t) { t->min_speed = 0; }},
      {"max speed < min speed", [](Tables<double, 2>* t) { t->max_speed = 0.4; }},
      {"fade radius 0", [](Tables<double, 2>* t) { t->fade_radius = 0; }},
  };
  for (const Case& c : cases) {
    auto t = base;
    c.breaks(&t);
    CAPTURE(std::string(c.name));
    CHECK_FALSE(roam::model_is_valid(t.view()));
  }
}

TEST_CASE("model_is_valid rejects parents that form a cycle (the motion would never reach the root)") {
  // One root, every parent in range, but 1 → 2 → 1: no path to the root.
  auto t = line_model(0.0, 1.0);
  t.parent = {-1, 2, 1};
  CHECK_FALSE(roam::model_is_valid(t.view()));
}

TEST_CASE("a float model evaluates like the double one") {
  auto td = line_model<double>(0.2, 1.0);
  add_support_vectors(&td, 1, 0, {{2.3, 0.4}, {1.7, -0.5}}, {0.4, -0.6}, 1.5);
  add_support_vectors(&td, 1, 1, {{2.0, 0.0}}, {0.5}, 0.8);
  auto tf = line_model<float>(0.2, 1.0);
  add_support_vectors(&tf, 1, 0, {{2.3, 0.4}, {1.7, -0.5}}, {0.4, -0.6}, 1.5);
  add_support_vectors(&tf, 1, 1, {{2.0, 0.0}}, {0.5}, 0.8);
  const auto md = td.view();
  const auto mf = tf.view();
  REQUIRE(roam::model_is_valid(md));
  REQUIRE(roam::model_is_valid(mf));
  int compared = 0;
  for (double x = -3.1; x < 7.5; x += 0.23) {
    for (double y = -3.7; y < 3.8; y += 0.29) {
      const auto rd = roam::evaluate_learned(md, V2(x, y));
      const auto rf = roam::evaluate_learned(mf, roam::Vector<float, 2>(float(x), float(y)));
      REQUIRE(rd.ok());
      REQUIRE(rf.ok());
      if (rd.cluster != rf.cluster) continue;  // on a face: either side is right
      CHECK(rd.status == rf.status);
      CHECK((rd.velocity - rf.velocity.cast<double>()).norm() < 1e-4);
      ++compared;
    }
  }
  CHECK(compared > 1000);
  // The SVR took part: with them the velocity differs from the bias-only model.
  const auto plain = line_model<double>(0.2, 1.0);
  CHECK((roam::evaluate_learned(md, V2(2.3, 0.3)).velocity -
         roam::evaluate_learned(plain.view(), V2(2.3, 0.3)).velocity)
            .norm() > 0.05);
}

TEST_CASE("inside the regions the learned direction stays within π/2 of ĉ (the convergence step)") {
  // Strong, varying deviations (clipped at 0.4π) from random support vectors in every cell.
  auto t = line_model(0.0, 1.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-0.5, 0.5), coef(-3, 3);
  for (int c = 0; c < 3; ++c) {
    std::vector<std::vector<double>> points;
    std::vector<double> coefficients;
    for (int i = 0; i < 6; ++i) {
      points.push_back({t.centers[std::size_t(2 * c)] + 3 * pos(rng), 3 * pos(rng)});
      coefficients.push_back(coef(rng));
    }
    add_support_vectors(&t, c, 0, points, coefficients, 2.0);
  }
  const auto m = t.view();
  REQUIRE(roam::model_is_valid(m));
  for (double gp : {1.0, 2.0, 25.0}) {
    t.gamma_power = gp;
    const auto mg = t.view();
    int checked = 0, worst_cluster = -1;
    double worst = 0;
    V2 worst_at = V2::Zero();
    for (double x = -2.6; x <= 6.6; x += 0.02) {
      for (double y = -2.6; y <= 2.6; y += 0.02) {
        const auto r = roam::evaluate_learned(mg, V2(x, y));
        if ((r.status & roam::kInfoOutsideRegions) != 0 || r.velocity == V2::Zero()) continue;
        // Against the cell's ĉ (toward its local attractor): the distance to it decreases.
        const double a = roam::angle_between<double, 2>(toward_local(t, r.cluster, V2(x, y)),
                                                         unit(r.velocity));
        if (a > worst) {
          worst = a;
          worst_at = V2(x, y);
          worst_cluster = r.cluster;
        }
        ++checked;
      }
    }
    CAPTURE(gp);
    CAPTURE(worst_at.transpose());
    CAPTURE(worst_cluster);
    CHECK(checked > 50000);
    CHECK(worst < kPi / 2);
  }
}

TEST_CASE("learned rollouts leave a cell only through its parent face and reach the attractor") {
  auto t = line_model(0.0, 1.0);
  add_support_vectors(&t, 1, 0, {{2.3, 0.8}, {1.6, -0.6}}, {2.0, -2.0}, 1.0);
  add_support_vectors(&t, 2, 0, {{4.0, 0.5}}, {-3.0}, 1.0);
  const auto m = t.view();
  REQUIRE(roam::model_is_valid(m));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-2.4, 6.4), uy(-2.4, 2.4);
  int starts = 0;
  while (starts < 60) {
    V2 x(ux(rng), uy(rng));
    auto r = roam::evaluate_learned(m, x);
    if ((r.status & roam::kInfoOutsideRegions) != 0) continue;
    ++starts;
    int cluster = r.cluster;
    bool reached = false;
    for (int step = 0; step < 3000 && !reached; ++step) {
      r = roam::evaluate_learned(m, x);
      REQUIRE(r.ok());
      if (r.cluster != cluster) {
        CAPTURE(x.transpose());
        CHECK(r.cluster == t.parent[std::size_t(cluster)]);  // only into the parent
        cluster = r.cluster;
      }
      x += 0.01 * r.velocity;
      reached = (x - V2(-0.5, 0)).norm() < 0.01;
    }
    CHECK(reached);
  }
}

// Two siblings above and below the x axis, both children of the root at the origin: the wall
// between them is y = 0 (for x beyond ~1.25), and both local attractors lie toward −x from it.
Tables<double, 2> sibling_model() {
  Tables<double, 2> t;
  t.k = 3;
  t.mean = {0, 0};
  t.scale = {1, 1};
  t.attractor = {-0.5, 0};
  t.centers = {0, 0, 2, 1, 2, -1};
  t.parent = {-1, 0, 0};
  t.local = {-0.5, 0, 0.9, 0.45, 0.9, -0.45};  // 0.9 of the way to the parent-face midpoints
  t.sv_begin.assign(7, 0u);
  for (int c = 0; c < 3; ++c) {
    t.bias.push_back(c == 0 ? 0.0 : (c == 1 ? 0.25 : -0.25));  // deviations of their own
    t.bias.push_back(1.0);
  }
  t.gamma.assign(6, 1.0);
  return t;
}

TEST_CASE("learned wall direction: tangent to the wall, the same from both sides, gated") {
  const auto t = sibling_model();
  const auto m = t.view();
  const auto wall = [&](int k, int j, const V2& ck, const V2& cj, double* gate) {
    return V2(roam::detail::wall_direction(m, k, j, V2(unit(ck)), V2(unit(cj)), gate));
  };
  double g12 = -1, g21 = -1;
  // Both lead toward −x along the wall: w = (−1, 0), taken in full.
  const V2 w12 = wall(1, 2, V2(-2.1, 0.45), V2(-2.1, -0.45), &g12);
  const V2 w21 = wall(2, 1, V2(-2.1, -0.45), V2(-2.1, 0.45), &g21);
  CHECK((w12 - V2(-1, 0)).norm() < 1e-15);
  CHECK((w12 - w21).norm() < 1e-15);
  CHECK(g12 == 1.0);
  CHECK(g21 == 1.0);
  // Not mirror images: still tangent (the normal part of ĉ_1 + ĉ_2 removed), still symmetric.
  const V2 a = wall(1, 2, V2(-1, 0.3), V2(-0.5, -1), &g12), b = wall(2, 1, V2(-0.5, -1), V2(-1, 0.3), &g21);
  CHECK(std::abs(a[1]) < 1e-15);
  CHECK((a - b).norm() < 1e-15);
  CHECK(g12 == g21);
  CHECK(g12 == 1.0);  // w · ĉ_2 = 0.5/√1.25 ≈ 0.447 ≥ 1/4
  // Nearly perpendicular to one of them (w · ĉ_2 = 0.2/√1.04 ≈ 0.196 < 1/4): partly.
  wall(1, 2, V2(-1, 0.3), V2(-0.2, -1), &g12);
  const double s = 0.2 / std::sqrt(1.04) * 4;
  CHECK(g12 == doctest::Approx(s * s * (3 - 2 * s)));
  // Opposite ways along the wall: no tangent leads toward both, the gate is shut.
  wall(1, 2, V2(-1, 0.1), V2(0.5, -0.9), &g12);
  CHECK(g12 == 0.0);
  wall(1, 2, V2(0, 1), V2(0, -1), &g12);  // straight off the wall on both sides: no tangent at all
  CHECK(g12 == 0.0);
}

TEST_CASE("learned velocity across a wall between siblings: continuous, along the wall on it") {
  const auto t = sibling_model();
  const auto m = t.view();
  REQUIRE(roam::model_is_valid(m));
  for (const double x : {1.6, 2.0, 3.0, 3.8}) {
    const V2 below = unit(roam::evaluate_learned(m, V2(x, -1e-12)).velocity);
    const V2 above = unit(roam::evaluate_learned(m, V2(x, 1e-12)).velocity);
    CAPTURE(x);
    CHECK(roam::evaluate_learned(m, V2(x, 1e-12)).cluster == 1);
    CHECK(roam::evaluate_learned(m, V2(x, -1e-12)).cluster == 2);
    CHECK((below - above).norm() < 1e-6);
    CHECK(std::abs(above[1]) < 1e-6);  // along the wall
    CHECK(above[0] < 0);               // toward the parent
    // Off the wall each side stays within π/2 of its reference direction, and in the band
    // (y < 0.08) moves away from the wall into its own cell (beyond it, the deviations of
    // ±0.25 rad turn both sides toward the wall).
    for (const double y : {0.02, 0.05, 0.1, 0.3}) {
      const V2 up = roam::evaluate_learned(m, V2(x, y)).velocity;
      const V2 down = roam::evaluate_learned(m, V2(x, -y)).velocity;
      CAPTURE(y);
      if (y < 0.08) {
        CHECK(up[1] > 0);
        CHECK(down[1] < 0);
      }
      CHECK(up.dot(toward_local(t, 1, V2(x, y))) > 0);
      CHECK(down.dot(toward_local(t, 2, V2(x, -y))) > 0);
    }
  }
  // Before the wall direction, the two sides were ĉ_1 and ĉ_2 there: 0.42 rad apart at x = 3.
  // A rollout started on the wall slides along it into the root and reaches the attractor.
  V2 x(3, 0);
  bool reached = false;
  for (int step = 0; step < 3000 && !reached; ++step) {
    const auto r = roam::evaluate_learned(m, x);
    REQUIRE(r.ok());
    x += 0.01 * r.velocity;
    reached = (x - V2(-0.5, 0)).norm() < 0.01;
  }
  CHECK(reached);
}

TEST_CASE("learned velocity across a wall between siblings in 3D and in Q16.16: continuous") {
  // The sibling model lifted into 3D (z = 0 for every center), each sibling with a tangent
  // deviation of its own: the wall is the plane y = 0 beyond x ≈ 1.25.
  Tables<double, 3> t;
  t.k = 3;
  t.mean = {0, 0, 0};
  t.scale = {1, 1, 1};
  t.attractor = {-0.5, 0, 0};
  t.centers = {0, 0, 0, 2, 1, 0, 2, -1, 0};
  t.parent = {-1, 0, 0};
  t.local = {-0.5, 0, 0, 0.9, 0.45, 0, 0.9, -0.45, 0};
  t.sv_begin.assign(10, 0u);
  t.bias = {0, 0, 1, 0.2, 0.1, 1, -0.15, 0.05, 1};
  t.gamma.assign(9, 1.0);
  const auto m = t.view();
  REQUIRE(roam::model_is_valid(m));
  for (const V3& on : {V3(2, 0, 0.3), V3(3, 0, -0.4), V3(3.5, 0, 0.1)}) {
    const auto a = roam::evaluate_learned(m, V3(on + V3(0, 1e-12, 0)));
    const auto b = roam::evaluate_learned(m, V3(on - V3(0, 1e-12, 0)));
    CAPTURE(on.transpose());
    CHECK(a.cluster == 1);
    CHECK(b.cluster == 2);
    CHECK((a.velocity.normalized() - b.velocity.normalized()).norm() < 1e-6);
    CHECK(std::abs(a.velocity.normalized()[1]) < 1e-6);  // in the wall's plane
    CHECK(a.velocity[0] < 0);
  }
  // Q16.16 tables of the 2D sibling model: the two sides of the wall one LSB apart give
  // directions a few LSB apart (before the wall direction: 0.42 rad at x = 3).
  using Q = roam::q16_16;
  const auto d = sibling_model();
  Tables<Q, 2> q;
  q.k = d.k;
  for (double v : d.mean) q.mean.push_back(Q(v));
  for (double v : d.scale) q.scale.push_back(Q(v));
  for (double v : d.attractor) q.attractor.push_back(Q(v));
  for (double v : d.centers) q.centers.push_back(Q(v));
  for (double v : d.local) q.local.push_back(Q(v));
  for (double v : d.bias) q.bias.push_back(Q(v));
  for (double v : d.gamma) q.gamma.push_back(Q(v));
  q.parent = d.parent;
  q.sv_begin = d.sv_begin;
  const auto mq = q.view();
  REQUIRE(roam::model_is_valid(mq));
  for (const double x : {1.6, 2.0, 3.0, 3.8}) {
    const roam::Vector<Q, 2> above(Q(x), Q::from_raw(1)), below(Q(x), Q::from_raw(-1));
    const auto a = roam::evaluate_learned(mq, above), b = roam::evaluate_learned(mq, below);
    CAPTURE(x);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(a.cluster == 1);
    CHECK(b.cluster == 2);
    const V2 va(double(a.velocity[0]), double(a.velocity[1])), vb(double(b.velocity[0]), double(b.velocity[1]));
    CHECK(std::abs(signed_angle(va, vb)) < 1e-3);
  }
}

TEST_CASE("learned field with an extra obstacle: rollouts avoid the ellipse and reach the attractor") {
  const auto t = line_model(0.2, 1.0);
  const auto m = t.view();
  roam::ObstacleSet<double, 2, 2> obstacles;
  roam::Obstacle<double, 2> e;
  e.center = V2(2.0, 0.1);
  e.semi_axes = V2(0.3, 0.7);
  obstacles.push_back(e);
  const roam::RoamParams<double> params;
  // The obstacle changes the field near it, less far away, not at all beyond the cut-off or
  // without obstacles; the status of the learned evaluation is kept.
  const V2 near(2.6, 0.3), far(-1.5, 1.5);
  const auto change = [&](const V2& x, const roam::RoamParams<double>& p) {
    return (roam::evaluate<2>(m, obstacles.view(), p, x).velocity - roam::evaluate_learned(m, x).velocity).norm();
  };
  CHECK(change(near, params) > 0.05);
  CHECK(change(far, params) < change(near, params));
  roam::RoamParams<double> cut = params;
  cut.gamma_cutoff = 3.0;
  CHECK(change(far, cut) == 0.0);
  CHECK((roam::evaluate<2>(m, roam::ObstacleView<double, 2>{}, params, near).velocity -
         roam::evaluate_learned(m, near).velocity)
            .norm() == 0.0);
  CHECK((roam::evaluate<2>(m, obstacles.view(), params, V2(2, 9)).status & roam::kInfoOutsideRegions) != 0);
  // ROAM from the sample's speed and directions: what the vector form gives.
  for (const V2& x : {near, far, V2(2.6, -0.4), V2(1.4, 0.9)}) {
    const auto l = roam::evaluate_learned(m, x);
    const auto plain = roam::rotational_avoid<2>(x, l.velocity, l.convergence, obstacles.view(), params);
    CHECK((roam::evaluate<2>(m, obstacles.view(), params, x).velocity - plain.velocity).norm() < 1e-12);
  }

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(2.5, 6.4), uy(-2.3, 2.3);
  std::vector<V2> starts = {V2(4.5, 1.0), V2(4.5, -1.0), V2(3.5, 2.0), V2(5.0, 0.3), V2(2.0, 2.0),
                            V2(2.0, -2.0), V2(2.8, 0.4)};
  while (starts.size() < 40) {
    const V2 x(ux(rng), uy(rng));
    if (roam::gamma_at(e, x) > 1.05 && (roam::evaluate_learned(m, x).status & roam::kInfoOutsideRegions) == 0) {
      starts.push_back(x);
    }
  }
  for (V2 x : starts) {
    const V2 start = x;
    double min_gamma = 1e300;
    bool reached = false;
    for (int step = 0; step < 3000 && !reached; ++step) {
      const auto r = roam::evaluate<2>(m, obstacles.view(), params, x);
      REQUIRE(r.ok());
      x += 0.01 * r.velocity;
      min_gamma = std::min(min_gamma, roam::gamma_at(e, x));
      reached = (x - V2(-0.5, 0)).norm() < 0.01;
    }
    CAPTURE(start.transpose());
    CAPTURE(x.transpose());
    CHECK(min_gamma > 1.0);
    CHECK(reached);
  }
}
