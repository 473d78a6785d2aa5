// roam/obstacle.hpp — star-shaped obstacles: ellipse/ellipsoid and box (cuboid), each with a
// pose, a margin, a reference point, a velocity, and the boundary (hull) flag.
//
// For a position x every obstacle yields the three quantities avoidance needs
// (`surface_at`):
//   Γ(x)   distance value: 1 on the surface, > 1 outside, < 1 inside, growing with distance.
//   n(x)   unit normal pointing away from the obstacle into free space (for a boundary, into
//          the free interior of the hull).
//   r(x)   unit reference direction, from x toward the reference point.
// Conventions (obstacle frame x_o = Rᵀ(x − c), semi-axes a):
//   ellipse  outside Γ = 1 + ‖x_o − s(x_o)‖ with s(x_o) = x_o/‖x_o ⊘ a‖; inside Γ = ‖x_o ⊘ a‖.
//            The margin adds to every semi-axis (a boundary's margin subtracts: the hull
//            shrinks). Normal ∝ R (x_o ⊘ a²); at the center, R e0.
//   box      outside Γ = 1 + (Euclidean distance to the box) − margin, i.e. the margin rounds
//            the box; inside (or within the margin) Γ = ‖x_o‖/(‖x_o‖ + depth), depth being the
//            distance to the (rounded) surface. Normal: gradient of the distance outside the
//            box core (face or corner), the face normal of the nearest face inside it. For a
//            boundary box the margin shrinks the hull to a box of semi-axes a − margin.
//   boundary Γ_b = 1/Γ (numeric max at Γ = 0), normal flipped.
//   r(x)     (x_r − x)/‖x_r − x‖; at the reference point itself (1, …, 1)/√D.
// None of this allocates; non-finite inputs propagate to a non-finite Γ, which the avoiders
// turn into a fault.
//
// Formulas: docs/algorithm.md §1.3 (Γ, normal, reference direction) and §2 (each shape, margins).
#ifndef ROAM_OBSTACLE_HPP_INCLUDED
#define ROAM_OBSTACLE_HPP_INCLUDED

#include "roam/math.hpp"

