// roam/rotational_avoider.hpp — ROAM: obstacle avoidance by a local rotation of the dynamics.
//
// Given the initial velocity f (what the robot would do without obstacles) and the convergence
// velocity c (what it must keep converging with; for linear dynamics c = f), every close
// obstacle rotates f toward a pseudo-tangent t that leads around it, by a weight that is 1 on
// the surface and fades with distance; the rotated directions of all obstacles are averaged in
// directional space around f, and the speed is kept (or reduced toward zero where the output
// would still point into an obstacle: "sticky surface"). The method is that of Huber's paper
// and of its reference implementation, with the fixes listed in docs/algorithm.md §10.1
// (argument order of the rotation weight, no snapping of small rotations, no renormalization
// undoing the safe speed); the formulas are §4 there.
//
// Per obstacle, at x (b0 = −n points into the obstacle; for a hull r is flipped too; if then
// r·b0 < 0, b0 is flipped):
//   θc = log_b0(ĉ), θr = log_b0(r)
//   w  = 1 if Γ ≤ 1; 1/Γ if |θc| ≥ R; else (1/Γ)^(1/min(q,1)^c_s) with
//        q = |θc − θr| / min(R − |θr|, π/2), and w = 0 for q = 0 (the saddle line).
//   t  = ĉ if |θc| ≥ R, else exp_b0(θr + s(θc − θr)) with |θr + s(θc − θr)| = R, s ≥ 1
//        (for R > π/2 through an intermediate node at radius π/2)
//   d  = f̂ rotated by (1 − w) toward itself and w along ĉ → b0 → t (the reference's rotation
//        tree; in 2D: θ_out = θc + (1 − w)Δ(ĉ → f̂) + w(θt − θc), which is the angle
//        δ = w(θt − θc − Δ(ĉ → f̂)) from f̂).
// Several obstacles: out̂ = exp_f̂(Σ w_k log_f̂(d_k)) with importance weights w_k ∝ 1/(Γ_k − 1)
// (in 2D f̂ turned by Σ w_k δ_k).
//
// Edge cases (all finite): at f = 0 (the attractor) the velocity is 0; a zero convergence
// velocity leaves f unrotated; Γ < 1 is treated as the surface; antiparallel directions take
// the deterministic perpendicular of `any_perpendicular`; a non-finite position or obstacle
// parameter, or a numerical breakdown, gives zero velocity and a fault bit.
#ifndef ROAM_ROTATIONAL_AVOIDER_HPP_INCLUDED
#define ROAM_ROTATIONAL_AVOIDER_HPP_INCLUDED

#include "roam/avoidance_weights.hpp"
#include "roam/directional_space.hpp"

