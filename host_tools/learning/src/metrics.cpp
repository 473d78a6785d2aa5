#include "roam_learning/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace roam_host::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string("roam_host::metrics::") + function + ": " + what);
}

bool all_finite(const double* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p[i])) return false;
  }
  return true;
}

/// dim >= 1, whole rows, at least one point, every number finite.
void check_points(const Trajectory& t, const char* function, const char* name) {
  if (t.dim <= 0) bad(function, std::string(name) + ": dimension must be >= 1");
  if (t.x.size() % static_cast<std::size_t>(t.dim) != 0) {
    bad(function, std::string(name) + ": " + std::to_string(t.x.size()) +
                      " numbers do not make whole points of dimension " + std::to_string(t.dim));
  }
  if (t.x.empty()) bad(function, std::string(name) + ": no points");
  if (!all_finite(t.x.data(), t.x.size())) bad(function, std::string(name) + ": not finite");
}

void check_same_dim(const Trajectory& a, const Trajectory& b, const char* function) {
  if (a.dim != b.dim) {
    bad(function, "dimensions differ (" + std::to_string(a.dim) + " vs " +
                      std::to_string(b.dim) + ")");
  }
}

/// positions and velocities of the same demo: same dimension and the same number of rows.
void check_pairs(const Trajectory& positions, const Trajectory& velocities, const char* function) {
  check_points(positions, function, "positions");
  check_points(velocities, function, "velocities");
  check_same_dim(positions, velocities, function);
  if (positions.size() != velocities.size()) {
    bad(function, "positions and velocities differ in length (" +
                      std::to_string(positions.size()) + " vs " +
                      std::to_string(velocities.size()) + " points)");
  }
}

/// f(x) into v (pre-filled with NaN); true when every component came back finite.
bool evaluate(const VectorField& field, const double* x, double* v, std::size_t d) {
  std::fill(v, v + d, kNaN);
  field(x, v);
  return all_finite(v, d);
}

[[noreturn]] void field_not_finite(const char* function, std::size_t t) {
  throw std::domain_error(std::string("roam_host::metrics::") + function +
                          ": the field is not finite at point " + std::to_string(t));
}

double distance(const double* a, const double* b, std::size_t d) {
  double s = 0.0;
  for (std::size_t i = 0; i < d; ++i) {
    const double e = a[i] - b[i];
    s += e * e;
  }
  return std::sqrt(s);
}

double norm(const double* a, std::size_t d) {
  double s = 0.0;
  for (std::size_t i = 0; i < d; ++i) s += a[i] * a[i];
  return std::sqrt(s);
}

void check_rollout_parameters(double dt, int max_steps, double stop_speed, const char* function) {
  if (!(std::isfinite(dt) && dt > 0.0)) bad(function, "dt must be finite and > 0");
  if (max_steps < 0) bad(function, "max_steps must be >= 0");
  if (!(std::isfinite(stop_speed) && stop_speed >= 0.0)) {
    bad(function, "stop_speed must be finite and >= 0");
  }
}

