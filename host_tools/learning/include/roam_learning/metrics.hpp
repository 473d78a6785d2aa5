// roam_learning/metrics.hpp — LASA-benchmark metrics for a learned vector field (pure, no I/O).
//
// The definitions follow the ds-opt evaluation that produced the published SEDS numbers
// (docs/algorithm.md §9; ds-opt `rmse_error.m`, `edot_error.m`,
// `SEDS_lib/Simulation.m`, `dtw.m` v2.1 by Q. Wang, `evaluate_SEDS.m`), so results computed here
// can sit next to that table. Any dimension d >= 1 works; LASA is 2D, our scenes are 2D or 3D.
//
// Conventions used throughout:
//  * Points are a `Trajectory`: `dim` and a row-major vector of n * dim numbers (row t = point t).
//  * The field is `VectorField`: it reads x[0..d) and writes v_out[0..d). v_out is filled with
//    NaN before every call, so a field that forgets to write a component is caught as non-finite.
//  * Bad input (dim <= 0, a ragged or empty point list, mismatched sizes, non-finite data or
//    parameters) throws std::invalid_argument. A non-finite field value is never folded into a
//    number: the velocity metrics throw std::domain_error naming the point, and a rollout ends
//    and says so in `Rollout::end`.
#ifndef ROAM_LEARNING_METRICS_HPP_INCLUDED
#define ROAM_LEARNING_METRICS_HPP_INCLUDED

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "roam_schema/csv_io.hpp"

namespace roam_host::metrics {

/// v_out = f(x); both point at `dim` doubles (the dimension comes from the data).
using VectorField = std::function<void(const double* x, double* v_out)>;

/// n points of `dim` numbers each, stored row-major in `x` (x.size() == n * dim).
struct Trajectory {
  int dim = 0;
  std::vector<double> x;

