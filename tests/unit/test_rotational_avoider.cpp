#include <doctest/doctest.h>

#include "example_scenes.hpp"

#include <cmath>
#include <random>

using roam::Vector;
using V2 = Vector<double, 2>;
using V3 = Vector<double, 3>;

namespace {

roam::Scene<double, 2, 4> circle_scene() {
  roam::Scene<double, 2, 4> s;
  s.dynamics.attractor = V2(3, 0);
  roam::Obstacle<double, 2> c;
  c.semi_axes = V2(1, 1);
  s.obstacles.push_back(c);
  return s;
}

}  // namespace

TEST_CASE("rotation weight: surface, far side of the convergence ball, saddle line, smoothing") {
  roam::RoamParams<double> p;
  using roam::detail::rotation_weight;
  CHECK(rotation_weight(0.5, 0.1, 0.1, 0.3, p) == 1.0);
  CHECK(rotation_weight(1.0, 0.1, 0.1, 0.3, p) == 1.0);
  CHECK(rotation_weight(2.0, M_PI / 2, 0.1, 0.3, p) == 0.5);  // |θc| ≥ R: plain 1/Γ
  CHECK(rotation_weight(2.0, 0.4, 0.4, 0.0, p) == 0.0);       // on the saddle line
  // q = 0.3 / min(R − 0.2, π/2) = 0.3 / 1.3708, w = (1/2)^(1/q^0.3)
  const double q = 0.3 / (M_PI / 2 - 0.2);
  CHECK(rotation_weight(2.0, 0.5, 0.2, 0.3, p) == doctest::Approx(std::pow(0.5, 1 / std::pow(q, 0.3))));
  CHECK(rotation_weight(2.0, 0.5, 0.2, 3.0, p) == doctest::Approx(0.5));  // q clipped at 1
}

TEST_CASE("on the surface the output is the tangent, at full speed when it leaves the surface") {
  auto s = circle_scene();
  const V2 x(0, 1);  // top of the unit circle; f = (3, -1) points down into it
  const auto r = roam::evaluate(s, x);
  REQUIRE(r.ok());
  CHECK(std::abs(r.velocity[1]) < 1e-12);
  CHECK(r.velocity[0] == doctest::Approx(std::sqrt(10.0)));
}

TEST_CASE("beyond the cut-off distance the dynamics are untouched") {
  auto s = circle_scene();
  s.roam.gamma_cutoff = 5.0;
  const V2 x(-10, 3);
  const auto r = roam::evaluate(s, x);
  CHECK((r.velocity - s.dynamics.evaluate(x)).norm() == 0.0);
}

TEST_CASE("the attractor is a rest point, and so is every point where f = 0") {
  auto s = roam_test::ellipse_box_2d<double>();
  const auto r = roam::evaluate(s, s.dynamics.attractor);
  CHECK(r.ok());
  CHECK(r.velocity.norm() == 0.0);
}

TEST_CASE("2D fast path and the general N-D composition agree") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), gam(1.0, 6.0), rad(0.3, 3.1),
      cs(0.1, 1.0);
  int rotated = 0;
  for (int i = 0; i < 5000; ++i) {
    const V2 f = roam::rotate_by(V2(1, 0), ang(rng));
    const V2 c = roam::rotate_by(V2(1, 0), ang(rng));
    const V2 b0 = roam::rotate_by(V2(1, 0), ang(rng));
    // A reference direction within 80° of b0, as for a star-shaped obstacle.
    const V2 r = roam::rotate_by(b0, 0.45 * ang(rng));
    roam::RoamParams<double> p;
    p.convergence_radius = rad(rng);
    p.smoothness = cs(rng);
    const double g = gam(rng);
    const V2 a = roam::detail::rotated_direction_2d(f, c, b0, r, g, p);
    const V2 b = roam::detail::rotated_direction_nd<double, 2>(f, c, b0, r, g, p);
    CHECK((a - b).norm() < 1e-9);
    if ((a - f).norm() > 1e-6) ++rotated;
  }
  CHECK(rotated > 2500);  // the comparison is not vacuous
}