/// The one integrator behind rollout, rollout_lockstep and the DTWD helpers (see the header for
/// the two stop rules). Parameters are already checked.
std::vector<Rollout> integrate(const VectorField& field, const Trajectory& starts, double dt,
                               int max_steps, double stop_speed, StopRule rule) {
  const std::size_t d = static_cast<std::size_t>(starts.dim);
  const std::size_t n = starts.size();
  std::vector<Rollout> out(n);
  for (Rollout& r : out) {
    r.path.dim = starts.dim;
    r.velocity.dim = starts.dim;
  }
  std::vector<double> state = starts.x;  // x_k of every trajectory, row-major
  std::vector<char> alive(n, 1);
  std::vector<char> passes(n, 0);
  std::vector<int> calm(n, 0);  // ds_opt: how many latest velocities are all below tol
  std::vector<double> v(d);

  for (long k = 0;; ++k) {
    bool any_alive = false;
    bool all_pass = true;
    for (std::size_t i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      const double* x = state.data() + i * d;
      Rollout& r = out[i];
      if (!evaluate(field, x, v.data(), d)) {
        r.end = RolloutEnd::non_finite;
        r.fault_state.assign(x, x + d);
        alive[i] = 0;
        continue;
      }
      r.path.x.insert(r.path.x.end(), x, x + d);
      r.velocity.x.insert(r.velocity.x.end(), v.begin(), v.end());
      bool pass = false;
      if (rule == StopRule::speed) {
        pass = norm(v.data(), d) < stop_speed;
      } else {
        const bool below = std::all_of(v.begin(), v.end(),
                                       [&](double c) { return std::fabs(c) < stop_speed; });
        calm[i] = below ? std::min(calm[i] + 1, 4) : 0;
        pass = calm[i] >= 4;  // v_{k-3..k} all below, hence also k >= 3
      }
      passes[i] = pass ? 1 : 0;
      any_alive = true;
      all_pass = all_pass && pass;
    }
    if (!any_alive) break;

    // Simulation.m: `if i > 3 && (converged || i > i_max - 2)` with i = k + 1.
    const bool limit = rule == StopRule::speed
                           ? k >= static_cast<long>(max_steps)
                           : (k >= 3 && k >= static_cast<long>(max_steps) - 2);
    if (all_pass || limit) {
      for (std::size_t i = 0; i < n; ++i) {
        if (alive[i]) out[i].end = passes[i] ? RolloutEnd::converged : RolloutEnd::step_limit;
      }
      break;
    }

    for (std::size_t i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      double* x = state.data() + i * d;
      const double* vk = out[i].velocity.x.data() + out[i].velocity.x.size() - d;
      for (std::size_t c = 0; c < d; ++c) x[c] += dt * vk[c];
      if (!all_finite(x, d)) {
        out[i].end = RolloutEnd::non_finite;
        out[i].fault_state.assign(x, x + d);
        alive[i] = 0;
      }
    }
  }
  return out;
}

Dtwd make_dtwd(Rollout r, const Trajectory& demo) {
  Dtwd result;
  result.value = r.end == RolloutEnd::non_finite ? kNaN : dtw_distance(r.path, demo);
  result.rollout = std::move(r);
  return result;
}

}  // namespace

// ---- velocity metrics ---------------------------------------------------------------------------

double velocity_rmse(const VectorField& field, const Trajectory& positions,
                     const Trajectory& velocities) {
  check_pairs(positions, velocities, "velocity_rmse");
  const std::size_t d = static_cast<std::size_t>(positions.dim);
  const std::size_t n = positions.size();
  std::vector<double> f(d);
  double total = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    if (!evaluate(field, positions.point(t), f.data(), d)) field_not_finite("velocity_rmse", t);
    const double* ref = velocities.point(t);
    double squares = 0.0;
    for (std::size_t i = 0; i < d; ++i) {
      const double e = f[i] - ref[i];
      squares += e * e;
    }
    total += std::sqrt(squares / static_cast<double>(d));
  }
  return total / static_cast<double>(n);
}

double edot(const VectorField& field, const Trajectory& positions, const Trajectory& velocities) {
  check_pairs(positions, velocities, "edot");
  const std::size_t d = static_cast<std::size_t>(positions.dim);
  const std::size_t n = positions.size();
  std::vector<double> f(d);
  double total = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    if (!evaluate(field, positions.point(t), f.data(), d)) field_not_finite("edot", t);
    const double* ref = velocities.point(t);
    double dot = 0.0;
    for (std::size_t i = 0; i < d; ++i) dot += f[i] * ref[i];
    // As edot_error.m: the quotient is NaN exactly when a norm is 0 (0/0); that term is 0.
    const double term = std::fabs(1.0 - dot / (norm(f.data(), d) * norm(ref, d)));
    total += std::isnan(term) ? 0.0 : term;
  }
  return total / static_cast<double>(n);
}

// ---- how far any field of the position can go ------------------------------------------------

