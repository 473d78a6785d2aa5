#include <doctest/doctest.h>

#include "example_scenes.hpp"

#include <Eigen/LU>

#include <random>

using roam::Vector;
using V2 = Vector<double, 2>;
using V3 = Vector<double, 3>;

TEST_CASE("modulation with one obstacle is exactly E D E^-1 f") {
  auto s = roam_test::ellipsoid_3d<double>();
  s.method = roam::Method::modulation;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 3);
  int n = 0;
  for (int i = 0; i < 500; ++i) {
    const V3 x(u(rng), u(rng), u(rng));
    const auto surf = roam::surface_at(s.obstacles[0], x);
    if (surf.gamma < 1.0 || surf.gamma > 1e5) continue;
    const V3 f = s.dynamics.evaluate(x);
    roam::Matrix<double, 3> e = roam::orthogonal_basis(surf.normal);
    e.col(0) = surf.reference_direction;
    const V3 d(1 - 1 / surf.gamma, 1 + 1 / surf.gamma, 1 + 1 / surf.gamma);
    const V3 expected = e * d.asDiagonal() * e.inverse() * f;
    CHECK((roam::evaluate(s, x).velocity - expected).norm() < 1e-9 * (1 + expected.norm()));
    ++n;
  }
  CHECK(n > 300);
}

TEST_CASE("modulation removes the velocity into the obstacle at its surface") {
  roam::Scene<double, 2, 2> s;
  s.method = roam::Method::modulation;
  s.dynamics.attractor = V2(3, 0);
  roam::Obstacle<double, 2> c;
  s.obstacles.push_back(c);  // unit circle
  const auto r = roam::evaluate(s, V2(0, 1));
  CHECK(r.velocity.isApprox(V2(6, 0)));  // tangential part (3) doubled, normal part removed
  // Its known weakness: where f points at the reference point, the surface is a rest point.
  CHECK(roam::evaluate(s, V2(-1, 0)).velocity.norm() < 1e-12);
}

TEST_CASE("modulation far away is the initial dynamics") {
  auto s = roam_test::ellipse_box_2d<double>();
  s.method = roam::Method::modulation;
  const V2 x(-2000, 1500);
  const V2 f = s.dynamics.evaluate(x);
  CHECK((roam::evaluate(s, x).velocity - f).norm() < 2e-3 * f.norm());
}
