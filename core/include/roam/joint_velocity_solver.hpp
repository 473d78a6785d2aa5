// roam/joint_velocity_solver.hpp — task-space velocity → joint velocities for a chain of
// kinematic_chain.hpp, by damped least squares; plus iterative inverse kinematics and the
// clearance of the arm's links from a scene's obstacles.
//
//   roam::DlsConfig<float> cfg;                         // λ_max, w0, limit margin, horizon
//   roam::Vector<float, 3> qdot;
//   roam::DlsInfo<float> info = roam::joint_velocities(arm, q, v_task, cfg, &qdot);
//   if (info.ok()) command(qdot);                        // else qdot is zero, see info.status
//
// joint_velocities (docs/kinematics.md §3):
//  1. q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ v with the manipulability w = √det(J Jᵀ) (Yoshikawa) setting the
//     damping (Nakamura–Hanafusa): λ² = λ_max² (1 − (w/w0)²) below w0, 0 above. Away from
//     singularities this is the exact pseudo-inverse; at one, λ = λ_max bounds every joint
//     speed by ‖v‖ / (2 λ_max) per unit of Jacobian norm: finite, bounded, never a division by 0.
//  2. Joint-position limits: a joint at a limit (within limit_margin) whose solution would drive
//     it further out is frozen — its Jacobian column is removed and the system solved again
//     with the others, which take over the task velocity as far as they can (the active-set
//     "joint clamping" scheme; at most N passes). A joint beyond its limit may only move back.
//  3. Joint-velocity limits by one uniform scale s ≤ 1 of every q̇_k (s = min qdot_max_k/|q̇_k|),
//     so the task-space direction is kept and only the speed drops. With horizon_s > 0 the same
//     scale also keeps every joint inside its limits for that long (no overshoot in one cycle).
// Always finite; non-finite inputs give zeros and kFaultNonFiniteInput, a breakdown (overflow)
// zeros and kFaultNonFiniteResult. Float, double, and Q16.16 for arms within a few metres
// (det(J Jᵀ) ~ l^(2D) must stay in range; for Q16.16, w0 ≥ 0.01 keeps w/w0 resolved).
#ifndef ROAM_JOINT_VELOCITY_SOLVER_HPP_INCLUDED
#define ROAM_JOINT_VELOCITY_SOLVER_HPP_INCLUDED

#include "roam/kinematic_chain.hpp"
#include "roam/obstacle.hpp"
#include "roam/obstacle_set.hpp"
#include "roam/status.hpp"