DirectionBound nearest_direction_bound(const Trajectory& train_positions,
                                       const Trajectory& train_velocities,
                                       const Trajectory& test_positions,
                                       const Trajectory& test_velocities,
                                       const std::vector<int>& neighbours) {
  const char* fn = "nearest_direction_bound";
  check_pairs(train_positions, train_velocities, fn);
  check_pairs(test_positions, test_velocities, fn);
  check_same_dim(train_positions, test_positions, fn);
  if (neighbours.empty()) bad(fn, "no neighbour count to try");
  for (const int k : neighbours) {
    if (k < 1) bad(fn, "neighbour counts must be >= 1 (got " + std::to_string(k) + ")");
  }
  const auto d = static_cast<std::size_t>(train_positions.dim);
  // The moving training states and their unit directions.
  std::vector<std::size_t> moving;
  std::vector<double> unit;
  for (std::size_t t = 0; t < train_positions.size(); ++t) {
    const double* v = train_velocities.point(t);
    const double s = norm(v, d);
    if (!(s > 0)) continue;
    moving.push_back(t);
    for (std::size_t i = 0; i < d; ++i) unit.push_back(v[i] / s);
  }
  if (moving.empty()) bad(fn, "no training state moves");
  const std::size_t m = moving.size();
  std::vector<std::size_t> ks;
  for (const int k : neighbours) ks.push_back(std::min(m, static_cast<std::size_t>(k)));
  const std::size_t k_max = *std::max_element(ks.begin(), ks.end());
  std::vector<double> total(ks.size(), 0.0);
  std::vector<std::pair<double, std::size_t>> by_distance(m);
  std::vector<double> sum(d);
  const std::size_t n = test_positions.size();
  for (std::size_t t = 0; t < n; ++t) {
    const double* x = test_positions.point(t);
    for (std::size_t j = 0; j < m; ++j) {
      double sq = 0;
      const double* y = train_positions.point(moving[j]);
      for (std::size_t i = 0; i < d; ++i) sq += (x[i] - y[i]) * (x[i] - y[i]);
      by_distance[j] = {sq, j};  // ties broken by index: the same answer on every run
    }
    std::partial_sort(by_distance.begin(), by_distance.begin() + std::ptrdiff_t(k_max), by_distance.end());
    const double* ref = test_velocities.point(t);
    std::fill(sum.begin(), sum.end(), 0.0);
    std::size_t taken = 0;
    // The sum grows from k to the next larger k; only a smaller k than the last starts it again.
    for (std::size_t q = 0; q < ks.size(); ++q) {
      if (ks[q] < taken) {
        std::fill(sum.begin(), sum.end(), 0.0);
        taken = 0;
      }
      for (; taken < ks[q]; ++taken) {
        const double* u = unit.data() + by_distance[taken].second * d;
        for (std::size_t i = 0; i < d; ++i) sum[i] += u[i];
      }
      double dot = 0.0;
      for (std::size_t i = 0; i < d; ++i) dot += sum[i] * ref[i];
      // A test state at rest counts 0, as in edot; neighbours whose directions cancel exactly
      // predict nothing and count 1 (what a random direction scores), not edot's 0 for a zero
      // field value, which would reward the cancellation.
      const double sum_norm = norm(sum.data(), d), ref_norm = norm(ref, d);
      total[q] += !(ref_norm > 0) ? 0.0 : !(sum_norm > 0) ? 1.0 : std::fabs(1.0 - dot / (sum_norm * ref_norm));
    }
  }
  DirectionBound best{std::numeric_limits<double>::infinity(), 0};
  for (std::size_t q = 0; q < ks.size(); ++q) {
    const double e = total[q] / static_cast<double>(n);
    if (e < best.edot) best = {e, int(ks[q])};
  }
  return best;
}

// ---- rollouts -----------------------------------------------------------------------------------

const char* to_string(RolloutEnd end) {
  switch (end) {
    case RolloutEnd::converged:
      return "converged";
    case RolloutEnd::step_limit:
      return "step limit";
    case RolloutEnd::non_finite:
      return "non-finite field";
  }
  return "?";
}

Rollout rollout(const VectorField& field, const std::vector<double>& start, double dt,
                int max_steps, double stop_speed, StopRule rule) {
  const Trajectory starts{static_cast<int>(start.size()), start};
  check_points(starts, "rollout", "start");
  check_rollout_parameters(dt, max_steps, stop_speed, "rollout");
  return std::move(integrate(field, starts, dt, max_steps, stop_speed, rule).front());
}

std::vector<Rollout> rollout_lockstep(const VectorField& field, const Trajectory& starts,
                                      double dt, int max_steps, double stop_speed,
                                      StopRule rule) {
  check_points(starts, "rollout_lockstep", "starts");
  check_rollout_parameters(dt, max_steps, stop_speed, "rollout_lockstep");
  return integrate(field, starts, dt, max_steps, stop_speed, rule);
}

