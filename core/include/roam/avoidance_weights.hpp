// roam/avoidance_weights.hpp — what all avoiders share: which obstacles are close enough to
// matter, their importance weights, the velocity of moving obstacles felt at a position, the
// common start of an evaluation built on these, and the weighted directional sum that
// combines the per-obstacle directions.
//
// Formulas: docs/algorithm.md §3.2 and §4.1.
#ifndef ROAM_AVOIDANCE_WEIGHTS_HPP_INCLUDED
#define ROAM_AVOIDANCE_WEIGHTS_HPP_INCLUDED

#include "roam/directional_space.hpp"
#include "roam/obstacle_set.hpp"
#include "roam/status.hpp"

namespace roam {

/// Obstacles with Γ at or beyond this value are ignored (too far to matter): 1e6, or the
/// largest value of a scalar whose range ends below that (Q16.16, where S(1e6) would saturate
/// and count as an overflow at every construction of the parameters). This asks about the
/// range, not about fixed point: a fixed-point type with 11 fraction bits or fewer holds 1e6.
template <typename S>
constexpr S default_gamma_cutoff() {
  if constexpr (std::numeric_limits<S>::max_exponent10 < 6) {
    return std::numeric_limits<S>::max();
  } else {
    return S(1e6);
  }
}

namespace detail {

/// The per-obstacle state an evaluation works on; `Capacity` obstacles at most.
template <typename S, int D, int Capacity>
struct CloseObstacles {
  Surface<S, D> surface[Capacity];
  S weight[Capacity];
  int index[Capacity];  // into the obstacle view
  int count = 0;
  std::uint32_t status = kStatusOk;
};

/// Computes Γ, n, r of every obstacle, keeps those with Γ below the cut-off (Γ < 1, inside an
/// obstacle or outside a hull, is taken as 1) and their importance weights
/// w_k ∝ 1/(Γ_k − 1), normalized; one-hot (or shared equally) where Γ ≤ 1.
/// Returns false when some Γ is not finite.
template <typename S, int D, int Capacity>
inline bool collect_close(ObstacleView<S, D> obstacles, const Vector<S, D>& x, S gamma_cutoff,
                          CloseObstacles<S, D, Capacity>* out) {
  out->count = 0;
  int n = obstacles.size();
  if (n > Capacity) {
    out->status |= kInfoCapacityExceeded;
    n = Capacity;
  }
  int touching = 0;
  for (int i = 0; i < n; ++i) {
    Surface<S, D> s = surface_at(obstacles[i], x);
    if (!(s.gamma == s.gamma)) return false;  // NaN
    if (!(s.gamma < gamma_cutoff)) continue;   // far away (+inf included)
    if (!math::all_finite(s.normal) || !math::all_finite(s.reference_direction)) return false;
    if (s.gamma < S(1)) {
      out->status |= kInfoInsideObstacle;
      s.gamma = S(1);
    }
    if (s.gamma <= S(1)) ++touching;
    out->surface[out->count] = s;
    out->index[out->count] = i;
    ++out->count;
  }
  if (out->count == 1) {  // w/Σw = 1 exactly, in every scalar: no division
    out->weight[0] = S(1);
    return true;
  }
  S sum = S(0);
  for (int k = 0; k < out->count; ++k) {
    const S g = out->surface[k].gamma;
    S w;
    if (touching > 0) {
      w = g <= S(1) ? S(1) / S(touching) : S(0);
    } else {
      w = S(1) / (g - S(1));
    }
    out->weight[k] = w;
    sum += w;
  }
  if (touching == 0 && sum > S(0)) {
    for (int k = 0; k < out->count; ++k) out->weight[k] /= sum;
  }
  return true;
}

/// Velocity of the moving obstacles felt at the position: per obstacle the normal component
/// of its velocity when it moves toward the position (or, for a hull, either way), amplified
/// by 1.3 for safety and faded by exp(−(Γ − 1)), summed with the importance weights. This is
/// the reference implementation's `get_relative_obstacle_velocity` for linear velocities.
template <typename S, int D, int Capacity>
inline Vector<S, D> felt_obstacle_velocity(ObstacleView<S, D> obstacles,
                                           const CloseObstacles<S, D, Capacity>& close) {
  Vector<S, D> v = Vector<S, D>::Zero();
  for (int k = 0; k < close.count; ++k) {
    const Obstacle<S, D>& obs = obstacles[close.index[k]];
    if (obs.velocity.isZero(S(0))) continue;
    const Vector<S, D>& n = close.surface[k].normal;
    const S along = n.dot(obs.velocity);
    if (along < S(0) && !obs.boundary) continue;  // moving away from the position
    const S fade = math::exp(-(close.surface[k].gamma - S(1)));
    v += close.weight[k] * fade * S(1.3) * along * n;
  }
  return v;
}

// The avoiders' shared steps, and the per-obstacle step each passes to weighted_direction,
// are forced inline, so that each avoider is optimized as one function, as when these steps
// were written out in each (on a Cortex-M the instruction count, stack and code size of an
// evaluation depend on it).
#if defined(__GNUC__)
#define ROAM_DETAIL_FORCE_INLINE __attribute__((always_inline))
#else
#define ROAM_DETAIL_FORCE_INLINE
#endif

}  // namespace detail

/// A velocity as its speed (≥ 0; a negative one is not taken as given) and unit direction, for
/// a caller that has both — a learned sample does (LearnedSample::speed, direction): the
/// avoiders take them as they are instead of the norm and the unit vector of their product
/// (without an FPU, two divisions, a root and a reciprocal per velocity), and lose no digits of
/// a slow velocity's direction to the product's rounding.
template <typename S, int D>
struct SpeedAndDirection {
  S speed = S(0);
  Vector<S, D> direction = Vector<S, D>::Zero();
};

namespace detail {

/// The initial velocity f relative to the obstacle velocity felt at a position: that
/// velocity, and f − v_obs as its speed and unit direction.
template <typename S, int D>
struct RelativeVelocity {
  Vector<S, D> v_obs;
  S f_norm;
  Vector<S, D> f_hat;
};

/// Where every avoider starts, at x with initial velocity f: the close obstacles and f relative
/// to their felt velocity. Returns true when there is something to avoid (then *close and *rel
/// are filled in). Returns false when *result is already the answer: a fault for a non-finite
/// x, f or Γ; else f itself, with the status of the close obstacles, when no obstacle is close
/// or f is at rest relative to them. (Separate outputs, not one struct, so that the small ones
/// stay in registers on a microcontroller.) `f_known`, when given, is f as speed and direction:
/// taken as the relative speed and direction where no obstacle velocity is felt (and the speed
/// is not negative: then, as for moving obstacles, they are computed from f).
template <typename S, int D, int Capacity>
ROAM_DETAIL_FORCE_INLINE inline bool start_avoidance(
    const Vector<S, D>& x, const Vector<S, D>& f, ObstacleView<S, D> obstacles, S gamma_cutoff,
    CloseObstacles<S, D, Capacity>* close, RelativeVelocity<S, D>* rel, Result<S, D>* result,
    const SpeedAndDirection<S, D>* f_known = nullptr) {
  if (!math::all_finite(x) || !math::all_finite(f)) {
    *result = fault_result<S, D>(kFaultNonFiniteInput);
    return false;
  }
  result->velocity = f;
  result->status = kStatusOk;
  if (obstacles.size() == 0) return false;
  if (!collect_close(obstacles, x, gamma_cutoff, close)) {
    *result = fault_result<S, D>(kFaultNonFiniteInput);
    return false;
  }
  result->status = close->status;
  if (close->count == 0) return false;

  rel->v_obs = felt_obstacle_velocity(obstacles, *close);
  if (f_known != nullptr && f_known->speed >= S(0) && rel->v_obs.isZero(S(0))) {
    rel->f_norm = f_known->speed;
    if (!(rel->f_norm > S(0))) return false;  // at rest
    rel->f_hat = f_known->direction;
    return true;
  }
  const Vector<S, D> f_rel = f - rel->v_obs;
  rel->f_norm = math::safe_norm(f_rel);
  if (!(rel->f_norm > S(0))) return false;  // at rest relative to the obstacles
  rel->f_hat = math::unit(f_rel, rel->f_norm);
  return true;
}

/// The output direction: the per-obstacle directions `direction_of(k)` (called once for each
/// close obstacle, in order) averaged in directional space around f̂ with the importance
/// weights, exp_f̂(Σ w_k log_f̂(d_k)); a single close obstacle has weight 1, and its direction
/// is the result as it is.
template <typename S, int D, int Capacity, typename DirectionOf>
ROAM_DETAIL_FORCE_INLINE inline Vector<S, D> weighted_direction(
    const Vector<S, D>& f_hat, const CloseObstacles<S, D, Capacity>& close,
    DirectionOf&& direction_of) {
  // Only the first close.count entries are written and read; GCC's -Wmaybe-uninitialized
  // cannot see that through the weighted sum's loop.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  Vector<S, D> directions[Capacity];
  Vector<S, D> single = f_hat;
  for (int k = 0; k < close.count; ++k) {
    directions[k] = direction_of(k);
    if (k == 0) single = directions[0];
  }
  const Vector<S, D> out_hat =
      close.count == 1 ? single
                       : weighted_directional_sum(f_hat, directions, close.weight, close.count);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  return out_hat;
}

}  // namespace detail
}  // namespace roam

#endif  // ROAM_AVOIDANCE_WEIGHTS_HPP_INCLUDED
