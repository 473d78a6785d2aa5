// Properties of ROAM over thousands of points, for every example scene (2D and 3D, several
// obstacles, inside hulls): no motion into an obstacle at its surface, no effect far away,
// continuity away from the saddle line, and rollouts that reach the attractor without
// entering any obstacle.
#include <doctest/doctest.h>

#include "example_scenes.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using roam::Vector;

namespace {

template <int D>
using SceneD = roam::Scene<double, D, roam_test::kCap>;

template <int D>
struct Box {
  Vector<double, D> lo, hi;
};

template <int D>
Vector<double, D> sample(std::mt19937& rng, const Box<D>& b) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vector<double, D> x;
  for (int i = 0; i < D; ++i) x[i] = b.lo[i] + u(rng) * (b.hi[i] - b.lo[i]);
  return x;
}

/// A static copy: rollouts integrate a frozen scene, so obstacle velocities are removed.
template <int D>
SceneD<D> frozen(SceneD<D> s) {
  for (int i = 0; i < s.obstacles.size(); ++i) s.obstacles[i].velocity.setZero();
  return s;
}

/// A point on the surface of obstacle `o` (random direction), pushed `eps` into free space.
template <int D>
Vector<double, D> surface_point(std::mt19937& rng, const roam::Obstacle<double, D>& o, double eps) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector<double, D> u;
  for (int i = 0; i < D; ++i) u[i] = n(rng);
  u.normalize();
  // Bisection on the ray from the center for Γ = 1 (works for every star-shaped shape here).
  double lo = 0.0, hi = 1.0;
  auto gamma_at = [&](double t) { return roam::gamma_at(o, Vector<double, D>(o.center + t * u)); };
  const bool inside_is_low = !o.boundary;
  while ((gamma_at(hi) < 1.0) == inside_is_low) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((gamma_at(mid) < 1.0) == inside_is_low) lo = mid; else hi = mid;
  }
  const Vector<double, D> p = o.center + 0.5 * (lo + hi) * u;
  return p + eps * roam::surface_at(o, p).normal;
}

template <int D>
void check_no_motion_into_surfaces(const SceneD<D>& s0, const char* name) {
  const SceneD<D> s = frozen<D>(s0);
  std::mt19937 rng(17);
  int checked = 0;
  for (int k = 0; k < s.obstacles.size(); ++k) {
    for (int i = 0; i < 1500; ++i) {
      const Vector<double, D> x = surface_point<D>(rng, s.obstacles[k], 1e-9);
      if (roam_test::min_gamma(s, x) < 1.0) continue;  // inside another obstacle
      const auto r = roam::evaluate(s, x);
      REQUIRE(r.ok());
      const Vector<double, D> n = roam::surface_at(s.obstacles[k], x).normal;
      const double f = s.dynamics.evaluate(x).norm();
      INFO(std::string(name), " obstacle ", k, " at ", x.transpose(), " velocity ", r.velocity.transpose());
      CHECK(r.velocity.dot(n) >= -1e-6 * f);
      ++checked;
    }
  }
  CHECK(checked > 1000 * s.obstacles.size());
}

template <int D>
void check_far_field(const SceneD<D>& s, const char* name) {
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 1.0);
  int far_field = 0;  // samples with Γ ≥ 100
  for (int i = 0; i < 2000; ++i) {
    Vector<double, D> u;
    for (int j = 0; j < D; ++j) u[j] = n(rng);
    const double dist = std::exp(6.0 + 4.0 * (i % 10) / 10.0);
    const Vector<double, D> x = s.dynamics.attractor + dist * u.normalized();
    const double g = roam_test::min_gamma(s, x);
    const Vector<double, D> f = s.dynamics.evaluate(x);
    const auto r = roam::evaluate(s, x);
    REQUIRE(r.ok());
    const double angle = roam::angle_between<double, D>(r.velocity.normalized(), f.normalized());
    const double speed_ratio = r.velocity.norm() / f.norm();
    INFO(std::string(name), " at ", x.transpose(), " Γ ", g);
    // Each obstacle turns the direction by at most w·2π with w ≤ 1/Γ.
    CHECK(angle <= 2 * M_PI / g);
    CHECK(speed_ratio <= 1.0 + 1e-12);
    if (s.roam.sticky_surface) {
      CHECK(speed_ratio >= 1.0 - 1.0 / g);  // (1 + m/Γ), m ≥ −1
    } else {
      // The safe slow-down (1 + 0.8 n·v)^((1/(Γ−1))^(1/3)) fades only like Γ^(−1/3).
      CHECK(speed_ratio >= std::pow(0.2, std::cbrt(1.0 / (g - 1.0))) - 1e-12);
    }
    // Far field: Γ ≥ 100, where the bounds above say something (the turn ≤ 3.6°).
    if (g >= 100.0) ++far_field;
  }
  CHECK(far_field == 2000);  // every sample was in the far field
}

/// True when some obstacle's convergence direction lies within `tol` rad of its (flipped, for a
/// hull) reference direction: the neighbourhood of the saddle line, where ROAM is continuous
/// but steep by design.
template <int D>
bool near_saddle(const SceneD<D>& s, const Vector<double, D>& x, double tol) {
  const Vector<double, D> c = s.dynamics.evaluate(x);
  if (c.norm() == 0) return true;
  for (const auto& o : s.obstacles) {
    const auto surf = roam::surface_at(o, x);
    const Vector<double, D> r = o.boundary ? Vector<double, D>(-surf.reference_direction)
                                           : surf.reference_direction;
    if (roam::angle_between<double, D>(c.normalized(), r) < tol) return true;
  }
  return false;
}

