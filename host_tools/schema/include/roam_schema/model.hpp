// roam_schema/model.hpp — a learned model as the host holds it: the tables of
// roam::LearnedModel in vectors, plus how it was trained. Model files are JSON
// (`read_model_file` / `write_model_file`); `view<D>()` gives the core evaluator's view.
#ifndef ROAM_SCHEMA_MODEL_HPP_INCLUDED
#define ROAM_SCHEMA_MODEL_HPP_INCLUDED

#include <roam/learned_model.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace roam_host {

/// How a model was made; stored in the model file for provenance.
struct TrainingInfo {
  std::string source;              // demonstration file
  std::uint64_t data_hash = 0;     // DemonstrationSet::hash()
  std::vector<int> demos;          // 1-based; empty = all
  int subsample = 1;
  std::string clusters_option = "auto";  // "auto" or the fixed K
  std::uint64_t seed = 0;
  int samples = 0;
  double clipped_fraction = 0.0;   // training samples whose deviation exceeded the clip
  /// [demos][D]: what was added to each training demonstration's positions so that all end at
  /// the mean end point (DemonstrationSet::end_shift); empty when they ended at one point. In
  /// the file as `end_shift` (an array of D-vectors), written only when not empty.
  std::vector<double> end_shift;
  double training_time_s = 0.0;   // measured by the learner; not stored in model files
  double sequence_gap = 0.0;      // the progress split the learner kept (LearnOptions); not stored
};

struct ModelData {
  int dimension = 2;
  int cluster_count = 0;
  std::vector<double> position_mean, position_scale, attractor;  // [D]
  std::vector<double> centers;                                   // [K][D]
  std::vector<std::int32_t> parent;                              // [K]
  std::vector<double> local_attractor;                           // [K][D]
  double region_radius = 1, shell_width = 1, gamma_power = 1, max_deviation = 0;
  double min_speed = 0, max_speed = 0, fade_radius = 0;
  std::vector<std::uint32_t> sv_begin;                           // [K·D + 1]
  std::vector<double> support_vectors;                           // [total][D]
  std::vector<double> sv_coefficients;                           // [total]
  std::vector<double> svr_bias, svr_gamma;                       // [K·D]
  TrainingInfo training;

  /// The core's view of these tables (valid while this object lives and is not changed).
  template <int D>
  roam::LearnedModel<double, D> view() const {
    roam::LearnedModel<double, D> m;
    m.cluster_count = cluster_count;
    m.position_mean = position_mean.data();
    m.position_scale = position_scale.data();
    m.attractor = attractor.data();
    m.centers = centers.data();
    m.parent = parent.data();
    m.local_attractor = local_attractor.data();
    m.region_radius = region_radius;
    m.shell_width = shell_width;
    m.gamma_power = gamma_power;
    m.max_deviation = max_deviation;
    m.min_speed = min_speed;
    m.max_speed = max_speed;
    m.fade_radius = fade_radius;
    m.sv_begin = sv_begin.data();
    m.support_vectors = support_vectors.data();
    m.sv_coefficients = sv_coefficients.data();
    m.svr_bias = svr_bias.data();
    m.svr_gamma = svr_gamma.data();
    return m;
  }

  /// The attractor in physical coordinates.
  std::vector<double> physical_attractor() const;
  std::size_t support_vector_count() const { return sv_coefficients.size(); }
};

/// Reads and validates a model file; InputError naming the JSON path on any problem.
ModelData read_model_file(const std::string& path);
/// Writes the model as JSON (atomically: nothing half-written on failure).
void write_model_file(const ModelData& model, const std::string& path);

}  // namespace roam_host

#endif  // ROAM_SCHEMA_MODEL_HPP_INCLUDED
