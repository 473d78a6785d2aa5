// Built with GCC's -mgeneral-regs-only at -Os (see CMakeLists.txt): the compiler rejects any
// floating-point instruction, so this translation unit compiling at all proves that a whole
// Q16.16 evaluation — ROAM and modulation in 2D and 3D, boxes, hulls, moving obstacles, a learned
// model, and every math function — runs on integer instructions only, as on a Cortex-M3.
// Literals like `Q(0.3)` in core and here must fold to integers (roam::Fixed forces its
// floating constructor inline for that); -Os is the optimization level that folds least.
// No floating point here either: results are checked on raw integers.
#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include <cstdio>

namespace {

using Q = roam::q16_16;

int evaluate_all(std::int32_t a, std::int32_t b) {
  roam::Scene<Q, 2, 4> s;
  s.dynamics.attractor << Q(4), Q(1);
  roam::Obstacle<Q, 2> e;
  e.center << Q(1), Q(0.5);
  e.semi_axes << Q(1), Q(2);
  e.rotation = roam::rotation_2d(Q(0.5236));
  s.obstacles.push_back(e);
  roam::Obstacle<Q, 2> box;
  box.shape = roam::Shape::box;
  box.center << Q(2.6), Q(-2.4);
  box.semi_axes << Q(0.8), Q(0.5);
  box.margin = Q(0.1);
  box.velocity << Q(0.2), Q(0.1);
  s.obstacles.push_back(box);
  const roam::Vector<Q, 2> x(Q::from_raw(a), Q::from_raw(b));
  const auto r1 = roam::evaluate(s, x);
  s.roam.sticky_surface = false;
  s.roam.convergence_radius = Q(2.5);
  const auto r2 = roam::evaluate(s, x);
  s.method = roam::Method::modulation;
  const auto r3 = roam::evaluate(s, x);

  roam::Scene<Q, 3, 4> s3;
  roam::Obstacle<Q, 3> e3;
  e3.rotation = roam::rotation_from_quaternion(Q(0.92388), Q(0), Q(0), Q(0.38268));
  e3.velocity << Q(0.1), Q(0), Q(0);
  s3.obstacles.push_back(e3);
  roam::Obstacle<Q, 3> hull;
  hull.boundary = true;
  hull.semi_axes << Q(4), Q(3), Q(2.5);
  s3.obstacles.push_back(hull);
  const roam::Vector<Q, 3> x3(Q::from_raw(a), Q::from_raw(b), Q::from_raw(a / 2));
  const auto r4 = roam::evaluate(s3, x3);
  s3.method = roam::Method::modulation;
  const auto r5 = roam::evaluate(s3, x3);

  static const Q mean[2] = {Q(1), Q(2)}, scale[2] = {Q(2), Q(0.5)}, attractor[2] = {Q(-0.5), Q(0)};
  static const Q centers[6] = {Q(0), Q(0), Q(1.5), Q(0.5), Q(3), Q(0)};
  static const Q local[6] = {Q(-0.5), Q(0), Q(0.7), Q(0.22), Q(2.2), Q(0.28)};
  static const std::int32_t parent[3] = {-1, 0, 1};
  static const std::uint32_t sv_begin[7] = {0, 1, 2, 3, 4, 5, 6};
  static const Q sv[12] = {Q(0.2), Q(0.3), Q(-0.4), Q(-0.2), Q(1.2), Q(0.8),
                           Q(1.5), Q(0.4), Q(3.1), Q(-0.2), Q(2.8), Q(0.5)};
  static const Q coef[6] = {Q(0.3), Q(0.5), Q(-0.25), Q(0.4), Q(0.2), Q(0.35)};
  static const Q bias[6] = {Q(0.05), Q(1.0), Q(-0.1), Q(1.2), Q(0.0), Q(0.8)};
  static const Q gamma[6] = {Q(1.0), Q(0.5), Q(2.0), Q(1.0), Q(1.5), Q(0.8)};
  roam::LearnedModel<Q, 2> m;
  m.cluster_count = 3;
  m.position_mean = mean;
  m.position_scale = scale;
  m.attractor = attractor;
  m.centers = centers;
  m.parent = parent;
  m.local_attractor = local;
  m.region_radius = Q(2);
  m.gamma_power = Q(2);
  m.max_deviation = Q(1.2);
  m.min_speed = Q(0.2);
  m.max_speed = Q(2);
  m.fade_radius = Q(0.3);
  m.sv_begin = sv_begin;
  m.support_vectors = sv;
  m.sv_coefficients = coef;
  m.svr_bias = bias;
  m.svr_gamma = gamma;
  const auto r6 = roam::evaluate<4>(m, s.obstacles.view(), s.roam, x);

  const Q y = Q::from_raw(b);
  const Q math = sqrt(y) + exp(y) + log(y) + pow(y, Q(1) / Q(3)) + sin(y) + cos(y) + atan2(y, -y) + abs(-y);
  int bad = 0;
  for (const auto& r : {r1, r2, r3}) bad += !r.ok() || !(r.velocity.squaredNorm() > Q(0));
  for (const auto& r : {r4, r5}) bad += !r.ok() || !(r.velocity.squaredNorm() > Q(0));
  bad += !r6.ok() || !(r6.velocity.squaredNorm() > Q(0));
  bad += !(math > Q(0));
  return bad;
}

}  // namespace

int main(int argc, char**) {
  // Positions from argc so that nothing folds at compile time: (−2, 0.3 + …).
  const int bad = evaluate_all(-2 * 65536, 19661 + argc - 1);
  std::printf("fixed point, integer instructions only: %d failed evaluations, %u overflows\n", bad,
              roam::fixed_point_overflows());
  return bad == 0 && roam::fixed_point_overflows() == 0 ? 0 : 1;
}
