// roam_learning/learner.hpp — learning a K-Means cluster model from demonstrations (the paper's
// "K-Means Clustering for Avoidance Regions", with the fixes of docs/algorithm notes: a tree
// hierarchy from the demonstrations' transitions, standard-deviation normalization, seeded and
// reproducible clustering).
#ifndef ROAM_LEARNING_LEARNER_HPP_INCLUDED
#define ROAM_LEARNING_LEARNER_HPP_INCLUDED

#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/model.hpp"

#include <vector>

namespace roam_host {

// Defaults chosen on the LASA benchmark (docs: README, "Motion learning").
struct LearnOptions {
  int clusters = 0;            // 0: automatic choice
  int min_clusters = 3;        // range searched by the automatic choice
  int max_clusters = 12;
  std::uint64_t seed = 1;
  bool isotropic_scale = true;  // one normalization scale for all axes (false: one per axis)
  int kmeans_attempts = 5;     // k-means++ restarts
  double weight_position = 1.0, weight_direction = 2.0, weight_sequence = 3.0;
  double max_deviation = 0.4 * 3.14159265358979323846;  // φ_max
  double auto_clip_tolerance = 0.05;  // automatic K: fraction of samples beyond φ_max allowed
  double gamma_power = 25.0;    // exponent of the cells' Γ (sharper: learned deviation kept longer)
  int max_training_points = 60;       // per cluster, deviation regressors, virtual ones included
  // Virtual deviation samples beside the motion, at ± this × the cluster's length scale (0: none;
  // docs/algorithm.md §6.6). Off in 3D, where they made the ds-opt sets worse.
  double lateral_offset_2d = 0.3, lateral_offset_3d = 0.0;
  int max_speed_training_points = 25;  // per cluster, speed regressor
  double svr_epsilon_rad = 0.15;      // deviation tube, rad
  double svr_epsilon_speed = 0.20;    // speed tube, relative to the median speed
  double svr_c = 3.0;                 // C of the deviation, and of the speed without cross-validation
  double svr_length_scale = 1.0;      // deviation RBF length scale, relative to the cluster's spread
  double svr_speed_length_scale = 1.0;  // the speed's, without cross-validation
  // (length scale, C) of each cluster's regressors, chosen from these grids by leave-one-
  // demonstration-out cross-validation on the training demonstrations (docs/algorithm.md §6.6).
  // A grid with fewer than two settings (one list empty) keeps the fixed values above. The
  // deviation's grids are empty: choosing them so made held-out demonstrations worse.
  bool cross_validate = true;
  std::vector<double> cv_length_scales{}, cv_c{};
  std::vector<double> cv_speed_length_scales{1.0, 2.0, 4.0};
  std::vector<double> cv_speed_c{3.0};
  double min_speed_fraction = 0.15;   // speed floor away from the attractor, × median speed
  // Partitions that follow the demonstrations' progress (learner.cpp, split_out_of_sequence):
  // a cluster is split when a demonstration revisits it after its sequence value moved on by
  // more than sequence_gap, when its visits span more progress than that, or (the root) when
  // more than root_outside_fraction of its samples head away from the attractor by more than
  // root_deviation_fraction·φ_max (counting only samples faster than root_min_speed_fraction
  // × the median speed: at rest the direction is noise); up to sequence_split_rounds times and
  // max_split_clusters clusters (which may exceed max_clusters, the automatic choice's k-means
  // range).
  double sequence_gap = 0.3;
  // A second model is learned with this finer gap (0: never) and kept when it has at most
  // finer_gap_max_cell_ratio times the cells and learning with it retraces held-out training
  // demonstrations more closely (learner.cpp, learn_selecting_gap): the spirals' inner turns
  // want it; most shapes get the same model either way.
  double finer_sequence_gap = 0.17;
  double finer_gap_max_cell_ratio = 2.0;
  double root_deviation_fraction = 0.75;
  double root_outside_fraction = 0.1;
  double root_min_speed_fraction = 0.15;
  int sequence_split_rounds = 8;
  int max_split_clusters = 48;
};

/// Learns a model; InputError when the demonstrations cannot make one (e.g. all at rest).
ModelData learn_model(const DemonstrationSet& demos, const LearnOptions& options);

}  // namespace roam_host

#endif  // ROAM_LEARNING_LEARNER_HPP_INCLUDED
