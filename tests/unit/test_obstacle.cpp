#include <doctest/doctest.h>

#include <roam/fixed_point.hpp>
#include <roam/obstacle.hpp>
#include <roam/pose.hpp>

#include <Eigen/LU>

#include <cmath>
#include <random>

using roam::Obstacle;
using roam::Vector;
using V2 = Vector<double, 2>;
using V3 = Vector<double, 3>;

namespace {

Obstacle<double, 2> ellipse2(double ax, double ay) {
  Obstacle<double, 2> o;
  o.semi_axes = V2(ax, ay);
  return o;
}

Obstacle<double, 2> box2(double ax, double ay) {
  Obstacle<double, 2> o = ellipse2(ax, ay);
  o.shape = roam::Shape::box;
  return o;
}

}  // namespace

TEST_CASE("ellipse: Γ is 1 on the surface, 1 + radial distance outside, ‖x ⊘ a‖ inside") {
  const auto e = ellipse2(2.0, 1.0);
  for (double t = 0; t < 2 * M_PI; t += 0.1) {
    CHECK(roam::gamma_at(e, V2(2 * std::cos(t), std::sin(t))) == doctest::Approx(1.0));
  }
  CHECK(roam::gamma_at(e, V2(3, 0)) == doctest::Approx(2.0));   // 1 unit beyond (2, 0)
  CHECK(roam::gamma_at(e, V2(0, 2)) == doctest::Approx(2.0));   // 1 unit beyond (0, 1)
  CHECK(roam::gamma_at(e, V2(1, 0)) == doctest::Approx(0.5));
  CHECK(roam::gamma_at(e, V2(0, 0)) == 0.0);
  // Along the diagonal ray: the surface point is x/‖x ⊘ a‖, Γ − 1 the distance to it.
  const V2 x(3, 3);
  const double pn = std::hypot(3.0 / 2.0, 3.0);
  CHECK(roam::gamma_at(e, x) == doctest::Approx(1 + (x - x / pn).norm()));
}

TEST_CASE("ellipse: the normal is the outward surface normal, rotated with the pose") {
  auto e = ellipse2(2.0, 1.0);
  for (double t = 0; t < 2 * M_PI; t += 0.3) {
    const V2 p(2 * std::cos(t), std::sin(t));
    const V2 tangent(-2 * std::sin(t), std::cos(t));
    const auto s = roam::surface_at(e, p);
    CHECK(std::abs(s.normal.dot(tangent)) < 1e-12);
    CHECK(s.normal.dot(p) > 0);  // outward
    CHECK(s.normal.norm() == doctest::Approx(1.0));
  }
  e.rotation = roam::rotation_2d(M_PI / 2);  // long axis along y now
  e.center = V2(1, 1);
  CHECK(roam::gamma_at(e, V2(1, 4)) == doctest::Approx(2.0));
  const auto s = roam::surface_at(e, V2(1, 4));
  CHECK((s.normal - V2(0, 1)).norm() < 1e-12);
  CHECK((s.reference_direction - V2(0, -1)).norm() < 1e-12);
}

TEST_CASE("ellipse: a margin adds to every semi-axis") {
  auto e = ellipse2(2.0, 1.0);
  e.margin = 0.5;
  CHECK(roam::gamma_at(e, V2(3, 0)) == doctest::Approx(1.5));
  CHECK(roam::gamma_at(e, V2(2.5, 0)) == doctest::Approx(1.0));
}

TEST_CASE("boundary: Γ is inverted, the normal points into the free interior, margin shrinks") {
  auto hull = ellipse2(2.0, 1.0);
  hull.boundary = true;
  auto s = roam::surface_at(hull, V2(1, 0));
  CHECK(s.gamma == doctest::Approx(2.0));
  CHECK((s.normal - V2(-1, 0)).norm() < 1e-12);
  CHECK(roam::gamma_at(hull, V2(3, 0)) == doctest::Approx(0.5));  // outside the hull: < 1
  CHECK(roam::gamma_at(hull, V2(0, 0)) == std::numeric_limits<double>::max());
  hull.margin = 0.5;
  CHECK(roam::gamma_at(hull, V2(1.5, 0)) == doctest::Approx(1.0));
}

TEST_CASE("box: Γ = 1 + Euclidean distance outside, face or corner normal") {
  const auto b = box2(1.0, 0.5);
  auto s = roam::surface_at(b, V2(2, 0));
  CHECK(s.gamma == doctest::Approx(2.0));
  CHECK((s.normal - V2(1, 0)).norm() < 1e-12);
  s = roam::surface_at(b, V2(2, 1.5));
  CHECK(s.gamma == doctest::Approx(1 + std::sqrt(2.0)));
  CHECK((s.normal - V2(1, 1).normalized()).norm() < 1e-12);
  s = roam::surface_at(b, V2(-2, -1.5));
  CHECK((s.normal - V2(-1, -1).normalized()).norm() < 1e-12);
  CHECK(roam::gamma_at(b, V2(1, 0.3)) == doctest::Approx(1.0));
  CHECK(roam::gamma_at(b, V2(0.4, 0.5)) == doctest::Approx(1.0));
}

TEST_CASE("box: inside, Γ = ‖x‖/(‖x‖ + depth) and the nearest face's normal") {
  const auto b = box2(1.0, 0.5);
  auto s = roam::surface_at(b, V2(0.5, 0.2));
  const double r = std::hypot(0.5, 0.2);
  CHECK(s.gamma == doctest::Approx(r / (r + 0.3)));
  CHECK((s.normal - V2(0, 1)).norm() < 1e-12);
  s = roam::surface_at(b, V2(0.9, -0.1));  // nearest face is x = +1
  CHECK((s.normal - V2(1, 0)).norm() < 1e-12);
  s = roam::surface_at(b, V2(0.5, -0.2));
  CHECK((s.normal - V2(0, -1)).norm() < 1e-12);
}

