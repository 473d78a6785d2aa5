// fuzz target core_eval — the core evaluators on arbitrary bit patterns. The bytes choose the
// scalar (double or float), the dimension (2 or 3), up to 4 obstacles (shape, boundary flag,
// center, semi-axes, pose — an angle, a quaternion or a raw, possibly non-orthonormal matrix —
// margin, reference point, velocity), the position, the initial and convergence velocities, the
// linear dynamics and the ROAM parameters (R, c_s, sticky surface, Γ cut-off). Numbers are raw
// double or float bits (NaN, ±Inf, denormals, huge values), small fractions or special values
// (fuzz_support.hpp). Evaluated: roam::evaluate (rotation, modulation, none), rotational_avoid
// with separate f and c, modulation_avoid, each with the full and a smaller capacity. Asserts:
//  * every result is zero velocity with a fault bit, or finite; a non-finite position (or f, c)
//    always faults (kFaultNonFiniteInput);
//  * with proper rotations the bounds of core_checks.hpp hold (‖v‖ ≤ ‖f‖ + 2.6·V for ROAM),
//    except for subnormal velocities (see has_subnormal);
//  * a valid obstacle set (positive semi-axes, margins ≥ 0 and below a hull's semi-axes,
//    reference point inside, R in (0, π], c_s > 0) where every number is moderate
//    (|·| in [1e-6, 1e6] or 0) never faults, and its surfaces have Γ ≥ 0 and unit normal and
//    reference direction;
//  * more obstacles than the capacity sets kInfoCapacityExceeded.
#include <cmath>
#include <cstdint>
#include <string>

#include "core_checks.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr int kObstacles = 4;

template <typename S>
bool moderate(S v) {
  const double a = std::abs(static_cast<double>(v));
  return a == 0.0 || (a >= 1e-6 && a <= 1e6);
}

template <typename S, int D>
bool moderate(const roam::Vector<S, D>& v) {
  for (int i = 0; i < D; ++i) {
    if (!moderate(v[i])) return false;
  }
  return true;
}

template <typename S, int D>
roam::Vector<S, D> vec(roam_fuzz::ByteReader& in) {
  roam::Vector<S, D> v;
  for (int i = 0; i < D; ++i) v[i] = static_cast<S>(in.number());
  return v;
}

template <typename S, int D>
roam::Matrix<S, D> pose(roam_fuzz::ByteReader& in, bool raw) {
  roam::Matrix<S, D> r;
  if (raw) {
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) r(a, b) = static_cast<S>(in.number());
    return r;
  }
  if constexpr (D == 2) {
    return roam::rotation_2d(static_cast<S>(in.number()));
  } else {
    const S w = S(in.number()), x = S(in.number()), y = S(in.number()), z = S(in.number());
    return roam::rotation_from_quaternion(w, x, y, z);
  }
}

// What the scene loader accepts, and moderate: here a fault would be the evaluator's breakdown.
template <typename S, int D>
bool valid_and_moderate(const roam::Obstacle<S, D>& o) {
  if (!roam_fuzz::is_rotation(o.rotation) || !moderate(o.center) || !moderate(o.semi_axes) ||
      !moderate(o.margin) || !moderate(o.reference_point) || !moderate(o.velocity)) {
    return false;
  }
  if (!(o.semi_axes.minCoeff() > S(0)) || !(o.margin >= S(0))) return false;
  if (o.boundary && !(o.margin < o.semi_axes.minCoeff())) return false;
  roam::Obstacle<S, D> core = o;
  core.boundary = false;
  core.margin = S(0);
  return roam::gamma_at(core, roam::Vector<S, D>(o.center + o.rotation * o.reference_point)) < S(1);
}

