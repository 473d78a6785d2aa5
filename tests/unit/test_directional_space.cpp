#include <doctest/doctest.h>

#include <roam/directional_space.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using roam::Vector;

namespace {

template <int D>
Vector<double, D> random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector<double, D> v;
  for (int i = 0; i < D; ++i) v[i] = n(rng);
  return v.normalized();
}

template <int D>
void check_log_exp_round_trip() {
  std::mt19937 rng(7 + D);
  for (int i = 0; i < 2000; ++i) {
    const Vector<double, D> b0 = random_unit<D>(rng);
    const Vector<double, D> v = random_unit<D>(rng);
    const Vector<double, D> t = roam::log_map(b0, v);
    CHECK(std::abs(t.dot(b0)) < 1e-10);  // tangent at b0 (to rounding, amplified near −b0)
    CHECK(t.norm() == doctest::Approx(std::acos(std::clamp(b0.dot(v), -1.0, 1.0))).epsilon(1e-9));
    CHECK((roam::exp_map(b0, t) - v).norm() < 1e-12);
  }
}

}  // namespace

TEST_CASE("log and exp maps are inverse and measure angles, in 2D, 3D and 5D") {
  check_log_exp_round_trip<2>();
  check_log_exp_round_trip<3>();
  check_log_exp_round_trip<5>();
}

TEST_CASE("log map is accurate near 0 and pi, where arccos would not be") {
  const Vector<double, 3> b0(1, 0, 0);
  const double tiny = 1e-9;
  const Vector<double, 3> near(std::cos(tiny), std::sin(tiny), 0);
  CHECK(roam::log_map(b0, near).norm() == doctest::Approx(tiny).epsilon(1e-6));
  const Vector<double, 3> far(-std::cos(tiny), std::sin(tiny), 0);
  CHECK(roam::log_map(b0, far).norm() == doctest::Approx(M_PI - tiny).epsilon(1e-12));
}

TEST_CASE("the antiparallel direction has a defined log: length pi along any_perpendicular") {
  const Vector<double, 3> b0 = Vector<double, 3>(0.3, -0.5, 0.8).normalized();
  const Vector<double, 3> t = roam::log_map<double, 3>(b0, -b0);
  CHECK(t.norm() == doctest::Approx(M_PI));
  CHECK((t / M_PI - roam::any_perpendicular(b0)).norm() < 1e-15);
  CHECK(roam::log_map<double, 3>(b0, b0).norm() == 0.0);
}

TEST_CASE("2D fast path: signed angles agree with the general log map") {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Vector<double, 2> b0 = random_unit<2>(rng);
    const Vector<double, 2> v = random_unit<2>(rng);
    const double a = roam::signed_angle(b0, v);
    const Vector<double, 2> t = roam::log_map(b0, v);
    const Vector<double, 2> perp = roam::any_perpendicular(b0);
    CHECK(a == doctest::Approx(t.dot(perp)).epsilon(1e-9));
    CHECK((roam::rotate_by(b0, a) - v).norm() < 1e-12);
  }
}

TEST_CASE("weighted directional sum: one direction with weight 1 is itself, weight 0 the null") {
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    const Vector<double, 3> null = random_unit<3>(rng);
    Vector<double, 3> dirs[2] = {random_unit<3>(rng), random_unit<3>(rng)};
    double w1[2] = {1.0, 0.0};
    CHECK((roam::weighted_directional_sum(null, dirs, w1, 2) - dirs[0]).norm() < 1e-12);
    double w0[2] = {0.0, 0.0};
    CHECK((roam::weighted_directional_sum(null, dirs, w0, 2) - null).norm() < 1e-15);
    // Two equal weights of the same direction: the direction itself.
    Vector<double, 3> same[2] = {dirs[0], dirs[0]};
    double wh[2] = {0.5, 0.5};
    CHECK((roam::weighted_directional_sum(null, same, wh, 2) - dirs[0]).norm() < 1e-12);
  }
  // 2D: the sum of signed angles, by hand.
  const Vector<double, 2> null(1, 0);
  Vector<double, 2> d[2] = {Vector<double, 2>(0, 1), Vector<double, 2>(0, -1)};
  double w[2] = {0.75, 0.25};
  const Vector<double, 2> s = roam::weighted_directional_sum(null, d, w, 2);
  CHECK(std::atan2(s[1], s[0]) == doctest::Approx(0.75 * M_PI / 2 - 0.25 * M_PI / 2));
}

TEST_CASE("orthogonal bases are orthonormal with the given first column") {
  std::mt19937 rng(5);
  for (int i = 0; i < 500; ++i) {
    const Vector<double, 3> v3 = random_unit<3>(rng);
    const auto b3 = roam::orthogonal_basis(v3);
    CHECK((b3.transpose() * b3 - roam::Matrix<double, 3>::Identity()).norm() < 1e-12);
    CHECK((b3.col(0) - v3).norm() == 0.0);
    const Vector<double, 4> v4 = random_unit<4>(rng);
    const auto b4 = roam::orthogonal_basis(v4);
    CHECK((b4.transpose() * b4 - roam::Matrix<double, 4>::Identity()).norm() < 1e-12);
  }
  // The z axis, where the 3D completion switches branch.
  const auto bz = roam::orthogonal_basis(Vector<double, 3>(0, 0, 1));
  CHECK((bz.transpose() * bz - roam::Matrix<double, 3>::Identity()).norm() < 1e-12);
}

TEST_CASE("plane rotations: a to b, and the orthogonal complement is untouched") {
  const Vector<double, 3> a(1, 0, 0), b(0, 1, 0), z(0, 0, 1);
  const Vector<double, 3> e2 = roam::plane_direction(a, b);
  CHECK((roam::rotate_in_plane(a, a, e2, M_PI / 2) - b).norm() < 1e-15);
  CHECK((roam::rotate_in_plane(z, a, e2, 1.234) - z).norm() < 1e-15);
}

TEST_CASE("wrap_angle maps into (-pi, pi]") {
  CHECK(roam::math::wrap_angle(3 * M_PI / 2) == doctest::Approx(-M_PI / 2));
  CHECK(roam::math::wrap_angle(-M_PI) == doctest::Approx(M_PI));
  CHECK(roam::math::wrap_angle(M_PI) == doctest::Approx(M_PI));
  CHECK(roam::math::wrap_angle(0.25) == 0.25);
}
