// roam/avoidance_weights.hpp — what all avoiders share: which obstacles are close enough to
// matter, their importance weights, and the velocity of moving obstacles felt at a position.
#ifndef ROAM_AVOIDANCE_WEIGHTS_HPP_INCLUDED
#define ROAM_AVOIDANCE_WEIGHTS_HPP_INCLUDED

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

}  // namespace detail
}  // namespace roam

#endif  // ROAM_AVOIDANCE_WEIGHTS_HPP_INCLUDED