namespace roam {

template <typename S>
struct DlsConfig {
  /// λ_max, m: the damping at manipulability 0; > 0.
  S damping_max = S(0.05);
  /// w0 (m^D for D task dimensions): below it the damping rises; > 0.
  S manipulability_threshold = S(0.01);
  /// A joint within this of a position limit counts as at it (rad or m), ≥ 0.
  S limit_margin = S(0);
  /// > 0: q̇ is also scaled so no joint crosses a limit within this time (s); 0: off.
  S horizon_s = S(0);
};

template <typename S>
struct DlsInfo {
  S manipulability = S(0);  ///< w of the Jacobian actually inverted (frozen joints removed)
  S damping = S(0);         ///< λ used
  S scale = S(1);           ///< uniform velocity scale applied (1: no limit was reached)
  std::uint32_t frozen = 0;  ///< bit k: joint k was at a position limit and held still
  std::uint32_t status = kStatusOk;
  bool ok() const { return (status & kFaultMask) == 0; }
};

namespace detail {

// Cholesky solve of the symmetric positive definite D×D system a y = b (D ≤ 3 here); false on
// a non-positive pivot (not positive definite in the scalar's precision).
template <typename S, int D>
inline bool spd_solve(const Matrix<S, D>& a, const Vector<S, D>& b, Vector<S, D>* y) {
  Matrix<S, D> l = Matrix<S, D>::Zero();
  for (int j = 0; j < D; ++j) {
    S s = a(j, j);
    for (int k = 0; k < j; ++k) s -= l(j, k) * l(j, k);
    if (!(s > S(0))) return false;
    l(j, j) = math::sqrt(s);
    for (int i = j + 1; i < D; ++i) {
      S t = a(i, j);
      for (int k = 0; k < j; ++k) t -= l(i, k) * l(j, k);
      l(i, j) = t / l(j, j);
    }
  }
  Vector<S, D> z;
  for (int i = 0; i < D; ++i) {
    S t = b[i];
    for (int k = 0; k < i; ++k) t -= l(i, k) * z[k];
    z[i] = t / l(i, i);
  }
  for (int i = D - 1; i >= 0; --i) {
    S t = z[i];
    for (int k = i + 1; k < D; ++k) t -= l(k, i) * (*y)[k];
    (*y)[i] = t / l(i, i);
  }
  return true;
}

template <typename S, int D>
inline S determinant(const Matrix<S, D>& a) {
  if constexpr (D == 1) {
    return a(0, 0);
  } else if constexpr (D == 2) {
    return a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  } else {
    static_assert(D == 3, "task dimension 1, 2 or 3");
    return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
           a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  }
}

// One damped least-squares solve with the columns of `frozen` joints removed.
template <typename S, int D, int N>
inline bool dls_solve(const Eigen::Matrix<S, D, N>& jac, const Vector<S, D>& v, std::uint32_t frozen,
                      const DlsConfig<S>& cfg, Vector<S, N>* qdot, DlsInfo<S>* info) {
  Eigen::Matrix<S, D, N> j = jac;
  for (int k = 0; k < N; ++k) {
    if ((frozen >> k) & 1u) j.col(k).setZero();
  }
  const Matrix<S, D> a = j * j.transpose();
  const S det = determinant(a);
  const S w = det > S(0) ? math::sqrt(det) : S(0);
  S lambda2 = S(0);
  if (w < cfg.manipulability_threshold) {
    const S r = w / cfg.manipulability_threshold;
    lambda2 = cfg.damping_max * cfg.damping_max * (S(1) - r * r);
  }
  info->manipulability = w;
  info->damping = lambda2 > S(0) ? math::sqrt(lambda2) : S(0);
  Matrix<S, D> damped = a;
  for (int i = 0; i < D; ++i) damped(i, i) += lambda2;
  Vector<S, D> y;
  if (!spd_solve(damped, v, &y)) {
    // Only rounding can get here (λ > 0 wherever w is small): damp fully and try once more.
    for (int i = 0; i < D; ++i) damped(i, i) = a(i, i) + cfg.damping_max * cfg.damping_max;
    info->damping = cfg.damping_max;
    if (!spd_solve(damped, v, &y)) return false;
  }
  *qdot = j.transpose() * y;
  return true;
}

template <typename S, int N>
inline bool config_valid(const JointLimits<S, N>& lim, const DlsConfig<S>& cfg) {
  if (!(cfg.damping_max > S(0)) || !(cfg.manipulability_threshold > S(0)) || !(cfg.limit_margin >= S(0)) ||
      !(cfg.horizon_s >= S(0))) {
    return false;
  }
  for (int k = 0; k < N; ++k) {
    if (!(lim.q_min[k] < lim.q_max[k]) || !(lim.qdot_max[k] > S(0))) return false;
  }
  return true;
}

template <typename S, int D>
inline bool all_finite(const Vector<S, D>& v) {
  for (int i = 0; i < D; ++i) {
    if (!math::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace detail

/// Joint velocities realising the task velocity `v` at joint coordinates `q` (header comment),
/// given the frames at q (chain_frames(chain, q): arm_step shares them with the tool point and
/// the link check). A configuration that is not valid (λ_max, w0 ≤ 0, limits empty) is a
/// kFaultNonFiniteInput.
// Out of line: arm_step and the q-overload below call it (one copy of the DLS on a
// microcontroller).
template <typename Chain>
ROAM_DETAIL_OUT_OF_LINE DlsInfo<typename Chain::Scalar> joint_velocities(
    const Chain& chain, const Vector<typename Chain::Scalar, Chain::kJoints>& q, const ChainFrames<Chain>& frames,
    const Vector<typename Chain::Scalar, Chain::kTaskDim>& v, const DlsConfig<typename Chain::Scalar>& cfg,
    Vector<typename Chain::Scalar, Chain::kJoints>* qdot) {
  using S = typename Chain::Scalar;
  constexpr int N = Chain::kJoints;
  DlsInfo<S> info;
  qdot->setZero();
  if (!detail::all_finite(q) || !detail::all_finite(v) || !detail::config_valid(chain.limits, cfg)) {
    info.status = kFaultNonFiniteInput;
    return info;
  }
  const Eigen::Matrix<S, Chain::kTaskDim, N> jac = position_jacobian(chain, frames);
  const JointLimits<S, N>& lim = chain.limits;
  std::uint32_t frozen = 0;
  Vector<S, N> sol = Vector<S, N>::Zero();
  for (int pass = 0; pass <= N; ++pass) {
    if (!detail::dls_solve(jac, v, frozen, cfg, &sol, &info)) {
      info.status = kFaultNonFiniteResult;
      return info;
    }
    std::uint32_t more = 0;
    for (int k = 0; k < N; ++k) {
      if ((frozen >> k) & 1u) continue;
      const bool at_max = !(q[k] < lim.q_max[k] - cfg.limit_margin) && sol[k] > S(0);
      const bool at_min = !(q[k] > lim.q_min[k] + cfg.limit_margin) && sol[k] < S(0);
      if (at_max || at_min) more |= 1u << k;
    }
    if (more == 0) break;
    frozen |= more;
  }
  for (int k = 0; k < N; ++k) {
    if ((frozen >> k) & 1u) sol[k] = S(0);
  }
  // One uniform scale: the velocity limits, and (horizon) the room left to each limit.
  S scale = S(1);
  for (int k = 0; k < N; ++k) {
    const S mag = math::abs(sol[k]);
    if (mag > lim.qdot_max[k]) scale = math::min(scale, lim.qdot_max[k] / mag);
    if (cfg.horizon_s > S(0) && mag > S(0)) {
      const S room = sol[k] > S(0) ? lim.q_max[k] - q[k] : q[k] - lim.q_min[k];
      const S reach = mag * cfg.horizon_s;
      if (reach > room) scale = math::min(scale, room > S(0) ? room / reach : S(0));
    }
  }
  sol *= scale;
  if (!detail::all_finite(sol)) {
    info.status = kFaultNonFiniteResult;
    return info;
  }
  info.scale = scale;
  info.frozen = frozen;
  *qdot = sol;
  return info;
}

/// Joint velocities realising the task velocity `v` at joint coordinates `q` (header comment).
template <typename Chain>
inline DlsInfo<typename Chain::Scalar> joint_velocities(
    const Chain& chain, const Vector<typename Chain::Scalar, Chain::kJoints>& q,
    const Vector<typename Chain::Scalar, Chain::kTaskDim>& v, const DlsConfig<typename Chain::Scalar>& cfg,
    Vector<typename Chain::Scalar, Chain::kJoints>* qdot) {
  return joint_velocities(chain, q, chain_frames(chain, q), v, cfg, qdot);
}

/// Inverse kinematics by damped least-squares steps from `q_init` (each step at most
/// `max_step` in joint coordinates, every iterate clamped into the limits). Returns the final
/// tool position error (m); `*q` is the last iterate. For simulators and planning, not the
/// control loop.
template <typename Chain>
inline typename Chain::Scalar inverse_kinematics(
    const Chain& chain, const Vector<typename Chain::Scalar, Chain::kTaskDim>& x_target,
    const Vector<typename Chain::Scalar, Chain::kJoints>& q_init, const DlsConfig<typename Chain::Scalar>& cfg,
    int iterations, Vector<typename Chain::Scalar, Chain::kJoints>* q,
    typename Chain::Scalar max_step = typename Chain::Scalar(0.2)) {
  using S = typename Chain::Scalar;
  constexpr int N = Chain::kJoints;
  const JointLimits<S, N>& lim = chain.limits;
  *q = q_init;
  for (int k = 0; k < N; ++k) (*q)[k] = math::clamp((*q)[k], lim.q_min[k], lim.q_max[k]);
  S err = math::norm(x_target - tool_position(chain, *q));
  for (int it = 0; it < iterations && math::isfinite(err); ++it) {
    const Vector<S, Chain::kTaskDim> e = x_target - tool_position(chain, *q);
    Vector<S, N> dq;
    DlsInfo<S> info;
    if (!detail::all_finite(e) ||
        !detail::dls_solve(position_jacobian(chain, *q), e, 0u, cfg, &dq, &info)) {
      break;
    }
    S big = S(0);
    for (int k = 0; k < N; ++k) big = math::max(big, math::abs(dq[k]));
    if (big > max_step) dq *= max_step / big;
    for (int k = 0; k < N; ++k) (*q)[k] = math::clamp((*q)[k] + dq[k], lim.q_min[k], lim.q_max[k]);
    err = math::norm(x_target - tool_position(chain, *q));
  }
  return err;
}

/// Samples per link for link_clearance (the ends included).
constexpr int kLinkSamples = 9;

namespace detail {

// 1/(kLinkSamples − 1), a power of two, so that a step along a link is a multiplication exactly
// equal to the division (no division in fixed point).
static_assert(((kLinkSamples - 1) & (kLinkSamples - 2)) == 0, "kLinkSamples − 1 must be a power of two");
template <typename S>
constexpr S kLinkSpacing = S(1.0 / (kLinkSamples - 1));

// Radius of the ball about the obstacle's center that holds all of it, margin included.
template <typename S, int D>
inline S bounding_radius(const Obstacle<S, D>& o) {
  return (o.shape == Shape::box ? math::norm(o.semi_axes) : o.semi_axes.maxCoeff()) + o.margin;
}

// Distance from c to the segment a → b (projection along the unit direction: no squared
// lengths, which Q16.16 could not hold for long segments).
template <typename S, int D>
inline S segment_distance(const Vector<S, D>& a, const Vector<S, D>& b, const Vector<S, D>& c) {
  const Vector<S, D> ab = b - a;
  const S len = math::norm(ab);
  Vector<S, D> nearest = a;
  if (len > S(0)) {
    const S along = math::clamp((c - a).dot(ab) / len, S(0), len);
    nearest += ab * (along / len);
  }
  return math::norm(Vector<S, D>(nearest - c));
}

// A lower bound of every sample's clearance of link a → b from `obs`: a point at distance
// d ≥ R (the bounding radius) from the center is outside the obstacle with Γ − 1 ≥ d − R
// (ellipse: Γ − 1 = d − ρ along the ray, ρ ≤ R; box: the distance to the core is at least
// d − ‖a‖). Less 1/1024 of the distances for rounding; the scalar's lowest value (no bound)
// when the link comes within R.
template <typename S, int D>
inline S link_bound(const Vector<S, D>& a, const Vector<S, D>& b, const Obstacle<S, D>& obs, S radius,
                    S half_spacing) {
  const S d = segment_distance(a, b, obs.center);
  const S r = bounding_radius(obs);
  if (!(d >= r)) return std::numeric_limits<S>::lowest();
  // × 2^−10 is exact: the same to the bit as ÷ 1024, without a division in fixed point.
  constexpr S kRoundingShare = S(1.0 / 1024);
  static_assert(kRoundingShare > S(0), "the scalar must resolve 2^-10");
  return (d - r) - radius - half_spacing - (d + r) * kRoundingShare;
}

// The least clearance over the kLinkSamples samples of link a → b from `obs`.
template <typename S, int D>
inline S link_samples(const Vector<S, D>& a, const Vector<S, D>& b, const Obstacle<S, D>& obs, S radius,
                      S half_spacing) {
  const Vector<S, D> step = (b - a) * kLinkSpacing<S>;  // exact: ÷ (kLinkSamples − 1) to the bit
  S least = std::numeric_limits<S>::max();
  for (int s = 0; s < kLinkSamples; ++s) {
    const S c = gamma_at(obs, Vector<S, D>(a + S(s) * step)) - S(1) - radius - half_spacing;
    if (!math::isfinite(c)) return c;
    least = math::min(least, c);
  }
  return least;
}

// link_clearance; with sign_only, link_clearance_or_bound: a pair whose bound is ≥ 0 is not
// sampled (it cannot take the least below 0), its bound stands in for its clearance. Out of
// line: arm_step checks the links twice (now and ahead).
template <typename Chain>
ROAM_DETAIL_OUT_OF_LINE typename Chain::Scalar least_link_clearance(
    const Chain& chain, const ChainFrames<Chain>& frames, ObstacleView<typename Chain::Scalar, Chain::kTaskDim> obstacles,
    bool sign_only) {
  using S = typename Chain::Scalar;
  constexpr int D = Chain::kTaskDim;
  const Vector<S, D>* origins = frames.origins;
  constexpr int n = Chain::kOrigins;
  S half_spacing[Chain::kOrigins];  // of link k's samples (as link_samples steps: same rounding)
  for (int k = 0; k + 1 < n; ++k) {
    half_spacing[k] = math::norm(Vector<S, D>((origins[k + 1] - origins[k]) * detail::kLinkSpacing<S>)) * S(0.5);
  }
  // The pair with the lowest bound first (NaN bounds count as lowest: they must be sampled).
  // The first kCachedPairs bounds are kept for the second pass (a bound is a segment distance
  // and a bounding radius, two or three norms and a division: without an FPU, hundreds of
  // instructions); pairs beyond that are bounded again.
  constexpr int kCachedPairs = 4 * (Chain::kOrigins - 1);
  S bounds[kCachedPairs] = {};
  int first_k = -1, first_i = -1;
  S first_bound = std::numeric_limits<S>::max();
  bool all_clear = true;  // every bound ≥ 0 (none NaN)
  for (int k = 0, pair = 0; k + 1 < n; ++k) {
    for (int i = 0; i < obstacles.size(); ++i, ++pair) {
      if (obstacles[i].boundary) continue;
      const S b = detail::link_bound(origins[k], origins[k + 1], obstacles[i], link_radius(chain, k), half_spacing[k]);
      if (pair < kCachedPairs) bounds[pair] = b;
      if (!(b >= S(0))) all_clear = false;
      if (first_k < 0 || !(b >= first_bound)) {
        first_k = k;
        first_i = i;
        first_bound = b;
      }
    }
  }
  if (first_k < 0) return std::numeric_limits<S>::max();
  if (sign_only && all_clear) return first_bound;  // the least bound: ≤ the clearance, ≥ 0
  S least = detail::link_samples(origins[first_k], origins[first_k + 1], obstacles[first_i], link_radius(chain, first_k),
                                 half_spacing[first_k]);
  if (!math::isfinite(least)) return least;
  S skipped = std::numeric_limits<S>::max();  // sign_only: the least bound ≥ 0 of a pair not sampled
  for (int k = 0, pair = 0; k + 1 < n; ++k) {
    for (int i = 0; i < obstacles.size(); ++i, ++pair) {
      if (obstacles[i].boundary || (k == first_k && i == first_i)) continue;
      const S radius = link_radius(chain, k);
      const S bound = pair < kCachedPairs
                          ? bounds[pair]
                          : detail::link_bound(origins[k], origins[k + 1], obstacles[i], radius, half_spacing[k]);
      if (bound >= least) continue;
      if (sign_only && bound >= S(0)) {
        skipped = math::min(skipped, bound);
        continue;
      }
      const S c = detail::link_samples(origins[k], origins[k + 1], obstacles[i], radius, half_spacing[k]);
      if (!math::isfinite(c)) return c;
      least = math::min(least, c);
    }
  }
  return math::min(least, skipped);
}

}  // namespace detail

/// Clearance of the arm's links from the obstacles: the least (Γ − 1) − radius − h/2 over
/// kLinkSamples points along every link and every obstacle that is not a boundary (the tool's
/// avoidance keeps the arm inside hulls). Γ − 1 is the distance outside an obstacle (box: exact;
/// ellipse: along the ray to its centre, exact for a circle or sphere), and h/2 covers the
/// points between samples, so < 0 means a link may touch an obstacle.
/// +∞-like (the scalar's max) without obstacles; a non-finite input gives a non-finite value.
/// The same value as sampling every link against every obstacle, for less: a (link, obstacle)
/// pair is sampled only when a lower bound from the obstacle's bounding ball does not already
/// show it cannot hold the least clearance; the pair with the lowest bound goes first.
// From the frames at q (arm_step's, shared with the tool point and the Jacobian).
template <typename Chain>
inline typename Chain::Scalar link_clearance(const Chain& chain, const ChainFrames<Chain>& frames,
                                             ObstacleView<typename Chain::Scalar, Chain::kTaskDim> obstacles) {
  return detail::least_link_clearance(chain, frames, obstacles, false);
}

/// Whether no link may touch an obstacle: `link_clearance(chain, frames, obstacles) >= 0`, for
/// less — a pair whose bound is ≥ 0 is not sampled, so where every bound is (the links far from
/// every obstacle) no Γ is evaluated. The value: the clearance where it is < 0 (non-finite where
/// that is), else a lower bound of it that is ≥ 0 (the least of the sampled clearances and the
/// bounds of the pairs not sampled). arm_step's look-ahead check.
template <typename Chain>
inline typename Chain::Scalar link_clearance_or_bound(const Chain& chain, const ChainFrames<Chain>& frames,
                                                      ObstacleView<typename Chain::Scalar, Chain::kTaskDim> obstacles) {
  return detail::least_link_clearance(chain, frames, obstacles, true);
}

/// link_clearance at joint coordinates q.
template <typename Chain>
inline typename Chain::Scalar link_clearance(const Chain& chain, const Vector<typename Chain::Scalar, Chain::kJoints>& q,
                                             ObstacleView<typename Chain::Scalar, Chain::kTaskDim> obstacles) {
  return link_clearance(chain, chain_frames(chain, q), obstacles);
}

}  // namespace roam

#endif  // ROAM_JOINT_VELOCITY_SOLVER_HPP_INCLUDED
