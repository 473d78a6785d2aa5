// fuzz target model_json — roam_host::read_model_file (model files, JSON) on any bytes. Asserts:
//  * it returns a model or throws roam_host::InputError naming the file; nothing else (no other
//    exception type, crash, UB or leak; nesting deeper than 64 levels is such an InputError);
//  * a loaded model passes roam::model_is_valid, and the core's learned evaluator
//    (roam::evaluate_learned) at the attractor, the mean, every center, local attractor and a few
//    support vectors, far away and at non-finite positions gives either a fault with zero
//    velocity, or finite velocity and convergence velocity with ‖v‖ ≤ max_speed (the speed is
//    clamped to [min_speed, max_speed], faded, and multiplies a unit direction);
//  * with an obstacle added (roam::evaluate: ROAM around it, learned field as initial dynamics)
//    the bound of core_checks.hpp holds: ‖v‖ ≤ max_speed + 2.6·V.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "core_checks.hpp"
#include "fuzz_support.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"

namespace {

using roam_fuzz::norm_ld;

template <int D>
void evaluate_at(const roam_host::ModelData& data, const roam::LearnedModel<double, D>& m,
                 const roam::Vector<double, D>& x) {
  const roam::LearnedSample<double, D> l = roam::evaluate_learned(m, x);
  if (!l.ok()) {
    ROAM_FUZZ_CHECK(l.velocity.isZero(0.0) && l.convergence.isZero(0.0),
                    "learned fault without zero velocity");
  } else {
    ROAM_FUZZ_CHECK(roam::math::all_finite(l.velocity) && roam::math::all_finite(l.convergence),
                    "learned result not finite without a fault");
    const long double bound = static_cast<long double>(data.max_speed) * (1 + 1e-12L);
    ROAM_FUZZ_CHECK(norm_ld(l.velocity) <= bound && norm_ld(l.convergence) <= bound,
                    "learned speed " + std::to_string(double(norm_ld(l.velocity))) +
                        " above max_speed " + std::to_string(data.max_speed));
    ROAM_FUZZ_CHECK(l.cluster >= 0 && l.cluster < data.cluster_count, "cluster index out of range");
  }
  if (!roam::math::all_finite(x)) {
    ROAM_FUZZ_CHECK(l.status & roam::kFaultNonFiniteInput, "non-finite position without a fault");
  }

  // One moving ellipse next to x: ROAM with the learned field as initial dynamics.
  roam::ObstacleSet<double, D, 2> obstacles;
  roam::Obstacle<double, D> o;
  o.center = x + roam::Vector<double, D>::Constant(1.0);
  o.velocity = roam::Vector<double, D>::Constant(0.5);
  obstacles.push_back(o);
  const roam::RoamParams<double> p;
  const roam::Result<double, D> r = roam::evaluate<2>(m, obstacles.view(), p, x);
  roam_fuzz::check_defined(r, "learned evaluation with an obstacle");
  if (r.ok()) {
    roam_fuzz::check_bounded(roam::Method::rotation, l.velocity,
                             roam_fuzz::largest_obstacle_speed(obstacles.view(), 2), r,
                             "learned evaluation with an obstacle");
  }
}

template <int D>
void evaluate_model(const roam_host::ModelData& data) {
  const roam::LearnedModel<double, D> m = data.view<D>();
  ROAM_FUZZ_CHECK(roam::model_is_valid(m), "read_model_file returned an invalid model");
  using V = roam::Vector<double, D>;
  const auto physical = [&](const double* normalized) {
    V x;
    for (int i = 0; i < D; ++i) x[i] = data.position_mean[i] + data.position_scale[i] * normalized[i];
    return x;
  };
  evaluate_at<D>(data, m, Eigen::Map<const V>(data.position_mean.data()));
  evaluate_at<D>(data, m, physical(data.attractor.data()));
  evaluate_at<D>(data, m, V::Zero());
  evaluate_at<D>(data, m, V::Constant(1e300));
  evaluate_at<D>(data, m, V::Constant(-1.7e308));
  evaluate_at<D>(data, m, V::Constant(std::numeric_limits<double>::quiet_NaN()));
  evaluate_at<D>(data, m, V::Constant(-std::numeric_limits<double>::infinity()));
  for (int k = 0; k < data.cluster_count && k < 16; ++k) {
    evaluate_at<D>(data, m, physical(&data.centers[std::size_t(k * D)]));
    evaluate_at<D>(data, m, physical(&data.local_attractor[std::size_t(k * D)]));
  }
  const std::size_t svs = data.support_vector_count();
  for (std::size_t i = 0; i < svs && i < 8; ++i) {
    evaluate_at<D>(data, m, physical(&data.support_vectors[i * D]));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static roam_fuzz::MemoryFile file;
  const std::string& path = file.write(data, size);
  roam_host::ModelData model;
  try {
    model = roam_host::read_model_file(path);
  } catch (const roam_host::InputError& e) {
    ROAM_FUZZ_CHECK(std::string_view(e.what()).rfind(path, 0) == 0,
                    std::string("an InputError that does not name the file: ") + e.what());
    return 0;
  }
  if (model.dimension == 2) {
    evaluate_model<2>(model);
  } else {
    ROAM_FUZZ_CHECK(model.dimension == 3, "dimension neither 2 nor 3");
    evaluate_model<3>(model);
  }
  return 0;
}
