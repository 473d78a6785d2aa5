// core_checks.hpp — the properties every core evaluation must have, checked by the fuzz targets
// that evaluate scenes (scene_json, core_eval) and learned models (model_json).
//
//  * A fault bit comes with exactly zero velocity (status.hpp); without one the velocity is
//    finite.
//  * Bounded. With proper rotations (orthonormal obstacle poses, as the loaders build them):
//      ROAM        ‖v‖ ≤ ‖f‖ + 2.6·V  — the speed is at most ‖f − v_obs‖ (sticky surface and the
//                  safe slow-down only reduce it) and ‖v_obs‖ ≤ 1.3·V, V the largest obstacle
//                  speed (weights sum to 1, the fade is ≤ 1, normals are unit);
//      modulation  ‖v‖ ≤ (‖f‖ + 1.3·V)·2·D^(D/2)·10⁶ + 1.3·V — ‖E D E⁻¹‖ ≤ 2‖E‖‖E⁻¹‖ and
//                  the evaluator falls back to an orthonormal E where |det E| ≤ 10⁻⁶;
//      none        v = f.
//    The bound is checked in long double with a relative slack for the scalar's rounding.
#ifndef ROAM_FUZZ_CORE_CHECKS_HPP_INCLUDED
#define ROAM_FUZZ_CORE_CHECKS_HPP_INCLUDED

#include <roam/roam.hpp>

#include <cmath>
#include <string>

#include "fuzz_support.hpp"

namespace roam_fuzz {

template <typename S>
constexpr long double rounding_slack() {
  return std::is_same<S, float>::value ? 1e-4L : 1e-9L;
}

template <typename S, int D>
long double norm_ld(const roam::Vector<S, D>& v) {
  long double sum = 0;
  for (int i = 0; i < D; ++i) sum += static_cast<long double>(v[i]) * static_cast<long double>(v[i]);
  return std::sqrt(sum);
}

inline std::string num(long double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9Lg", v);
  return buffer;
}

template <typename S, int D>
std::string describe(const roam::Vector<S, D>& v) {
  std::string s = "(";
  char buffer[40];
  for (int i = 0; i < D; ++i) {
    std::snprintf(buffer, sizeof buffer, "%.17g", static_cast<double>(v[i]));
    s += (i ? ", " : "") + std::string(buffer);
  }
  return s + ")";
}

/// True when some coefficient is subnormal. Unit vectors made from such vectors (v/‖v‖) are off
/// by up to tens of percent — a subnormal has only a few significant bits — so the bounds are not
/// checked for subnormal velocities (physically meaningless: below 1e-308 or 1e-38); finiteness
/// and the fault rule still are.
template <typename S, int D>
bool has_subnormal(const roam::Vector<S, D>& v) {
  for (int i = 0; i < D; ++i) {
    if (v[i] != S(0) && std::abs(v[i]) < std::numeric_limits<S>::min()) return true;
  }
  return false;
}

template <typename S, int D>
bool any_subnormal_velocity(roam::ObstacleView<S, D> obstacles) {
  for (int i = 0; i < obstacles.size(); ++i) {
    if (has_subnormal(obstacles[i].velocity)) return true;
  }
  return false;
}

/// Faults carry zero velocity; results without a fault are finite.
template <typename S, int D>
void check_defined(const roam::Result<S, D>& r, const char* what) {
  if (!r.ok()) {
    ROAM_FUZZ_CHECK(r.velocity.isZero(S(0)),
                    std::string(what) + ": fault without zero velocity " + describe(r.velocity));
  } else {
    ROAM_FUZZ_CHECK(roam::math::all_finite(r.velocity),
                    std::string(what) + ": non-finite velocity without a fault bit");
  }
}

/// Largest obstacle speed among the first `count` obstacles (the ones an evaluator uses).
template <typename S, int D>
long double largest_obstacle_speed(roam::ObstacleView<S, D> obstacles, int capacity) {
  long double v = 0;
  const int n = obstacles.size() < capacity ? obstacles.size() : capacity;
  for (int i = 0; i < n; ++i) v = std::fmax(v, norm_ld(obstacles[i].velocity));
  return v;
}

/// The bound of the header comment for the result `r` of `method` with initial velocity f.
template <typename S, int D>
void check_bounded(roam::Method method, const roam::Vector<S, D>& f, long double obstacle_speed,
                   const roam::Result<S, D>& r, const char* what) {
  if (!r.ok() || has_subnormal(f)) return;
  const long double fn = norm_ld(f);
  const long double vn = norm_ld(r.velocity);
  const long double slack = 1 + rounding_slack<S>();
  long double bound = 0;
  switch (method) {
    case roam::Method::rotation:
      bound = (fn + 2.6L * obstacle_speed) * slack;
      break;
    case roam::Method::modulation:
      bound = ((fn + 1.3L * obstacle_speed) * 2 * std::pow(static_cast<long double>(D), D / 2.0L) *
                   1e6L +
               1.3L * obstacle_speed) *
              slack;
      break;
    case roam::Method::none:
      bound = fn;
      break;
  }
  // Denormal-sized inputs: allow the smallest normal numbers of rounding on top.
  bound += 4 * static_cast<long double>(std::numeric_limits<S>::min());
  ROAM_FUZZ_CHECK(vn <= bound, std::string(what) + " (method " + std::to_string(int(method)) +
                                   ", status " + std::to_string(r.status) + "): |v| = " +
                                   num(vn) + " exceeds the bound " + num(bound) + " (|f| = " +
                                   num(fn) + ", V = " + num(obstacle_speed) + ")");
}

/// True when R is a rotation to rounding (RᵀR = I, det +1) — the bounds need unit normals.
template <typename S, int D>
bool is_rotation(const roam::Matrix<S, D>& r) {
  const roam::Matrix<long double, D> m = r.template cast<long double>();
  // Finite first: Eigen's maxCoeff skips NaN entries, and (1, 1; 0, ∞) passed as a rotation.
  if (!m.allFinite()) return false;
  const long double tol = std::is_same<S, float>::value ? 1e-6L : 1e-14L;
  return ((m.transpose() * m - roam::Matrix<long double, D>::Identity()).cwiseAbs().maxCoeff() <=
          tol) &&
         m.determinant() > 0;
}

/// The full check of a scene evaluation at x.
template <typename S, int D, int N>
void check_scene_evaluation(const roam::Scene<S, D, N>& scene, const roam::Vector<S, D>& x,
                            const roam::Result<S, D>& r, const char* what) {
  check_defined(r, what);
  if (!r.ok()) return;
  bool rotations = true;
  for (const roam::Obstacle<S, D>& o : scene.obstacles) rotations = rotations && is_rotation(o.rotation);
  if (!rotations || any_subnormal_velocity(scene.obstacles.view())) return;
  check_bounded(scene.method, scene.dynamics.evaluate(x),
                largest_obstacle_speed(scene.obstacles.view(), N), r, what);
}

}  // namespace roam_fuzz

#endif  // ROAM_FUZZ_CORE_CHECKS_HPP_INCLUDED