std::vector<std::string> rollout_header(int dim) {
  if (dim <= 0) bad("rollout_header", "dimension must be >= 1");
  std::vector<std::string> header{"t"};
  static const char* const kAxes[] = {"x", "y", "z"};
  const bool named = dim <= 3;
  for (int prefix = 0; prefix < 2; ++prefix) {
    for (int i = 0; i < dim; ++i) {
      const std::string axis = named ? kAxes[i] : "x" + std::to_string(i + 1);
      header.push_back(prefix == 0 ? axis : "v" + axis);
    }
  }
  return header;
}

NumberTable rollout_table(const Rollout& r, double dt) {
  const int dim = r.path.dim;
  if (dim <= 0) bad("rollout_table", "dimension must be >= 1");
  if (r.velocity.dim != dim || r.velocity.x.size() != r.path.x.size()) {
    bad("rollout_table", "path and velocity differ in shape");
  }
  const std::size_t d = static_cast<std::size_t>(dim);
  NumberTable table;
  table.columns = 1 + 2 * dim;
  table.values.reserve(r.path.size() * (1 + 2 * d));
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    table.values.push_back(static_cast<double>(k) * dt);
    table.values.insert(table.values.end(), r.path.point(k), r.path.point(k) + d);
    table.values.insert(table.values.end(), r.velocity.point(k), r.velocity.point(k) + d);
  }
  return table;
}

// ---- trajectory comparison ----------------------------------------------------------------------

double dtw_distance(const Trajectory& a, const Trajectory& b) {
  check_points(a, "dtw_distance", "a");
  check_points(b, "dtw_distance", "b");
  check_same_dim(a, b, "dtw_distance");
  // D is symmetric under swapping a and b (d(i,j) is, and so is the recurrence), so the shorter
  // sequence runs along the two cached rows.
  const Trajectory& rows = a.size() >= b.size() ? a : b;
  const Trajectory& cols = a.size() >= b.size() ? b : a;
  const std::size_t d = static_cast<std::size_t>(a.dim);
  const std::size_t n = rows.size();
  const std::size_t m = cols.size();
  std::vector<double> previous(m);
  std::vector<double> current(m);
  current[0] = distance(rows.point(0), cols.point(0), d);
  for (std::size_t j = 1; j < m; ++j) {
    current[j] = distance(rows.point(0), cols.point(j), d) + current[j - 1];
  }
  for (std::size_t i = 1; i < n; ++i) {
    std::swap(previous, current);
    const double* p = rows.point(i);
    current[0] = distance(p, cols.point(0), d) + previous[0];
    for (std::size_t j = 1; j < m; ++j) {
      const double best = std::min({previous[j], current[j - 1], previous[j - 1]});
      current[j] = distance(p, cols.point(j), d) + best;
    }
  }
  return current[m - 1];
}

double chamfer_distance(const Trajectory& a, const Trajectory& b) {
  check_points(a, "chamfer_distance", "a");
  check_points(b, "chamfer_distance", "b");
  check_same_dim(a, b, "chamfer_distance");
  const std::size_t d = static_cast<std::size_t>(a.dim);
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<double> nearest_to_b(m, std::numeric_limits<double>::infinity());
  double sum_a = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < m; ++j) {
      const double e = distance(a.point(i), b.point(j), d);
      nearest = std::min(nearest, e);
      nearest_to_b[j] = std::min(nearest_to_b[j], e);
    }
    sum_a += nearest;
  }
  double sum_b = 0.0;
  for (double e : nearest_to_b) sum_b += e;
  return (sum_a + sum_b) / static_cast<double>(n + m);
}

double mean_distance_to_polyline(const Trajectory& a, const Trajectory& b) {
  check_points(a, "mean_distance_to_polyline", "a");
  check_points(b, "mean_distance_to_polyline", "b");
  check_same_dim(a, b, "mean_distance_to_polyline");
  const std::size_t d = static_cast<std::size_t>(a.dim);
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double nearest = distance(a.point(i), b.point(0), d);
    for (std::size_t j = 1; j < b.size(); ++j) {
      const double* p = b.point(j - 1);
      const double* q = b.point(j);
      double len_sq = 0.0, along = 0.0;
      for (std::size_t c = 0; c < d; ++c) {
        len_sq += (q[c] - p[c]) * (q[c] - p[c]);
        along += (a.point(i)[c] - p[c]) * (q[c] - p[c]);
      }
      const double f = len_sq > 0.0 ? std::clamp(along / len_sq, 0.0, 1.0) : 0.0;
      double e = 0.0;
      for (std::size_t c = 0; c < d; ++c) {
        const double y = p[c] + f * (q[c] - p[c]) - a.point(i)[c];
        e += y * y;
      }
      nearest = std::min(nearest, std::sqrt(e));
    }
    sum += nearest;
  }
  return sum / static_cast<double>(a.size());
}

