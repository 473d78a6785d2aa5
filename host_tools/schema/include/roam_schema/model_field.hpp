// model_field.hpp — the field of a learned model, optionally with the obstacles of a scene, as
// `roam field`, `roam rollout` and `roam plot` evaluate it (header-only, host side).
//
// With a scene, the scene supplies extra obstacles and its `avoidance` parameters; its
// `dynamics` is ignored. The obstacles are avoided by ROAM (roam::evaluate on the learned
// model): the scene's method must be "rotation", or "none" to leave the obstacles out;
// "modulation" is refused (the learned evaluator has no modulation variant).
#ifndef ROAM_SCHEMA_MODEL_FIELD_HPP_INCLUDED
#define ROAM_SCHEMA_MODEL_FIELD_HPP_INCLUDED

#include <string>

#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_host {

/// Throws InputError (naming `scene_file`) unless `scene` can add its obstacles to a model of
/// `model_dimension`: the dimensions match and the method is "rotation" or "none".
inline void check_scene_for_model(const AnyScene& scene, int model_dimension,
                                  const std::string& scene_file) {
  const int d = dimension_of(scene);
  if (d != model_dimension) {
    throw InputError(scene_file + ": is a " + std::to_string(d) + "D scene but the model is " +
                     std::to_string(model_dimension) + "D");
  }
  const roam::Method method =
      std::visit([](const auto& s) { return s.method; }, scene);
  if (method == roam::Method::modulation) {
    throw InputError(scene_file +
                     ": avoidance.method \"modulation\" cannot be used with a learned model; its "
                     "obstacles are avoided by rotation (use --method rotation or none)");
  }
}

/// The learned field at physical positions, plus the scene's obstacles (if any and the method
/// is rotation). Holds pointers: `model` and `scene` must outlive it.
template <int D>
class ModelField {
 public:
  ModelField(const ModelData& model, const Scene<D>* scene)
      : model_(model.view<D>()),
        scene_(scene != nullptr && scene->method == roam::Method::rotation &&
                       scene->obstacles.size() > 0
                   ? scene
                   : nullptr) {}

  roam::Result<double, D> operator()(const roam::Vector<double, D>& x) const {
    if (scene_ != nullptr) {
      return roam::evaluate<kSceneCapacity>(model_, scene_->obstacles.view(), scene_->roam, x);
    }
    const roam::LearnedSample<double, D> s = roam::evaluate_learned(model_, x);
    roam::Result<double, D> r;
    r.velocity = s.velocity;  // zero on a fault
    r.status = s.status;
    return r;
  }

  /// The obstacles in use (none without a scene, or with method "none").
  const Scene<D>* obstacles() const { return scene_; }
  const roam::LearnedModel<double, D>& model() const { return model_; }

 private:
  roam::LearnedModel<double, D> model_;
  const Scene<D>* scene_;
};

}  // namespace roam_host

#endif  // ROAM_SCHEMA_MODEL_FIELD_HPP_INCLUDED
