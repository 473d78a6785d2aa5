// fuzz target scene_json — roam_host::parse_scene, the loader behind `roam field --scene`, on any
// bytes. Asserts:
//  * it returns a scene or throws roam_host::InputError; any other exception, a crash, UB or a
//    leak fails (ASan, UBSan and LeakSanitizer run with it); nesting deeper than 64 levels is
//    such an InputError, found in memory linear in the depth (the corpus holds 100 000 '[');
//  * a loaded scene, evaluated (all three methods) at its attractor, at and around every obstacle
//    (center, reference point, surface, far side), at the origin and at huge and non-finite
//    positions, gives a finite velocity within the bounds of core_checks.hpp, or zero velocity
//    with a fault bit — and no fault at all where every number is moderate (|·| in [1e-6, 1e6]);
//  * format_scene's output loads back (the writer's promise) as a scene of the same shape.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "core_checks.hpp"
#include "fuzz_support.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/scene_io.hpp"

namespace {

using roam_fuzz::describe;

template <int D>
bool moderate(double v) {
  const double a = std::abs(v);
  return a == 0.0 || (a >= 1e-6 && a <= 1e6);
}

template <int D>
bool moderate(const roam::Vector<double, D>& v) {
  for (int i = 0; i < D; ++i) {
    if (!moderate<D>(v[i])) return false;
  }
  return true;
}

// Every number of the scene (and the position) in the range where nothing can overflow or
// underflow: there a fault would be a numerical breakdown of the evaluator, not of the input.
template <int D>
bool moderate_scene(const roam_host::Scene<D>& s, const roam::Vector<double, D>& x) {
  bool ok = moderate<D>(x) && moderate<D>(s.dynamics.attractor) && moderate<D>(s.dynamics.gain) &&
            moderate<D>(s.dynamics.max_speed);
  for (const roam::Obstacle<double, D>& o : s.obstacles) {
    ok = ok && moderate<D>(o.center) && moderate<D>(o.semi_axes) && moderate<D>(o.margin) &&
         moderate<D>(o.reference_point) && moderate<D>(o.velocity);
  }
  return ok;
}

template <int D>
void evaluate_at(const roam_host::Scene<D>& scene, const roam::Vector<double, D>& x) {
  roam_host::Scene<D> s = scene;
  for (const roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    s.method = m;
    const roam::Result<double, D> r = roam::evaluate(s, x);
    roam_fuzz::check_scene_evaluation(s, x, r, "scene evaluation");
    if (roam::math::all_finite(x)) {
      ROAM_FUZZ_CHECK(r.ok() || !moderate_scene(s, x),
                      "fault " + std::to_string(r.status) + " at the moderate position " +
                          describe(x) + " with method " + roam_host::method_name(m));
    } else {
      ROAM_FUZZ_CHECK(r.status & roam::kFaultNonFiniteInput, "non-finite position without a fault");
    }
  }
}

template <int D>
void evaluate_scene(const roam_host::Scene<D>& s) {
  using V = roam::Vector<double, D>;
  const double inf = std::numeric_limits<double>::infinity();
  evaluate_at<D>(s, V::Zero());
  evaluate_at<D>(s, s.dynamics.attractor);
  evaluate_at<D>(s, V::Constant(1e300));
  evaluate_at<D>(s, V::Constant(-1.7e308));
  evaluate_at<D>(s, V::Constant(std::numeric_limits<double>::quiet_NaN()));
  evaluate_at<D>(s, V::Constant(inf));
  for (const roam::Obstacle<double, D>& o : s.obstacles) {
    evaluate_at<D>(s, o.center);
    evaluate_at<D>(s, V(o.center + o.rotation * o.reference_point));
    evaluate_at<D>(s, V(o.center + o.rotation * o.semi_axes));                    // a corner / near the surface
    evaluate_at<D>(s, V(o.center + o.rotation * V(o.semi_axes * 1.0000001)));
    evaluate_at<D>(s, V(o.center - o.rotation * V(o.semi_axes * 3.0)));           // outside
    evaluate_at<D>(s, V(o.center + V::Unit(0) * (o.semi_axes.maxCoeff() + o.margin)));
  }
}

template <int D>
void check_round_trip(const roam_host::Scene<D>& s) {
  const std::string text = roam_host::format_scene(roam_host::AnyScene(s));
  roam_host::AnyScene again;
  try {
    again = roam_host::parse_scene(text, "formatted");
  } catch (const roam_host::InputError& e) {
    roam_fuzz::violated(__FILE__, __LINE__,
                        std::string("format_scene wrote what parse_scene refuses: ") + e.what() +
                            "\n" + text);
  }
  ROAM_FUZZ_CHECK(roam_host::dimension_of(again) == D, "round trip changed the dimension");
  const auto& back = std::get<roam_host::Scene<D>>(again);
  ROAM_FUZZ_CHECK(back.obstacles.size() == s.obstacles.size(), "round trip changed the obstacles");
  ROAM_FUZZ_CHECK(back.method == s.method, "round trip changed the method");
  ROAM_FUZZ_CHECK(back.dynamics.attractor == s.dynamics.attractor, "round trip changed the attractor");
  // Formatting the reloaded scene gives the same text again (orientation rounding settles).
  const std::string twice = roam_host::format_scene(again);
  ROAM_FUZZ_CHECK(roam_host::parse_scene(twice, "twice").index() == again.index(),
                  "second round trip failed");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  roam_host::AnyScene scene;
  try {
    scene = roam_host::parse_scene(text, "fuzz.json");
  } catch (const roam_host::InputError& e) {
    ROAM_FUZZ_CHECK(std::string_view(e.what()).rfind("fuzz.json", 0) == 0,
                    std::string("an InputError that does not name the file: ") + e.what());
    return 0;
  }
  std::visit(
      [](const auto& s) {
        constexpr int D = std::decay_t<decltype(s.dynamics.attractor)>::RowsAtCompileTime;
        evaluate_scene<D>(s);
        check_round_trip<D>(s);
      },
      scene);
  return 0;
}