double winding_angle(const Trajectory& trajectory, const std::vector<double>& center) {
  check_points(trajectory, "winding_angle", "trajectory");
  if (trajectory.dim != 2 || center.size() != 2) bad("winding_angle", "needs 2D points and a 2D center");
  double total = 0.0;
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    const double ax = trajectory.point(k - 1)[0] - center[0], ay = trajectory.point(k - 1)[1] - center[1];
    const double bx = trajectory.point(k)[0] - center[0], by = trajectory.point(k)[1] - center[1];
    total += std::atan2(ax * by - ay * bx, ax * bx + ay * by);  // atan2(0, 0) = 0
  }
  return total;
}

Reach reached(const Trajectory& trajectory, const std::vector<double>& attractor, double radius) {
  check_points(trajectory, "reached", "trajectory");
  if (attractor.size() != static_cast<std::size_t>(trajectory.dim)) {
    bad("reached", "attractor has " + std::to_string(attractor.size()) +
                       " components, the trajectory " + std::to_string(trajectory.dim));
  }
  if (!all_finite(attractor.data(), attractor.size())) bad("reached", "attractor: not finite");
  if (std::isnan(radius) || radius < 0.0) bad("reached", "radius must be >= 0");
  const std::size_t d = attractor.size();
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    if (distance(trajectory.point(k), attractor.data(), d) <= radius) return Reach{true, k};
  }
  return Reach{};
}

// ---- the ds-opt DTWD protocol -------------------------------------------------------------------

Dtwd dtwd_from_demo(const VectorField& field, const Trajectory& demo_positions,
                    std::size_t start_index, double dt, int steps, double stop_speed,
                    StopRule rule) {
  check_points(demo_positions, "dtwd_from_demo", "demo");
  if (start_index >= demo_positions.size()) {
    bad("dtwd_from_demo", "start index " + std::to_string(start_index) + " is past the demo (" +
                              std::to_string(demo_positions.size()) + " points)");
  }
  check_rollout_parameters(dt, steps, stop_speed, "dtwd_from_demo");
  const double* s = demo_positions.point(start_index);
  const Trajectory start{demo_positions.dim, std::vector<double>(s, s + demo_positions.dim)};
  return make_dtwd(std::move(integrate(field, start, dt, steps, stop_speed, rule).front()),
                   demo_positions);
}

std::vector<Dtwd> dtwd_split(const VectorField& field, const std::vector<Trajectory>& demos,
                             std::size_t start_index, double dt, int steps, double stop_speed,
                             StopRule rule) {
  if (demos.empty()) bad("dtwd_split", "no demos");
  check_rollout_parameters(dt, steps, stop_speed, "dtwd_split");
  Trajectory starts{demos.front().dim, {}};
  for (std::size_t i = 0; i < demos.size(); ++i) {
    check_points(demos[i], "dtwd_split", "demo");
    check_same_dim(demos.front(), demos[i], "dtwd_split");
    if (start_index >= demos[i].size()) {
      bad("dtwd_split", "start index " + std::to_string(start_index) + " is past demo " +
                            std::to_string(i) + " (" + std::to_string(demos[i].size()) +
                            " points)");
    }
    const double* s = demos[i].point(start_index);
    starts.x.insert(starts.x.end(), s, s + starts.dim);
  }
  std::vector<Rollout> rollouts = integrate(field, starts, dt, steps, stop_speed, rule);
  std::vector<Dtwd> out;
  out.reserve(demos.size());
  for (std::size_t i = 0; i < demos.size(); ++i) {
    out.push_back(make_dtwd(std::move(rollouts[i]), demos[i]));
  }
  return out;
}

}  // namespace roam_host::metrics