template <int D>
void check_continuity(const SceneD<D>& s, const Box<D>& box, const char* name) {
  std::mt19937 rng(29);
  std::normal_distribution<double> n(0.0, 1.0);
  const double delta = 1e-7;
  int checked = 0;
  for (int i = 0; i < 6000; ++i) {
    const Vector<double, D> x = sample<D>(rng, box);
    if (roam_test::min_gamma(s, x) < 1.01 || near_saddle<D>(s, x, 0.05)) continue;
    Vector<double, D> u;
    for (int j = 0; j < D; ++j) u[j] = n(rng);
    const Vector<double, D> y = x + delta * u.normalized();
    if (near_saddle<D>(s, y, 0.05)) continue;
    const auto a = roam::evaluate(s, x);
    const auto b = roam::evaluate(s, y);
    const double slope = (a.velocity - b.velocity).norm() / delta;
    INFO(std::string(name), " at ", x.transpose(), " slope ", slope);
    CHECK(slope < 1e3 * (1.0 + a.velocity.norm()));
    ++checked;
  }
  CHECK(checked > 2000);
}

template <int D>
void check_rollouts(const SceneD<D>& s0, const Box<D>& box, int starts, const char* name) {
  const SceneD<D> s = frozen<D>(s0);
  std::mt19937 rng(31);
  const double dt = 0.01;
  int reached = 0, tried = 0;
  double worst_gamma = 1e300;
  long worst_steps = 0;
  for (int i = 0; i < 40 * starts && tried < starts; ++i) {
    Vector<double, D> x = sample<D>(rng, box);
    if (roam_test::min_gamma(s, x) < 1.1) continue;
    ++tried;
    long step = 0;
    for (; step < 30000; ++step) {
      if ((x - s.dynamics.attractor).norm() < 0.05) break;
      const auto r = roam::evaluate(s, x);
      REQUIRE(r.ok());
      x += dt * r.velocity;
      worst_gamma = std::min(worst_gamma, roam_test::min_gamma(s, x));
    }
    if ((x - s.dynamics.attractor).norm() < 0.05) ++reached;
    worst_steps = std::max(worst_steps, step);
  }
  std::printf("rollouts %-16s %3d/%3d reached, most steps %ld, smallest Γ on any path %.6f\n",
              name, reached, tried, worst_steps, worst_gamma);
  CHECK(tried == starts);
  CHECK(reached == tried);
  CHECK(worst_gamma > 1.0);
}

const Box<2> kBox2{Vector<double, 2>(-4, -5), Vector<double, 2>(6, 4)};
const Box<2> kHullBox2{Vector<double, 2>(-5, -3.5), Vector<double, 2>(5, 3.5)};
const Box<3> kBox3{Vector<double, 3>(-3, -3, -3), Vector<double, 3>(4, 3, 3)};
const Box<3> kHullBox3{Vector<double, 3>(-4, -3, -2.5), Vector<double, 3>(4, 3, 2.5)};

}  // namespace

TEST_CASE("at every obstacle surface the velocity never points into the obstacle") {
  check_no_motion_into_surfaces<2>(roam_test::ellipse_box_2d<double>(), "ellipse_box_2d");
  check_no_motion_into_surfaces<2>(roam_test::boundary_2d<double>(), "boundary_2d");
  check_no_motion_into_surfaces<2>(roam_test::wide_radius_2d<double>(), "wide_radius_2d");
  check_no_motion_into_surfaces<3>(roam_test::ellipsoid_3d<double>(), "ellipsoid_3d");
  check_no_motion_into_surfaces<3>(roam_test::mixed_3d<double>(), "mixed_3d");
  check_no_motion_into_surfaces<3>(roam_test::hull_3d<double>(), "hull_3d");
}

TEST_CASE("far from the obstacles the dynamics are unchanged (to O(1/Γ))") {
  check_far_field<2>(roam_test::ellipse_box_2d<double>(), "ellipse_box_2d");
  check_far_field<2>(frozen<2>(roam_test::wide_radius_2d<double>()), "wide_radius_2d");
  check_far_field<3>(roam_test::ellipsoid_3d<double>(), "ellipsoid_3d");
  check_far_field<3>(frozen<3>(roam_test::mixed_3d<double>()), "mixed_3d");
}

TEST_CASE("the field is continuous away from the saddle line") {
  check_continuity<2>(roam_test::ellipse_box_2d<double>(), kBox2, "ellipse_box_2d");
  check_continuity<2>(roam_test::boundary_2d<double>(), kHullBox2, "boundary_2d");
  check_continuity<2>(roam_test::wide_radius_2d<double>(), kBox2, "wide_radius_2d");
  check_continuity<3>(roam_test::ellipsoid_3d<double>(), kBox3, "ellipsoid_3d");
  check_continuity<3>(roam_test::mixed_3d<double>(), kBox3, "mixed_3d");
  check_continuity<3>(roam_test::hull_3d<double>(), kHullBox3, "hull_3d");
}

TEST_CASE("rollouts from many starts reach the attractor without entering any obstacle") {
  check_rollouts<2>(roam_test::ellipse_2d<double>(), kBox2, 150, "ellipse_2d");
  check_rollouts<2>(roam_test::ellipse_box_2d<double>(), kBox2, 150, "ellipse_box_2d");
  check_rollouts<2>(roam_test::boundary_2d<double>(), kHullBox2, 150, "boundary_2d");
  check_rollouts<2>(roam_test::wide_radius_2d<double>(), kBox2, 150, "wide_radius_2d");
  check_rollouts<3>(roam_test::ellipsoid_3d<double>(), kBox3, 80, "ellipsoid_3d");
  check_rollouts<3>(roam_test::mixed_3d<double>(), kBox3, 80, "mixed_3d");
  check_rollouts<3>(roam_test::hull_3d<double>(), kHullBox3, 80, "hull_3d");
}