template <typename S, int D>
void check_surfaces(const roam::Obstacle<S, D>& o, const roam::Vector<S, D>& x) {
  const roam::Surface<S, D> s = roam::surface_at(o, x);
  const double tol = std::is_same<S, float>::value ? 1e-5 : 1e-12;
  ROAM_FUZZ_CHECK(s.gamma >= S(0), "Γ negative or NaN for a valid obstacle at a moderate position");
  if (!(s.gamma < roam::default_gamma_cutoff<S>())) return;  // ignored by the avoiders anyway
  ROAM_FUZZ_CHECK(std::abs(double(s.normal.norm()) - 1.0) <= tol,
                  "normal not unit: " + roam_fuzz::describe(s.normal));
  ROAM_FUZZ_CHECK(std::abs(double(s.reference_direction.norm()) - 1.0) <= tol,
                  "reference direction not unit: " + roam_fuzz::describe(s.reference_direction));
}

template <typename S, int D>
void run(roam_fuzz::ByteReader& in, std::uint8_t config) {
  using V = roam::Vector<S, D>;
  const bool raw_poses = config & 4u;
  roam::Scene<S, D, kObstacles> scene;
  const int count = in.byte() % (kObstacles + 1);
  for (int i = 0; i < count; ++i) {
    const std::uint8_t flags = in.byte();
    roam::Obstacle<S, D> o;
    o.shape = flags & 1u ? roam::Shape::box : roam::Shape::ellipse;
    o.boundary = flags & 2u;
    o.center = vec<S, D>(in);
    o.semi_axes = vec<S, D>(in);
    o.rotation = pose<S, D>(in, raw_poses);
    if (flags & 4u) o.margin = S(in.number());
    if (flags & 8u) o.reference_point = vec<S, D>(in);
    if (flags & 16u) o.velocity = vec<S, D>(in);
    scene.obstacles.push_back(o);
  }
  const std::uint8_t pflags = in.byte();
  if (pflags & 1u) scene.roam.convergence_radius = S(in.number());
  if (pflags & 2u) scene.roam.smoothness = S(in.number());
  scene.roam.sticky_surface = pflags & 4u;
  if (pflags & 8u) scene.roam.gamma_cutoff = S(in.number());
  scene.dynamics.attractor = vec<S, D>(in);
  if (pflags & 16u) scene.dynamics.gain = S(in.number());
  if (pflags & 32u) scene.dynamics.max_speed = S(in.number());
  const V x = vec<S, D>(in);
  const V f = vec<S, D>(in);
  const V c = pflags & 64u ? vec<S, D>(in) : f;

#ifdef ROAM_FUZZ_TRACE
  // Triage: build with -DROAM_FUZZ_TRACE and a main that feeds one file to see the decoded input.
  std::fprintf(stderr, "%s %dD, %d obstacles\n", std::is_same<S, float>::value ? "float" : "double", D, count);
  for (const roam::Obstacle<S, D>& o : scene.obstacles) {
    std::fprintf(stderr, " shape %d boundary %d center %s semi %s margin %.17g ref %s vel %s\n", int(o.shape),
                int(o.boundary), roam_fuzz::describe(o.center).c_str(), roam_fuzz::describe(o.semi_axes).c_str(),
                double(o.margin), roam_fuzz::describe(o.reference_point).c_str(),
                roam_fuzz::describe(o.velocity).c_str());
    for (int a = 0; a < D; ++a) std::fprintf(stderr, "  R row %s\n", roam_fuzz::describe(roam::Vector<S, D>(o.rotation.row(a).transpose())).c_str());
  }
  std::fprintf(stderr, " R %.17g cs %.17g sticky %d cutoff %.17g attractor %s gain %.17g max %.17g\n x %s f %s c %s\n",
              double(scene.roam.convergence_radius), double(scene.roam.smoothness), int(scene.roam.sticky_surface),
              double(scene.roam.gamma_cutoff), roam_fuzz::describe(scene.dynamics.attractor).c_str(),
              double(scene.dynamics.gain), double(scene.dynamics.max_speed), roam_fuzz::describe(x).c_str(),
              roam_fuzz::describe(f).c_str(), roam_fuzz::describe(c).c_str());
#endif
  const bool x_finite = roam::math::all_finite(x);
  const roam::RoamParams<S>& p = scene.roam;
  bool valid = x_finite && moderate(x) && moderate(scene.dynamics.attractor) &&
               moderate(scene.dynamics.gain) && scene.dynamics.gain > S(0) &&
               moderate(scene.dynamics.max_speed) && p.convergence_radius > S(0) &&
               p.convergence_radius <= roam::math::pi<S>() && moderate(p.convergence_radius) &&
               p.smoothness > S(0) && moderate(p.smoothness) &&
               p.gamma_cutoff == roam::default_gamma_cutoff<S>();
  for (const roam::Obstacle<S, D>& o : scene.obstacles) valid = valid && valid_and_moderate(o);
  if (valid) {
    for (const roam::Obstacle<S, D>& o : scene.obstacles) check_surfaces(o, x);
  }

  // The scene evaluator, every method.
  for (const roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    scene.method = m;
    const roam::Result<S, D> r = roam::evaluate(scene, x);
    roam_fuzz::check_scene_evaluation(scene, x, r, "evaluate(scene)");
    if (!x_finite) ROAM_FUZZ_CHECK(r.status & roam::kFaultNonFiniteInput, "non-finite x, no fault");
    ROAM_FUZZ_CHECK(r.ok() || !valid, "evaluate(scene) faulted (status " + std::to_string(r.status) +
                                          ") on a valid, moderate input; method " +
                                          std::to_string(int(m)));
  }

  // The avoiders with separate f and c, at full and reduced capacity.
  bool rotations = true;
  for (const roam::Obstacle<S, D>& o : scene.obstacles) rotations = rotations && roam_fuzz::is_rotation(o.rotation);
  const bool f_finite = x_finite && roam::math::all_finite(f);
  const bool fc_finite = f_finite && roam::math::all_finite(c);
  const bool fc_moderate = moderate(f) && moderate(c);
  const roam::ObstacleView<S, D> view = scene.obstacles.view();
  // modulation_avoid takes no convergence velocity: only x and f must be finite there.
  const auto check = [&](roam::Method m, const roam::Result<S, D>& r, int capacity, const char* what) {
    roam_fuzz::check_defined(r, what);
    const bool inputs_finite = m == roam::Method::modulation ? f_finite : fc_finite;
    if (!inputs_finite) ROAM_FUZZ_CHECK(r.status & roam::kFaultNonFiniteInput, std::string(what) + ": non-finite input, no fault");
    if (rotations && !roam_fuzz::has_subnormal(c) && !roam_fuzz::any_subnormal_velocity(view))
      roam_fuzz::check_bounded(m, f, roam_fuzz::largest_obstacle_speed(view, capacity), r, what);
    ROAM_FUZZ_CHECK(r.ok() || !(valid && fc_moderate),
                    std::string(what) + " faulted on a valid, moderate input (status " +
                        std::to_string(r.status) + ")");
    if (r.ok() && view.size() > capacity) {
      // The capacity is noticed only once an obstacle is evaluated at all.
      ROAM_FUZZ_CHECK(r.status & roam::kInfoCapacityExceeded, std::string(what) + ": capacity not reported");
    }
  };
  check(roam::Method::rotation, roam::rotational_avoid<kObstacles>(x, f, c, view, p), kObstacles,
        "rotational_avoid");
  check(roam::Method::rotation, roam::rotational_avoid<2>(x, f, c, view, p), 2, "rotational_avoid<2>");
  roam::ModulationParams<S> mp;
  mp.gamma_cutoff = p.gamma_cutoff;
  check(roam::Method::modulation, roam::modulation_avoid<kObstacles>(x, f, view, mp), kObstacles,
        "modulation_avoid");
  check(roam::Method::modulation, roam::modulation_avoid<2>(x, f, view, mp), 2, "modulation_avoid<2>");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  roam_fuzz::ByteReader in(data, size);
  const std::uint8_t config = in.byte();
  switch (config & 3u) {
    case 0:
      run<double, 2>(in, config);
      break;
    case 1:
      run<double, 3>(in, config);
      break;
    case 2:
      run<float, 2>(in, config);
      break;
    default:
      run<float, 3>(in, config);
      break;
  }
  return 0;
}