TEST_CASE("3D in the plane z = 0 equals 2D (the N-D path against the 2D fast path)") {
  auto s2 = roam_test::ellipse_box_2d<double>();
  roam_test::Scene3<double> s3;
  s3.dynamics.attractor = V3(4, 1, 0);
  for (const auto& o : s2.obstacles) {
    roam::Obstacle<double, 3> o3;
    o3.shape = o.shape;
    o3.center = V3(o.center[0], o.center[1], 0);
    o3.semi_axes = V3(o.semi_axes[0], o.semi_axes[1], 50.0);
    o3.rotation.setIdentity();
    o3.rotation.topLeftCorner<2, 2>() = o.rotation;
    s3.obstacles.push_back(o3);
  }
  for (double param : {0.3, 1.5708, 2.6}) {
    s2.roam.convergence_radius = s3.roam.convergence_radius = param;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> ux(-4, 6), uy(-5, 4);
    int compared = 0;
    for (int i = 0; i < 3000; ++i) {
      const V2 x(ux(rng), uy(rng));
      if (roam_test::min_gamma(s2, x) < 1.01) continue;
      const auto r2 = roam::evaluate(s2, x);
      const auto r3 = roam::evaluate(s3, V3(x[0], x[1], 0));
      CHECK(std::abs(r3.velocity[2]) < 1e-9);
      CHECK((r3.velocity.head<2>() - r2.velocity).norm() < 1e-9 * (1 + r2.velocity.norm()));
      ++compared;
    }
    CHECK(compared > 2000);
  }
}

TEST_CASE("one obstacle on its surface dominates the direction; every obstacle can slow it") {
  auto both = roam_test::ellipse_box_2d<double>();
  roam_test::Scene2<double> box_only;
  box_only.dynamics = both.dynamics;
  box_only.obstacles.push_back(both.obstacles[1]);
  // A point on the box's surface: center + R (semi_x, 0).
  const V2 x = both.obstacles[1].center + both.obstacles[1].rotation * V2(0.8, 0.1);
  REQUIRE(roam::gamma_at(both.obstacles[1], x) == doctest::Approx(1.0));
  const auto a = roam::evaluate(both, x);
  const auto b = roam::evaluate(box_only, x);
  CHECK((a.velocity.normalized() - b.velocity.normalized()).norm() < 1e-12);
  // The sticky-surface slow-down looks at every close obstacle, weighted or not.
  CHECK(a.velocity.norm() <= b.velocity.norm() + 1e-12);
}

TEST_CASE("moving obstacles: approaching ones push the robot away faster than they come") {
  auto s = circle_scene();
  s.dynamics.attractor = V2(-3, 0);  // f at (-1, 0) points away from the circle
  s.obstacles[0].velocity = V2(-0.5, 0);
  const V2 x(-1.0, 0.0);              // on the surface, obstacle moving toward x
  const auto r = roam::evaluate(s, x);
  REQUIRE(r.ok());
  const V2 n(-1, 0);
  CHECK(r.velocity.dot(n) >= 1.3 * 0.5 - 1e-12);
  // Moving away: as if static.
  auto away = s;
  away.obstacles[0].velocity = V2(0.5, 0);
  auto still = s;
  still.obstacles[0].velocity = V2(0, 0);
  CHECK((roam::evaluate(away, x).velocity - roam::evaluate(still, x).velocity).norm() == 0.0);
}

TEST_CASE("a zero convergence velocity leaves the initial direction unrotated") {
  auto s = circle_scene();
  const V2 x(-1.5, 0.3);
  const V2 f(1, 0.2);
  roam::RoamParams<double> p;
  p.sticky_surface = false;
  const auto r = roam::rotational_avoid(x, f, V2(0, 0), s.obstacles, p);
  CHECK(r.velocity.normalized().dot(f.normalized()) == doctest::Approx(1.0));
}

TEST_CASE("more obstacles than the capacity: the first ones are used and it is reported") {
  auto s = roam_test::ellipse_box_2d<double>();
  const V2 x(-1, 0);
  const V2 f = s.dynamics.evaluate(x);
  const auto r = roam::rotational_avoid<1>(x, f, f, s.obstacles.view(), s.roam);
  CHECK((r.status & roam::kInfoCapacityExceeded) != 0);
  CHECK(r.ok());
}

