// A defined, finite answer everywhere (docs/algorithm.md §7, edge cases).
#include <doctest/doctest.h>

#include "example_scenes.hpp"

#include <limits>

using roam::Vector;
using V2 = Vector<double, 2>;
using V3 = Vector<double, 3>;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

template <typename S, int D, int N>
void check_finite_everywhere(const roam::Scene<S, D, N>& s, const Vector<S, D>& x) {
  for (roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    auto sc = s;
    sc.method = m;
    const auto r = roam::evaluate(sc, x);
    INFO("method ", int(m), " at ", x.transpose());
    CHECK(roam::math::all_finite(r.velocity));
    if (!r.ok()) CHECK(r.velocity.isZero(S(0)));
  }
}
}  // namespace

TEST_CASE("non-finite positions give zero velocity and a fault") {
  const auto s = roam_test::ellipse_box_2d<double>();
  for (const V2& x : {V2(kNaN, 0), V2(0, kInf), V2(-kInf, kNaN)}) {
    for (roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
      auto sc = s;
      sc.method = m;
      const auto r = roam::evaluate(sc, x);
      CHECK_FALSE(r.ok());
      CHECK((r.status & roam::kFaultNonFiniteInput) != 0);
      CHECK(r.velocity.isZero(0));
    }
  }
}

TEST_CASE("non-finite obstacle parameters give zero velocity and a fault, not a crash") {
  auto s = roam_test::ellipse_box_2d<double>();
  s.obstacles[0].semi_axes[1] = kNaN;
  const auto r = roam::evaluate(s, V2(-1, 0.2));
  CHECK_FALSE(r.ok());
  CHECK(r.velocity.isZero(0));
  auto t = roam_test::ellipsoid_3d<double>();
  t.obstacles[0].center[2] = kInf;
  CHECK(roam::math::all_finite(roam::evaluate(t, V3(0, 1, 2)).velocity));
}

TEST_CASE("special positions: attractor, centers, reference points, surfaces, inside") {
  const auto s = roam_test::ellipse_box_2d<double>();
  check_finite_everywhere(s, s.dynamics.attractor);
  for (const auto& o : s.obstacles) {
    check_finite_everywhere(s, o.center);
    check_finite_everywhere(s, V2(o.center + o.rotation * o.semi_axes));                // corner
    check_finite_everywhere(s, V2(o.center + o.rotation * V2(o.semi_axes[0], 0)));      // surface
    check_finite_everywhere(s, V2(o.center + o.rotation * V2(0.5 * o.semi_axes[0], 0)));  // inside
  }
  const auto r = roam::evaluate(s, s.obstacles[0].center);
  CHECK((r.status & roam::kInfoInsideObstacle) != 0);
  const auto h = roam_test::boundary_2d<double>();
  check_finite_everywhere(h, h.obstacles[0].center);   // Γ_b at its maximum
  check_finite_everywhere(h, V2(20, 20));              // outside the hull
  const auto h3 = roam_test::hull_3d<double>();
  check_finite_everywhere(h3, V3(0, 0, 0));
  check_finite_everywhere(h3, V3(9, -9, 9));
}

TEST_CASE("the saddle line behind an obstacle and antiparallel directions are finite") {
  roam::Scene<double, 2, 2> s;
  s.dynamics.attractor = V2(3, 0);
  s.obstacles.push_back(roam::Obstacle<double, 2>{});  // unit circle at the origin
  for (double x : {-1.0, -1.0 - 1e-12, -1.5, -7.0}) check_finite_everywhere(s, V2(x, 0));
  for (double r : {0.1, 1.5707963267948966, 2.5, 3.141592653589793}) {
    s.roam.convergence_radius = r;
    check_finite_everywhere(s, V2(-1.2, 0));
    check_finite_everywhere(s, V2(-1.2, 1e-15));
    check_finite_everywhere(s, V2(5, 0));
  }
  roam::Scene<double, 3, 2> s3;
  s3.dynamics.attractor = V3(3, 0, 0);
  s3.obstacles.push_back(roam::Obstacle<double, 3>{});
  s3.roam.convergence_radius = 3.141592653589793;
  for (double x : {-1.0, -1.3, -5.0}) check_finite_everywhere(s3, V3(x, 0, 0));
}

TEST_CASE("huge and tiny coordinates stay finite") {
  const auto s = roam_test::ellipse_box_2d<double>();
  for (double m : {1e10, 1e100, 1e200, 1e300, 1.7e308, -1.7e308, 1e-300}) {
    check_finite_everywhere(s, V2(m, 0.3 * m));
    check_finite_everywhere(s, V2(m, 1));
  }
  const auto f = roam_test::ellipse_box_2d<float>();
  for (float m : {1e10f, 1e30f, 3.4e38f, -3.4e38f}) check_finite_everywhere(f, Vector<float, 2>(m, m));
  const auto s3 = roam_test::mixed_3d<double>();
  for (double m : {1e100, 1.7e308}) check_finite_everywhere(s3, V3(m, -m, m));
}

TEST_CASE("Γ exactly 1 and just inside an obstacle are finite, and flagged inside") {
  auto s = roam_test::ellipse_2d<double>();
  const auto& o = s.obstacles[0];
  const V2 on = o.center + o.rotation * V2(0, o.semi_axes[1]);
  check_finite_everywhere(s, on);
  const V2 in = o.center + o.rotation * V2(0, o.semi_axes[1] * (1 - 1e-12));
  const auto r = roam::evaluate(s, in);
  CHECK(r.ok());
  CHECK((r.status & roam::kInfoInsideObstacle) != 0);
}

// Found by tests/fuzz/core_eval: at 1e-38 from the centre of a 1e6 ellipse (float), the normal
// x_o ⊘ a is denormal, its norm keeps a few bits, and v / ‖v‖ came out 3.6% long — ROAM's
// speed with it. math::normalizing_unit rescales such vectors first.
TEST_CASE("denormal vectors still give unit vectors, and ROAM's speed stays within |f|") {
  const float tiny = std::numeric_limits<float>::min();
  const float den = std::numeric_limits<float>::denorm_min();
  for (const Vector<float, 2>& v : {Vector<float, 2>(3 * den, 4 * den), Vector<float, 2>(13 * den, -den),
                                   Vector<float, 2>(tiny / 64, tiny / 3)}) {
    CAPTURE(v.transpose());
    const Vector<float, 2> u = roam::math::normalizing_unit(v, roam::math::normalizing_norm(v));
    CHECK(std::abs(double(u.norm()) - 1.0) < 1e-6);
  }
  const Vector<double, 2> vd(7 * std::numeric_limits<double>::denorm_min(), 3 * std::numeric_limits<double>::denorm_min());
  CHECK(std::abs(roam::math::normalizing_unit(vd, roam::math::normalizing_norm(vd)).norm() - 1.0) < 1e-12);

  roam::ObstacleSet<float, 2, 1> obstacles;
  roam::Obstacle<float, 2> e;
  e.semi_axes = Vector<float, 2>(1e6f, 1e6f);
  e.rotation = roam::rotation_2d(0.5f);
  obstacles.push_back(e);
  roam::RoamParams<float> p;
  const Vector<float, 2> x(tiny, tiny), f(71.27734375f, tiny), c(tiny, tiny);
  const roam::Result<float, 2> r = roam::rotational_avoid(x, f, c, obstacles, p);
  REQUIRE(r.ok());
  CHECK(double(r.velocity.norm()) <= double(f.norm()) * (1 + 1e-6));
}
