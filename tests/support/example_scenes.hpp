// The example scenes of examples/scenes/, built in code so that core tests need no file I/O.
// Keep in step with the JSON files (the host-tool tests load those and compare).
#ifndef ROAM_TESTS_EXAMPLE_SCENES_HPP
#define ROAM_TESTS_EXAMPLE_SCENES_HPP

#include <roam/roam.hpp>

namespace roam_test {

constexpr int kCap = 8;
template <typename S>
using Scene2 = roam::Scene<S, 2, kCap>;
template <typename S>
using Scene3 = roam::Scene<S, 3, kCap>;

template <typename S, int D>
roam::Obstacle<S, D> ellipse(const roam::Vector<S, D>& c, const roam::Vector<S, D>& a) {
  roam::Obstacle<S, D> o;
  o.center = c;
  o.semi_axes = a;
  return o;
}

template <typename S>
roam::Vector<S, 2> v2(double x, double y) {
  return roam::Vector<S, 2>(S(x), S(y));
}
template <typename S>
roam::Vector<S, 3> v3(double x, double y, double z) {
  return roam::Vector<S, 3>(S(x), S(y), S(z));
}

template <typename S>
Scene2<S> ellipse_2d() {
  Scene2<S> s;
  s.dynamics.attractor = v2<S>(4.0, 1.0);
  auto e = ellipse<S, 2>(v2<S>(1.0, 0.5), v2<S>(1.0, 2.0));
  e.rotation = roam::rotation_2d(S(0.5235987755982988));
  s.obstacles.push_back(e);
  return s;
}

template <typename S>
Scene2<S> ellipse_box_2d() {
  Scene2<S> s = ellipse_2d<S>();
  roam::Obstacle<S, 2> b;
  b.shape = roam::Shape::box;
  b.center = v2<S>(2.6, -2.4);
  b.semi_axes = v2<S>(0.8, 0.5);
  b.rotation = roam::rotation_2d(S(-0.349));
  s.obstacles.push_back(b);
  return s;
}

template <typename S>
Scene2<S> boundary_2d() {
  Scene2<S> s;
  s.dynamics.attractor = v2<S>(3.0, 0.5);
  s.dynamics.max_speed = S(2);
  auto hull = ellipse<S, 2>(v2<S>(0.0, 0.0), v2<S>(5.0, 3.0));
  hull.rotation = roam::rotation_2d(S(0.2));
  hull.boundary = true;
  s.obstacles.push_back(hull);
  auto inner = ellipse<S, 2>(v2<S>(0.5, 0.2), v2<S>(0.8, 1.2));
  inner.rotation = roam::rotation_2d(S(-0.4));
  inner.margin = S(0.1);
  s.obstacles.push_back(inner);
  return s;
}

template <typename S>
Scene2<S> wide_radius_2d() {
  Scene2<S> s;
  s.dynamics.attractor = v2<S>(5.0, 0.0);
  s.dynamics.gain = S(0.8);
  auto e = ellipse<S, 2>(v2<S>(1.5, 0.3), v2<S>(0.7, 1.5));
  e.rotation = roam::rotation_2d(S(0.3));
  e.reference_point = v2<S>(0.2, -0.6);
  s.obstacles.push_back(e);
  roam::Obstacle<S, 2> b;
  b.shape = roam::Shape::box;
  b.center = v2<S>(-1.5, -1.0);
  b.semi_axes = v2<S>(0.6, 0.4);
  b.rotation = roam::rotation_2d(S(0.7));
  b.margin = S(0.15);
  b.velocity = v2<S>(0.3, 0.4);
  s.obstacles.push_back(b);
  s.roam.convergence_radius = S(2.5);
  s.roam.smoothness = S(0.5);
  s.roam.sticky_surface = false;
  return s;
}

template <typename S>
Scene3<S> ellipsoid_3d() {
  Scene3<S> s;
  s.dynamics.attractor = v3<S>(3.0, 0.5, 0.2);
  auto e = ellipse<S, 3>(v3<S>(0.5, 0.0, 0.3), v3<S>(0.8, 1.2, 0.6));
  e.rotation = roam::rotation_from_quaternion(S(0.9238795325112867), S(0), S(0),
                                              S(0.3826834323650898));
  e.margin = S(0.1);
  s.obstacles.push_back(e);
  return s;
}

template <typename S>
Scene3<S> mixed_3d() {
  Scene3<S> s;
  s.dynamics.attractor = v3<S>(3.0, 0.0, 0.0);
  s.dynamics.gain = S(1.2);
  auto e = ellipse<S, 3>(v3<S>(0.0, 0.6, 0.0), v3<S>(0.6, 0.9, 0.5));
  e.rotation = roam::rotation_from_quaternion(S(0.8660254037844387), S(0.5), S(0), S(0));
  s.obstacles.push_back(e);
  roam::Obstacle<S, 3> b;
  b.shape = roam::Shape::box;
  b.center = v3<S>(1.2, -0.8, 0.4);
  b.semi_axes = v3<S>(0.4, 0.5, 0.3);
  b.rotation = roam::rotation_from_quaternion(S(0.9659258262890683), S(0), S(0.25881904510252074),
                                              S(0));
  b.margin = S(0.1);
  b.velocity = v3<S>(0.0, 0.2, -0.1);
  s.obstacles.push_back(b);
  s.roam.convergence_radius = S(2.2);
  return s;
}

template <typename S>
Scene3<S> hull_3d() {
  Scene3<S> s;
  s.dynamics.attractor = v3<S>(1.5, 0.5, 0.0);
  auto hull = ellipse<S, 3>(v3<S>(0, 0, 0), v3<S>(4.0, 3.0, 2.5));
  hull.boundary = true;
  s.obstacles.push_back(hull);
  s.obstacles.push_back(ellipse<S, 3>(v3<S>(-0.5, 0, 0), v3<S>(0.6, 0.6, 0.6)));
  return s;
}

/// Smallest Γ over the scene's obstacles at x (boundaries included, as their inverted Γ).
template <typename S, int D, int N>
S min_gamma(const roam::Scene<S, D, N>& s, const roam::Vector<S, D>& x) {
  S g = std::numeric_limits<S>::max();
  for (const auto& o : s.obstacles) g = roam::math::min(g, roam::gamma_at(o, x));
  return g;
}

}  // namespace roam_test

#endif