namespace roam {

template <typename S>
struct RoamParams {
  /// R: how far (in directional space, rad) the convergence direction is pulled around an
  /// obstacle; π/2 gives tangents.
  S convergence_radius = math::half_pi<S>();
  /// c_s > 0: smoothness of the weight behind an obstacle (toward the saddle line).
  S smoothness = S(0.3);
  /// Slow down to zero where the output still points into an obstacle at its surface.
  bool sticky_surface = true;
  S gamma_cutoff = default_gamma_cutoff<S>();
};

namespace detail {

/// The rotation weight w of step 2 (see the header comment).
template <typename S>
inline S rotation_weight(S gamma, S conv_norm, S ref_norm, S conv_ref_distance,
                         const RoamParams<S>& p) {
  if (gamma <= S(1)) return S(1);
  // 1/Γ only where it is the answer: in the smoothing zone the weight needs ln Γ, not 1/Γ (a
  // division less per obstacle there, in fixed point ~60 instructions on a Cortex-M3).
  if (conv_norm >= p.convergence_radius) return S(1) / gamma;
  const S radius = math::min(p.convergence_radius - ref_norm, math::half_pi<S>());
  // A reference direction outside the convergence ball (possible only for a reference point
  // placed near the surface) leaves no room for the smoothing: use the plain distance weight.
  if (!(radius > S(0))) return S(1) / gamma;
  const S q = conv_ref_distance / radius;
  if (!(q > S(0))) return S(0);
  if (q >= S(1)) return S(1) / gamma;
  // (1/Γ)^(1/q^c_s) = exp(−ln Γ · q^(−c_s)): two exp/log instead of two pow.
  return math::exp(-math::log(gamma) * math::exp(-p.smoothness * math::log(q)));
}

/// Far intersection of the ray θr + s (θc − θr) with the sphere |θ| = radius; false when
/// there is none (θr outside the sphere) or θc = θr.
template <typename S, int D>
inline bool far_intersection(const Vector<S, D>& theta_r, const Vector<S, D>& theta_c, S radius,
                             Vector<S, D>* out) {
  Vector<S, D> d = theta_c - theta_r;
  if constexpr (is_fixed_point_v<S>) {
    // Fixed point: s·d does not depend on the length of d, but a = ‖d‖² drowns in the
    // resolution when θc is close to θr. Doubling d is exact there: bring its largest
    // coefficient into [1/4, 1/2).
    d = math::detail::doubled_up_to(d, S(0.25));
  }
  const S a = d.squaredNorm();
  if (!(a > S(0))) return false;
  const S b = S(2) * d.dot(theta_r);
  const S c = theta_r.squaredNorm() - radius * radius;
  const S disc = b * b - S(4) * a * c;
  if (disc < S(0)) return false;
  *out = theta_r + ((-b + math::sqrt(disc)) / (S(2) * a)) * d;
  return true;
}

/// Minimal rotation taking unit a to unit b, applied to y.
template <typename S, int D>
inline Vector<S, D> rotate_a_to_b(const Vector<S, D>& y, const VectorArg<S, D>& a,
                                  const VectorArg<S, D>& b) {
  return rotate_in_plane(y, a, plane_direction(a, b), angle_between(a, b));
}

// 2D fast path of the per-obstacle rotation, as the signed angle δ from f̂ to the rotated
// direction (d = f̂ turned by δ), given f_turn = ∠(ĉ → f̂) (0 for f = c). From b0 the
// reference's tree gives θ_out = θc + (1 − w) f_turn + w (θ_end − θc); from f̂, at θc + f_turn,
// that is δ = w (θ_end − θc − f_turn): two atan2 per obstacle, and f_turn one for all of them.
template <typename S>
inline S rotation_angle_2d(const Vector<S, 2>& c_hat, const Vector<S, 2>& b0, const Vector<S, 2>& r,
                           S gamma, const RoamParams<S>& p, S f_turn) {
  const S half_pi = math::half_pi<S>();
  const S th_c = signed_angle(b0, c_hat);
  const S th_r = signed_angle(b0, r);
  const S w = rotation_weight(gamma, math::abs(th_c), math::abs(th_r), math::abs(th_c - th_r), p);
  if (!(w > S(0))) return S(0);
  const S side = th_c >= th_r ? S(1) : S(-1);
  const S th_t = math::abs(th_c) >= p.convergence_radius ? th_c : side * p.convergence_radius;
  S path_end = th_t;  // angle reached from b0 along b0 → (intermediate) → t
  if (p.convergence_radius > half_pi) {
    const S th_i = side * half_pi;
    path_end = th_i + math::wrap_angle(th_t - th_i);
  }
  return math::wrap_angle(w * (path_end - th_c - f_turn));
}

template <typename S>
inline Vector<S, 2> rotated_direction_2d(const Vector<S, 2>& f_hat, const Vector<S, 2>& c_hat,
                                         const Vector<S, 2>& b0, const Vector<S, 2>& r, S gamma,
                                         const RoamParams<S>& p, bool f_is_c = false) {
  const S f_turn = f_is_c ? S(0) : signed_angle(c_hat, f_hat);
  const S delta = rotation_angle_2d(c_hat, b0, r, gamma, p, f_turn);
  return delta == S(0) ? f_hat : rotate_by(f_hat, delta);
}

// Any dimension: the composition of the reference's rotation tree, in closed form.
template <typename S, int D>
inline Vector<S, D> rotated_direction_nd(const Vector<S, D>& f_hat, const Vector<S, D>& c_hat,
                                         const Vector<S, D>& b0, const Vector<S, D>& r, S gamma,
                                         const RoamParams<S>& p, bool f_is_c = false) {
  const Vector<S, D> th_c = log_map(b0, c_hat);
  const Vector<S, D> th_r = log_map(b0, r);
  const S w = rotation_weight(gamma, math::norm(th_c), math::norm(th_r), math::norm(th_c - th_r), p);
  if (!(w > S(0))) return f_hat;

  const S conv_angle = math::norm(th_c);  // = angle(b0, ĉ)
  Vector<S, D> th_t = th_c;           // t = ĉ unless the tangent construction applies
  if (conv_angle < p.convergence_radius) far_intersection(th_r, th_c, p.convergence_radius, &th_t);
  Vector<S, D> th_i;
  const bool intermediate = p.convergence_radius > math::half_pi<S>() &&
                            far_intersection(th_r, th_c, math::half_pi<S>(), &th_i);
  // The chain b0 → (intermediate) → t, each edge turned by the weight w.
  Vector<S, D> chain;
  if (intermediate) {
    const Vector<S, D> ti = exp_map(b0, th_i);
    const Vector<S, D> end = exp_map(ti, w * log_map(ti, exp_map(b0, th_t)));
    chain = rotate_in_plane(end, b0, plane_direction(b0, ti), (w - S(1)) * th_i.norm());
  } else {
    chain = exp_map(b0, w * th_t);  // slerp(b0, t, w): θt is already a tangent at b0
  }
  // The chain hangs below the level ĉ → {f̂ (1 − w), b0 (w)}: carry it from b0 to ĉ, then
  // to p1 = exp_ĉ((1 − w) log_ĉ f̂ + w log_ĉ b0).
  const Vector<S, D> to_b0 = plane_direction(c_hat, b0);  // in ĉ's tangent, toward b0
  if (f_is_c) {
    // p1 lies on the great circle ĉ → b0: both carries are one rotation in that plane.
    return rotate_in_plane(chain, c_hat, to_b0, (w - S(1)) * conv_angle);
  }
  const Vector<S, D> lift = (S(1) - w) * log_map(c_hat, f_hat) + (w * conv_angle) * to_b0;
  const Vector<S, D> p1 = exp_map(c_hat, lift);
  const Vector<S, D> at_c = rotate_in_plane(chain, c_hat, to_b0, -conv_angle);
  return rotate_a_to_b(at_c, c_hat, p1);
}

// b0 = −n and r of a surface (r flipped for a hull, then b0 flipped if r·b0 < 0).
template <typename S, int D>
inline void null_and_reference(const Surface<S, D>& s, bool boundary, Vector<S, D>* b0, Vector<S, D>* r) {
  *b0 = -s.normal;
  *r = boundary ? Vector<S, D>(-s.reference_direction) : s.reference_direction;
  if (r->dot(*b0) < S(0)) *b0 = -*b0;
}

template <typename S, int D>
inline Vector<S, D> rotated_direction(const Vector<S, D>& f_hat, const Vector<S, D>& c_hat,
                                      const Surface<S, D>& s, bool boundary,
                                      const RoamParams<S>& p, bool f_is_c) {
  Vector<S, D> b0, r;
  null_and_reference(s, boundary, &b0, &r);
  if constexpr (D == 2) {
    return rotated_direction_2d(f_hat, c_hat, b0, r, s.gamma, p, f_is_c);
  } else {
    return rotated_direction_nd(f_hat, c_hat, b0, r, s.gamma, p, f_is_c);
  }
}

/// 2D: the signed angle from f̂ to the direction obstacle `s` rotates it to.
template <typename S>
inline S rotation_angle(const Vector<S, 2>& c_hat, const Surface<S, 2>& s, bool boundary,
                        const RoamParams<S>& p, S f_turn) {
  Vector<S, 2> b0, r;
  null_and_reference(s, boundary, &b0, &r);
  return rotation_angle_2d(c_hat, b0, r, s.gamma, p, f_turn);
}

// Speed factor without sticky surface: the reference's safe magnitude (slow down only when
// the output points into the weighted normal, strongly near the surface).
template <typename S, int D>
inline S safe_speed_factor(const Vector<S, D>& out_hat, const Vector<S, D>& mean_normal,
                           S min_gamma) {
  const S dot = out_hat.dot(mean_normal);
  const S nn = mean_normal.norm();
  if (dot > S(0) || !(nn > S(0))) return S(1);
  if (min_gamma <= S(1)) return dot < S(-1e-3) ? S(0) : S(1);
  const S power = math::pow(nn / (min_gamma - S(1)), S(1.0 / 3.0));
  return math::pow(S(1) + S(0.8) * dot, power);
}

// rotational_avoid, with f and c as speed and direction where the caller has them (null: not).
template <int Capacity, typename S, int D>
inline Result<S, D> rotational_avoid_from(const Vector<S, D>& x, const Vector<S, D>& f, const Vector<S, D>& c,
                                          ObstacleView<S, D> obstacles, const RoamParams<S>& p,
                                          const SpeedAndDirection<S, D>* f_known,
                                          const SpeedAndDirection<S, D>* c_known) {
  if (!math::all_finite(c)) return fault_result<S, D>(kFaultNonFiniteInput);
  Result<S, D> res;
  detail::CloseObstacles<S, D, Capacity> close;
  detail::RelativeVelocity<S, D> rel;
  if (!detail::start_avoidance(x, f, obstacles, p.gamma_cutoff, &close, &rel, &res, f_known)) return res;
  const Vector<S, D>& f_hat = rel.f_hat;
  // With c = f and no felt obstacle velocity (linear dynamics among static obstacles) c is the
  // f − 0 whose norm and direction were just computed: the same bits without a second norm
  // and unit vector (in fixed point four divisions and a root).
  const bool c_is_f_rel = rel.v_obs.isZero(S(0)) && c == f;
  const bool c_given = c_known != nullptr && c_known->speed >= S(0);
  const S c_norm = c_is_f_rel ? rel.f_norm : c_given ? c_known->speed : math::safe_norm(c);

  const Vector<S, D> c_hat = c_is_f_rel         ? f_hat
                             : !(c_norm > S(0)) ? f_hat
                             : c_given          ? c_known->direction
                                                : math::unit(c, c_norm);
  const bool f_is_c = (c_hat - f_hat).isZero(S(0));  // linear dynamics without moving obstacles
  Vector<S, D> out_hat = f_hat;  // f̂ itself for a zero convergence velocity
  if constexpr (D == 2) {
    // In the plane every direction is its angle from f̂: ∠(ĉ → f̂) once, each obstacle's
    // rotation as an angle, their weighted sum, one rotation — not a rotated vector per
    // obstacle and its angle from f̂ again (an atan2 and a sin/cos more each).
    if (c_norm > S(0)) {
      const S f_turn = f_is_c ? S(0) : signed_angle(c_hat, f_hat);
      S angle = S(0);
      for (int k = 0; k < close.count; ++k) {
        if (!(close.weight[k] > S(0))) continue;  // one-hot where another obstacle touches
        angle += close.weight[k] *
                 detail::rotation_angle(c_hat, close.surface[k], obstacles[close.index[k]].boundary, p, f_turn);
      }
      if (angle != S(0)) out_hat = rotate_by(f_hat, angle);
    }
  } else {
    // The direction obstacle k rotates f̂ to.
    const auto rotated = [&](int k) ROAM_DETAIL_FORCE_INLINE -> Vector<S, D> {
      return c_norm > S(0) ? detail::rotated_direction(f_hat, c_hat, close.surface[k],
                                                       obstacles[close.index[k]].boundary, p, f_is_c)
                           : f_hat;
    };
    out_hat = detail::weighted_direction(f_hat, close, rotated);
  }

  S speed = rel.f_norm;
  if (p.sticky_surface) {
    S min_dot = S(0);
    int arg = -1;
    for (int k = 0; k < close.count; ++k) {
      const S dot = out_hat.dot(close.surface[k].normal);
      if (dot < min_dot) {
        min_dot = dot;
        arg = k;
      }
    }
    if (arg >= 0) speed *= S(1) + min_dot / close.surface[arg].gamma;
  } else {
    Vector<S, D> mean_normal = Vector<S, D>::Zero();
    S min_gamma = close.surface[0].gamma;
    for (int k = 0; k < close.count; ++k) {
      mean_normal += close.weight[k] * close.surface[k].normal;
      min_gamma = math::min(min_gamma, close.surface[k].gamma);
    }
    speed *= detail::safe_speed_factor(out_hat, mean_normal, min_gamma);
  }
  res.velocity = speed * out_hat + rel.v_obs;
  if (!math::all_finite(res.velocity)) return fault_result<S, D>(kFaultNonFiniteResult);
  return res;
}

}  // namespace detail

/// ROAM velocity at `x` for initial velocity `f` and convergence velocity `c`, around the
/// obstacles in `obstacles` (at most `Capacity` of them are used).
template <int Capacity, typename S, int D>
inline Result<S, D> rotational_avoid(const Vector<S, D>& x, const Vector<S, D>& f,
                                     const Vector<S, D>& c, ObstacleView<S, D> obstacles,
                                     const RoamParams<S>& p) {
  const SpeedAndDirection<S, D>* none = nullptr;
  return detail::rotational_avoid_from<Capacity>(x, f, c, obstacles, p, none, none);
}

/// Same, with f and c given as speed and unit direction (f = speed · direction): their norms
/// and unit vectors are not computed again.
template <int Capacity, typename S, int D>
inline Result<S, D> rotational_avoid(const Vector<S, D>& x, const SpeedAndDirection<S, D>& f,
                                     const SpeedAndDirection<S, D>& c, ObstacleView<S, D> obstacles,
                                     const RoamParams<S>& p) {
  return detail::rotational_avoid_from<Capacity>(x, Vector<S, D>(f.speed * f.direction),
                                                 Vector<S, D>(c.speed * c.direction), obstacles, p, &f, &c);
}

/// Same, with the capacity taken from a fixed-capacity obstacle set.
template <typename S, int D, int N>
inline Result<S, D> rotational_avoid(const Vector<S, D>& x, const Vector<S, D>& f,
                                     const Vector<S, D>& c, const ObstacleSet<S, D, N>& obstacles,
                                     const RoamParams<S>& p) {
  return rotational_avoid<N>(x, f, c, obstacles.view(), p);
}

}  // namespace roam

#endif  // ROAM_ROTATIONAL_AVOIDER_HPP_INCLUDED