TEST_CASE("float evaluates like double") {
  const auto sd = roam_test::ellipse_box_2d<double>();
  const auto sf = roam_test::ellipse_box_2d<float>();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(-4, 6), uy(-5, 4);
  for (int i = 0; i < 2000; ++i) {
    const V2 x(ux(rng), uy(rng));
    if (roam_test::min_gamma(sd, x) < 1.05) continue;
    const V2 vd = roam::evaluate(sd, x).velocity;
    const Vector<float, 2> vf = roam::evaluate(sf, x.cast<float>()).velocity;
    CHECK((vf.cast<double>() - vd).norm() <= 1e-4 * (1 + vd.norm()));
  }
}

TEST_CASE("f and c as speed and direction: the vector form's velocity, in 2D and 3D, with moving obstacles") {
  const auto s2 = roam_test::ellipse_box_2d<double>();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ux(-4, 6), uy(-5, 4), angle(-3.1, 3.1), speed(0.0, 2.0);
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const V2 x(ux(rng), uy(rng));
    if (roam_test::min_gamma(s2, x) < 1.02) continue;
    roam::SpeedAndDirection<double, 2> f, c;
    f.speed = speed(rng);
    c.speed = i % 5 == 0 ? 0.0 : speed(rng);  // a zero convergence velocity too
    const double a = angle(rng), b = a + 0.5 * angle(rng);
    f.direction = V2(std::cos(a), std::sin(a));
    c.direction = V2(std::cos(b), std::sin(b));
    const auto known = roam::rotational_avoid<4>(x, f, c, s2.obstacles.view(), s2.roam);
    const auto plain = roam::rotational_avoid<4>(x, V2(f.speed * f.direction), V2(c.speed * c.direction),
                                                 s2.obstacles.view(), s2.roam);
    CHECK(known.status == plain.status);
    CHECK((known.velocity - plain.velocity).norm() <= 1e-12 * (1 + plain.velocity.norm()));
    ++compared;
  }
  CHECK(compared > 1000);
  // A negative speed is no speed: the velocity it stands for is avoided like any other.
  {
    roam::SpeedAndDirection<double, 2> f, c;
    f.speed = -0.8;
    f.direction = V2(0.6, 0.8);
    c.speed = -0.5;
    c.direction = V2(1, 0);
    const V2 x(-1.2, 0.6);
    const auto known = roam::rotational_avoid<4>(x, f, c, s2.obstacles.view(), s2.roam);
    const auto plain = roam::rotational_avoid<4>(x, V2(-0.8 * f.direction), V2(-0.5 * c.direction), s2.obstacles.view(), s2.roam);
    CHECK((known.velocity - plain.velocity).norm() < 1e-12);
    CHECK(known.velocity != V2(-0.8 * f.direction));  // avoided, not passed through
  }
  // A moving obstacle: f relative to it is not f, so its norm and direction are computed again.
  auto moving = circle_scene();
  moving.obstacles[0].velocity = V2(0.4, -0.2);
  roam::SpeedAndDirection<double, 2> f;
  f.speed = 1.0;
  f.direction = V2(0.6, 0.8);
  const V2 x(-1.6, 0.4);
  const auto known = roam::rotational_avoid<4>(x, f, f, moving.obstacles.view(), moving.roam);
  const auto plain = roam::rotational_avoid<4>(x, V2(0.6, 0.8), V2(0.6, 0.8), moving.obstacles.view(), moving.roam);
  CHECK((known.velocity - plain.velocity).norm() < 1e-12);
  // 3D (the N-D composition).
  const auto s3 = roam_test::mixed_3d<double>();
  roam::SpeedAndDirection<double, 3> f3, c3;
  f3.speed = 0.7;
  f3.direction = V3(1, 2, -2) / 3.0;
  c3.speed = 0.7;
  c3.direction = V3(2, 1, 2) / 3.0;
  const V3 x3(-1.2, 0.3, 0.4);
  const auto k3 = roam::rotational_avoid<4>(x3, f3, c3, s3.obstacles.view(), s3.roam);
  const auto p3 = roam::rotational_avoid<4>(x3, V3(0.7 * f3.direction), V3(0.7 * c3.direction), s3.obstacles.view(), s3.roam);
  CHECK((k3.velocity - p3.velocity).norm() < 1e-12);
}