namespace roam {

enum class Shape : std::uint8_t { ellipse = 0, box = 1 };

template <typename S, int D>
struct Obstacle {
  Shape shape = Shape::ellipse;
  Vector<S, D> center = Vector<S, D>::Zero();
  /// Obstacle frame → world frame.
  Matrix<S, D> rotation = Matrix<S, D>::Identity();
  /// Half lengths along the obstacle's axes; every one > 0.
  Vector<S, D> semi_axes = Vector<S, D>::Ones();
  S margin = S(0);
  /// In the obstacle frame; must lie inside the obstacle (star-shapedness w.r.t. it).
  Vector<S, D> reference_point = Vector<S, D>::Zero();
  /// Linear velocity of a moving obstacle, world frame, position units per second.
  Vector<S, D> velocity = Vector<S, D>::Zero();
  /// Inverted obstacle: the free space is the inside (a hull, a workspace boundary).
  bool boundary = false;
};

/// What avoidance needs to know about one obstacle at one position.
template <typename S, int D>
struct Surface {
  S gamma;
  Vector<S, D> normal;
  Vector<S, D> reference_direction;
};

namespace detail {

template <typename S>
constexpr S gamma_max() {
  return std::numeric_limits<S>::max();
}

// Semi-axes kept positive (a zero one would divide by zero).
template <typename S, int D>
inline Vector<S, D> positive_axes(Vector<S, D> a) {
  const S tiny = std::numeric_limits<S>::min();
  for (int i = 0; i < D; ++i) a[i] = math::max(a[i], tiny);
  return a;
}

// Ellipse Γ in the obstacle frame, from x_o and scaled = x_o ⊘ a.
template <typename S, int D>
inline S ellipse_gamma(const Vector<S, D>& xo, const Vector<S, D>& scaled) {
  const S pn = math::norm(scaled);
  // ‖x_o − x_o/pn‖ = ‖x_o‖ (1 − 1/pn): the distance along the ray from the center.
  return pn > S(1) ? S(1) + math::norm(xo) * (S(1) - S(1) / pn) : pn;
}

// Ellipse Γ and normal in the obstacle frame.
template <typename S, int D>
inline void ellipse_gamma_normal(const Vector<S, D>& xo, Vector<S, D> a, S* gamma,
                                 Vector<S, D>* normal_o) {
  a = positive_axes(a);
  const Vector<S, D> scaled = xo.cwiseQuotient(a);
  *gamma = ellipse_gamma(xo, scaled);
  // The normal is the direction of the gradient x_o ⊘ a²; dividing by a/max(a) instead of a
  // keeps it the size of `scaled`: for large semi-axes x_o ⊘ a² is a few LSB in fixed point
  // (underflows in float) and its direction is lost (found by tests/fuzz/fixed_point).
  Vector<S, D> n;
  if constexpr (!is_fixed_point_v<S>) {
    n = scaled.cwiseQuotient(a / a.maxCoeff());
  } else {
    // Fixed point: `scaled` itself is a few LSB where x_o is small against a (0.6 from the
    // center of a 26214 × 15352 ellipse: (−1, 1) LSB, the normal 21° off; found by
    // tests/fuzz/fixed_point), and ⊘ (a/max a) saturates for thin ellipses far away. Instead
    // n = (2^k x_o) ⊙ (min a / a)², with x_o doubled (exactly) up to 1/128 of the range: the
    // ratios are ≤ 1, so nothing saturates, and n keeps the digits of x_o (an axis whose ratio
    // rounds to 0, beyond 2^17 : 1, drops out of the normal).
    const Vector<S, D> xs = math::detail::doubled_up_to(xo, std::numeric_limits<S>::max() / S(128));
    const S a_min = a.minCoeff();
    for (int i = 0; i < D; ++i) {
      if (a[i] == a_min) {  // ratio 1, exactly: the division and products would change nothing
        n[i] = xs[i];
        continue;
      }
      const S ratio = a_min / a[i];
      n[i] = xs[i] * ratio * ratio;
    }
  }
  const S nn = math::normalizing_norm(n);
  *normal_o = nn > S(0) ? math::normalizing_unit(n, nn) : Vector<S, D>(Vector<S, D>::Unit(0));
}

// Box Γ alone in the obstacle frame: box_gamma_normal's Γ, without the normal.
template <typename S, int D>
inline S box_gamma(const Vector<S, D>& xo, const Vector<S, D>& a, S margin) {
  Vector<S, D> rel;
  bool outside_core = false;
  for (int i = 0; i < D; ++i) {
    rel[i] = math::abs(xo[i]) - a[i];
    if (rel[i] > S(0)) outside_core = true;
  }
  S depth;
  if (outside_core) {
    const Vector<S, D> out = rel.cwiseMax(S(0));
    const S dist = math::normalizing_norm(out);
    if (dist > margin) return S(1) + (dist - margin);
    depth = margin - dist;
  } else {
    int nearest = 0;
    for (int i = 1; i < D; ++i) {
      if (-rel[i] < -rel[nearest]) nearest = i;
    }
    depth = margin - rel[nearest];
  }
  const S r = math::norm(xo);
  const S denom = r + depth;
  return denom > S(0) ? r / denom : S(0);
}

// Box Γ and normal in the obstacle frame; `a` are the core semi-axes, the margin rounds them.
template <typename S, int D>
inline void box_gamma_normal(const Vector<S, D>& xo, const Vector<S, D>& a, S margin, S* gamma,
                             Vector<S, D>* normal_o) {
  Vector<S, D> rel;
  bool outside_core = false;
  for (int i = 0; i < D; ++i) {
    rel[i] = math::abs(xo[i]) - a[i];
    if (rel[i] > S(0)) outside_core = true;
  }
  S depth;  // distance from xo to the rounded surface, for points inside it
  if (outside_core) {
    Vector<S, D> out = rel.cwiseMax(S(0));
    const S dist = math::normalizing_norm(out);
    // Gradient of the distance to the core box: face or corner direction, with signs.
    for (int i = 0; i < D; ++i) out[i] = xo[i] < S(0) ? -out[i] : out[i];
    *normal_o = math::normalizing_unit(out, dist);
    if (dist > margin) {
      *gamma = S(1) + (dist - margin);
      return;
    }
    depth = margin - dist;
  } else {
    int nearest = 0;
    for (int i = 1; i < D; ++i) {
      if (-rel[i] < -rel[nearest]) nearest = i;
    }
    *normal_o = Vector<S, D>::Zero();
    (*normal_o)[nearest] = xo[nearest] < S(0) ? S(-1) : S(1);
    depth = margin - rel[nearest];
  }
  const S r = math::norm(xo);
  const S denom = r + depth;
  *gamma = denom > S(0) ? r / denom : S(0);
}

}  // namespace detail

/// Γ, normal and reference direction of `obs` at the world position `x`.
template <typename S, int D>
inline Surface<S, D> surface_at(const Obstacle<S, D>& obs, const Vector<S, D>& x) {
  const Vector<S, D> xo = obs.rotation.transpose() * (x - obs.center);
  S gamma;
  Vector<S, D> normal_o;
  if (obs.shape == Shape::box) {
    if (obs.boundary) {
      detail::box_gamma_normal<S, D>(xo, obs.semi_axes - Vector<S, D>::Constant(obs.margin), S(0),
                                     &gamma, &normal_o);
    } else {
      detail::box_gamma_normal<S, D>(xo, obs.semi_axes, obs.margin, &gamma, &normal_o);
    }
  } else {
    const S m = obs.boundary ? -obs.margin : obs.margin;
    detail::ellipse_gamma_normal<S, D>(xo, obs.semi_axes + Vector<S, D>::Constant(m), &gamma,
                                       &normal_o);
  }
  Surface<S, D> out;
  out.normal = obs.rotation * normal_o;
  if (obs.boundary) {
    out.normal = -out.normal;
    gamma = gamma > S(0) ? S(1) / gamma : detail::gamma_max<S>();
  }
  out.gamma = gamma;

  const Vector<S, D> to_ref = obs.center + obs.rotation * obs.reference_point - x;
  const S rn = math::normalizing_norm(to_ref);
  out.reference_direction = rn > S(0) ? math::normalizing_unit(to_ref, rn)
                                      : Vector<S, D>(Vector<S, D>::Constant(
                                            S(1) / math::sqrt(S(D))));
  return out;
}

/// Γ alone: `surface_at(obs, x).gamma` to the bit, without the normal and the reference
/// direction (the link check of an arm evaluates it at dozens of points per cycle).
template <typename S, int D>
inline S gamma_at(const Obstacle<S, D>& obs, const Vector<S, D>& x) {
  const Vector<S, D> xo = obs.rotation.transpose() * (x - obs.center);
  S gamma;
  if (obs.shape == Shape::box) {
    gamma = obs.boundary
                ? detail::box_gamma<S, D>(xo, obs.semi_axes - Vector<S, D>::Constant(obs.margin), S(0))
                : detail::box_gamma<S, D>(xo, obs.semi_axes, obs.margin);
  } else {
    const S m = obs.boundary ? -obs.margin : obs.margin;
    const Vector<S, D> a = detail::positive_axes<S, D>(obs.semi_axes + Vector<S, D>::Constant(m));
    gamma = detail::ellipse_gamma<S, D>(xo, Vector<S, D>(xo.cwiseQuotient(a)));
  }
  if (obs.boundary) gamma = gamma > S(0) ? S(1) / gamma : detail::gamma_max<S>();
  return gamma;
}

}  // namespace roam

#endif  // ROAM_OBSTACLE_HPP_INCLUDED