TEST_CASE("box: the margin rounds the box") {
  auto b = box2(1.0, 0.5);
  b.margin = 0.2;
  CHECK(roam::gamma_at(b, V2(2, 0)) == doctest::Approx(1.8));
  CHECK(roam::gamma_at(b, V2(1.2, 0)) == doctest::Approx(1.0));
  // At the corner the surface is a circle of radius 0.2 around (1, 0.5).
  const V2 c = V2(1, 0.5) + 0.2 * V2(1, 1).normalized();
  CHECK(roam::gamma_at(b, c) == doctest::Approx(1.0));
  CHECK(roam::gamma_at(b, V2(1.1, 0)) == doctest::Approx(1.1 / 1.2));
}

TEST_CASE("3D: quaternion poses and ellipsoids") {
  const double h = std::sqrt(0.5);
  const auto r = roam::rotation_from_quaternion(h, 0.0, 0.0, h);  // 90° about z
  CHECK((r * V3(1, 0, 0) - V3(0, 1, 0)).norm() < 1e-12);
  CHECK((r.transpose() * r - roam::Matrix<double, 3>::Identity()).norm() < 1e-12);
  CHECK(r.determinant() == doctest::Approx(1.0));
  Obstacle<double, 3> e;
  e.semi_axes = V3(2, 1, 0.5);
  e.rotation = r;
  CHECK(roam::gamma_at(e, V3(0, 3, 0)) == doctest::Approx(2.0));
  CHECK(roam::gamma_at(e, V3(0, 0, 1.5)) == doctest::Approx(2.0));
  const auto s = roam::surface_at(e, V3(0, 3, 0));
  CHECK((s.normal - V3(0, 1, 0)).norm() < 1e-12);
  Obstacle<double, 3> b = e;
  b.shape = roam::Shape::box;
  CHECK(roam::gamma_at(b, V3(-2, 3, 1.5)) == doctest::Approx(1 + std::sqrt(1.0 + 1.0 + 1.0)));
}

TEST_CASE("reference direction: toward the reference point, defined at it") {
  auto e = ellipse2(2.0, 1.0);
  e.center = V2(1, 0);
  e.rotation = roam::rotation_2d(M_PI / 2);
  e.reference_point = V2(0.5, 0);  // obstacle frame: world (1, 0.5)
  auto s = roam::surface_at(e, V2(1, 3));
  CHECK((s.reference_direction - V2(0, -1)).norm() < 1e-12);
  s = roam::surface_at(e, V2(1, 0.5));
  CHECK((s.reference_direction - V2(1, 1) / std::sqrt(2.0)).norm() < 1e-12);
}

TEST_CASE("float obstacles agree with double") {
  Obstacle<float, 2> f;
  f.semi_axes = Vector<float, 2>(2.f, 1.f);
  f.rotation = roam::rotation_2d(0.3f);
  Obstacle<double, 2> d;
  d.semi_axes = V2(2, 1);
  d.rotation = roam::rotation_2d(0.3);
  for (double x = -4; x <= 4; x += 0.37) {
    const double g = roam::gamma_at(d, V2(x, 0.7));
    CHECK(double(roam::gamma_at(f, Vector<float, 2>(float(x), 0.7f))) ==
          doctest::Approx(g).epsilon(1e-5));
  }
}

namespace {

// Random obstacles of every kind (ellipse, box; boundary or not; with a margin or none) and
// random points in and around them: gamma_at must give surface_at's Γ to the bit.
template <typename S, int D>
int gamma_alone_mismatches(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.05, 2);
  int mismatches = 0;
  for (int n = 0; n < 200; ++n) {
    Obstacle<S, D> o;
    o.shape = n % 2 ? roam::Shape::box : roam::Shape::ellipse;
    o.boundary = n % 4 == 3;
    for (int i = 0; i < D; ++i) {
      o.center[i] = S(u(rng));
      o.semi_axes[i] = S(pos(rng));
    }
    o.margin = n % 3 == 0 ? S(0) : S(0.2 * pos(rng));
    if constexpr (D == 2) {
      o.rotation = roam::rotation_2d(S(3 * u(rng)));
    } else {
      const Vector<double, 4> q = Vector<double, 4>(u(rng), u(rng), u(rng), u(rng)).normalized();
      o.rotation = roam::rotation_from_quaternion(S(q[0]), S(q[1]), S(q[2]), S(q[3]));
    }
    for (int k = 0; k < 20; ++k) {
      Vector<S, D> x;
      for (int i = 0; i < D; ++i) x[i] = o.center[i] + S(3 * u(rng));
      if (k == 0) x = o.center;
      const S alone = roam::gamma_at(o, x), full = roam::surface_at(o, x).gamma;
      if (!(alone == full)) ++mismatches;
    }
  }
  return mismatches;
}

}  // namespace

TEST_CASE("gamma_at is surface_at's Γ to the bit, for every shape, scalar and dimension") {
  CHECK(gamma_alone_mismatches<double, 2>(1) == 0);
  CHECK(gamma_alone_mismatches<double, 3>(2) == 0);
  CHECK(gamma_alone_mismatches<float, 2>(3) == 0);
  CHECK(gamma_alone_mismatches<float, 3>(4) == 0);
  CHECK(gamma_alone_mismatches<roam::q16_16, 2>(5) == 0);
  CHECK(gamma_alone_mismatches<roam::q16_16, 3>(6) == 0);
}
