// bench_support.hpp — what the two benchmarks (roam lasa-bench: LASA handwriting, 2D; roam
// learn-bench: ds-opt robot demonstrations, 2D or 3D) share: the learned field as a metrics
// VectorField, the accuracy metrics of a split, convergence of rollouts, seeded random starts
// in the region of influence, and the atomic report CSV.
#ifndef ROAM_CLI_BENCH_SUPPORT_HPP_INCLUDED
#define ROAM_CLI_BENCH_SUPPORT_HPP_INCLUDED

#include <cstdint>
#include <string>
#include <vector>

#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/metrics.hpp"
#include "roam_schema/model.hpp"

namespace roam_cli {

/// The model's field (roam::evaluate_learned), any dimension the model has; `model` must
/// outlive the result.
roam_host::metrics::VectorField learned_field(const roam_host::ModelData& model);

/// The split's accuracy, in the data's units: velocity RMSE and ė at every demonstration state,
/// and the mean DTW distance of lock-step rollouts from sample 20 (metrics::dtwd_split, dt
/// 0.01 s, 3000 steps, ds-opt's stop rule with `stop_speed`).
struct SplitAccuracy {
  double rmse = 0, edot = 0, dtwd = 0;
};
SplitAccuracy split_accuracy(const roam_host::metrics::VectorField& field,
                             const roam_host::DemonstrationSet& split, double stop_speed);

/// How well the test split's directions can be predicted from the position at all
/// (metrics::nearest_direction_bound: the mean direction of the k nearest training states, the
/// best k for the test split): an optimistic estimate of the least ė a field of the position
/// reaches on it, beside which the learned model's ė can be read.
roam_host::metrics::DirectionBound direction_bound(const roam_host::DemonstrationSet& train,
                                                   const roam_host::DemonstrationSet& test);

/// Reached = within `radius` of the model's attractor within 3000 Euler steps of 0.01 s
/// (a step that fails to evaluate: not reached). `start` has the model's dimension.
bool converges(const roam_host::ModelData& model, const std::vector<double>& start, double radius);

/// `count` starts drawn uniformly (std::mt19937_64 seeded with seed·7919 + 17) from the union
/// of the regions of influence (balls of region_radius around the centers, in normalized
/// coordinates), in physical coordinates; fewer when 1000·count draws do not find that many.
std::vector<std::vector<double>> random_starts(const roam_host::ModelData& model,
                                               std::uint64_t seed, int count);

/// How many of `starts` converge (converges above).
int count_converged(const roam_host::ModelData& model,
                    const std::vector<std::vector<double>>& starts, double radius);

/// The first sample of each demonstration of `set`.
std::vector<std::vector<double>> demo_starts(const roam_host::DemonstrationSet& set);

/// A report: a header, then per row its name and numbers (%.10g); written atomically.
struct ReportRow {
  std::string name;
  std::vector<double> values;
};
void write_report_csv(const std::string& path, const std::string& header,
                      const std::vector<ReportRow>& rows);

}  // namespace roam_cli

#endif  // ROAM_CLI_BENCH_SUPPORT_HPP_INCLUDED