  std::size_t size() const {
    return dim > 0 ? x.size() / static_cast<std::size_t>(dim) : 0;
  }
  const double* point(std::size_t i) const { return x.data() + i * static_cast<std::size_t>(dim); }
};

// ---- velocity metrics at the demonstration states (no rollout) ------------------------------

/// ds-opt RMSE: mean_t sqrt( (1/d) Σ_i (f_i(x_t) - ẋ_{t,i})² ). Per-point RMS over the d
/// components, then the mean over points; NOT the Euclidean error norm, which is √d larger.
double velocity_rmse(const VectorField& field, const Trajectory& positions,
                     const Trajectory& velocities);

/// ds-opt ė: mean_t | 1 - f(x_t)·ẋ_t / (‖f(x_t)‖ ‖ẋ_t‖) |, in [0, 2]. A term whose quotient is
/// NaN (a zero field value or a zero demo velocity, 0/0) counts as 0, as `edot_error.m` does.
double edot(const VectorField& field, const Trajectory& positions, const Trajectory& velocities);

// ---- how far any field of the position can go -------------------------------------------------

/// The best ė (as `edot` defines it) that the field "mean unit direction of the k nearest
/// training states" reaches at the test states, over k in `neighbours`, k chosen on the test
/// states themselves. The mean unit direction is what minimizes the expected 1 − cos at a
/// point, so this estimates how well the test directions can be predicted from the position
/// alone: where demonstrations disagree at the same place (one passes a place twice in opposite
/// directions, or each starts with a hook of its own) no field of the position does much
/// better, and since k is picked with the test's hindsight the figure is optimistic. Training
/// states at rest (zero velocity) have no direction and are left out. Exact neighbours (brute
/// force, O(n_train · n_test)). Bad input (dimensions, lengths, non-finite numbers, an empty or
/// non-positive `neighbours`, no training state that moves) throws std::invalid_argument.
struct DirectionBound {
  double edot = 0;     ///< the least ė over the k tried
  int neighbours = 0;  ///< the k that reached it (clamped to the moving training states)
};
DirectionBound nearest_direction_bound(const Trajectory& train_positions,
                                       const Trajectory& train_velocities,
                                       const Trajectory& test_positions,
                                       const Trajectory& test_velocities,
                                       const std::vector<int>& neighbours = {1, 2, 3, 5, 10, 20,
                                                                             50, 100, 200, 400});

// ---- rollouts ---------------------------------------------------------------------------------

/// When a rollout counts as arrived. Both evaluate v_k = f(x_k) at each point x_k (k = 0 is the
/// start) and test it before taking the Euler step x_{k+1} = x_k + dt·v_k; the point that passes
/// the test is the LAST point of the trajectory (included, with its velocity; no step is taken
/// from it).
enum class StopRule {
  /// Stop at the first k with ‖v_k‖₂ < stop_speed. `max_steps` is the number of Euler steps
  /// allowed, so a trajectory has at most max_steps + 1 points.
  speed,
  /// SEDS_lib/Simulation.m exactly (what the published DTWD used): stop at the first k >= 3 at
  /// which every component of the last four velocities v_{k-3..k} is below stop_speed in absolute
  /// value (`all(abs(xd(:,end-3:end)) < tol)`), or at k = max_steps - 2 (`i > i_max - 2`). The
  /// extra Euler point MATLAB computes is dropped there (`x(:,end) = []`), so a trajectory has at
  /// most max(max_steps - 1, 4) points: 2999 for ds-opt's i_max = 3000.
  ds_opt,
};

enum class RolloutEnd {
  converged,   ///< the stop test passed at the last point
  step_limit,  ///< ran out of steps without passing the stop test
  non_finite,  ///< f(x_k) or x_k itself had a non-finite component; see Rollout::fault_state
};

const char* to_string(RolloutEnd end);

struct Rollout {
  Trajectory path;      ///< x_0 = start, x_1, ...: only states whose field value is finite
  Trajectory velocity;  ///< f(x_k) for every row of `path` (same number of rows)
  RolloutEnd end = RolloutEnd::step_limit;
  /// For RolloutEnd::non_finite: the state x_k that ended the rollout (itself finite, with a
  /// non-finite f(x_k); or the non-finite result of the last Euler step). It is not in `path`,
  /// so path and velocity stay finite; an empty path means the field failed at the start.
  std::vector<double> fault_state;
};

/// Forward Euler from `start` (its size is the dimension). dt > 0, max_steps >= 0,
/// stop_speed >= 0 (0 never stops early). ds-opt's DTWD used dt 0.01, 3000, 0.1, StopRule::ds_opt.
Rollout rollout(const VectorField& field, const std::vector<double>& start, double dt,
                int max_steps, double stop_speed, StopRule rule = StopRule::speed);

/// Several starts (one per row of `starts`) integrated in lock step, as Simulation.m does with a
/// d x N x0: the stop test must pass for ALL of them at the same k, so every trajectory gets the
/// same length and the early ones keep integrating near their attractor. A trajectory whose
/// field turns non-finite ends there (RolloutEnd::non_finite) and no longer holds the others.
/// Each result's `end` is converged when its own stop test passed at its last point.
std::vector<Rollout> rollout_lockstep(const VectorField& field, const Trajectory& starts,
                                      double dt, int max_steps, double stop_speed,
                                      StopRule rule = StopRule::speed);

/// The CSV header of `rollout_table`: t,x,y,vx,vy (2D), t,x,y,z,vx,vy,vz (3D); x1..xd, v1..vd
/// for other dimensions.
std::vector<std::string> rollout_header(int dim);
/// One row per point of the rollout: t = k·dt, x_k, v_k = f(x_k) (1 + 2·dim columns).
NumberTable rollout_table(const Rollout& r, double dt);

// ---- trajectory comparison --------------------------------------------------------------------

/// Classic DTW accumulated cost (dtw.m v2.1, no window): with d(i,j) = ‖a_i - b_j‖₂,
/// D(i,j) = d(i,j) + min(D(i-1,j), D(i,j-1), D(i-1,j-1)), D(0,0) = d(0,0); returns D(n-1,m-1),
/// not normalised (it grows with the lengths). O(n·m) time, O(min(n,m)) memory. Symmetric.
double dtw_distance(const Trajectory& a, const Trajectory& b);

/// Symmetric mean nearest-neighbour ("chamfer") distance of note §3.4, the NCDS/EF "DTWD":
/// [Σ_i min_j ‖a_i - b_j‖ + Σ_j min_i ‖a_i - b_j‖] / (n_a + n_b). Not DTW. O(n·m).
double chamfer_distance(const Trajectory& a, const Trajectory& b);

/// Mean over the points of `a` of the distance to the polyline through the points of `b`
/// (its segments, not only its vertices): how closely a rollout follows a demonstration.
double mean_distance_to_polyline(const Trajectory& a, const Trajectory& b);

/// The unwrapped angle (radians, counter-clockwise positive) that a 2D trajectory sweeps around
/// `center`: the sum of the signed angles between consecutive points as seen from it. A step
/// through `center` itself counts 0. std::invalid_argument unless dim == 2.
double winding_angle(const Trajectory& trajectory, const std::vector<double>& center);

struct Reach {
  bool reached = false;
  std::size_t first_index = 0;  ///< the first point with ‖x_k - attractor‖₂ <= radius
};
/// Whether any point lies within `radius` (inclusive) of `attractor` (size = dim).
Reach reached(const Trajectory& trajectory, const std::vector<double>& attractor, double radius);

// ---- the ds-opt DTWD protocol -----------------------------------------------------------------

struct Dtwd {
  /// DTW cost between the rollout and the WHOLE demo; NaN when rollout.end == non_finite (a
  /// partial rollout gives no comparable number).
  double value = 0.0;
  Rollout rollout;
};

/// Rollout from demo sample start_index (0-based; 19 is ds-opt's sample 20, `data_(1:2,20)` of
/// the subsampled demo), then DTW against the whole demo from sample 1 (`evaluate_SEDS.m` passes
/// the demo's full column range), not the demo from sample 20. Defaults are ds-opt's.
Dtwd dtwd_from_demo(const VectorField& field, const Trajectory& demo_positions,
                    std::size_t start_index = 19, double dt = 0.01, int steps = 3000,
                    double stop_speed = 0.1, StopRule rule = StopRule::ds_opt);

/// The same for a whole split (e.g. demos 1-4), with the rollouts in lock step as
/// `evaluate_SEDS.m` runs them (one Simulation call for all x0 of the split): this reproduces
/// ds-opt's trajectory lengths exactly. One result per demo, in order.
std::vector<Dtwd> dtwd_split(const VectorField& field, const std::vector<Trajectory>& demos,
                             std::size_t start_index = 19, double dt = 0.01, int steps = 3000,
                             double stop_speed = 0.1, StopRule rule = StopRule::ds_opt);

}  // namespace roam_host::metrics

#endif  // ROAM_LEARNING_METRICS_HPP_INCLUDED
