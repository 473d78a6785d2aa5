// roam/directional_space.hpp — directions as points of a ball: log and exp maps, weighted
// directional sums, and the plane rotations ROAM composes.
//
// For a unit "null" direction b0 and a unit vector v, log_{b0}(v) is the tangent vector at b0
// whose length is the angle between b0 and v (in [0, π]) and whose direction is that of the
// part of v orthogonal to b0. The paper writes the same thing in coordinates of a basis
// B = [b0 b1 … b_{D−1}]; working with the ambient tangent vector gives the same norms and
// linear combinations without building B, and needs no basis convention. In 2D the maps reduce
// to signed angles (the fast path, `signed_angle` / `rotate_by`).
//
// Degenerate inputs have defined answers: log_{b0}(−b0) has length π in the direction
// `any_perpendicular(b0)`; the log of a zero vector is zero; exp of a zero tangent is b0.
//
// Formulas: docs/algorithm.md §3.
#ifndef ROAM_DIRECTIONAL_SPACE_HPP_INCLUDED
#define ROAM_DIRECTIONAL_SPACE_HPP_INCLUDED

#include "roam/math.hpp"

#include <Eigen/Geometry>  // cross product

namespace roam {

namespace detail {
/// The size of the rounding noise in the part of a unit vector orthogonal to another (a few
/// ulps of 1): below it, two unit vectors count as (anti)parallel. 0 for fixed point, whose
/// rounding the tests of roam/fixed_point.hpp pin down as it is.
template <typename S>
constexpr S direction_noise() {
  if constexpr (!is_fixed_point_v<S>) {
    return S(64) * std::numeric_limits<S>::epsilon();
  } else {
    return S(0);
  }
}
}  // namespace detail

/// A deterministic unit vector orthogonal to the unit vector `v` (2D: `v` turned by +90°).
template <typename S, int D>
inline Vector<S, D> any_perpendicular(const Vector<S, D>& v) {
  Vector<S, D> p = Vector<S, D>::Zero();
  if constexpr (D == 2) {
    p << -v[1], v[0];
  } else {
    // Gram–Schmidt on the axis along which v is smallest: never degenerate for a unit v.
    int k = 0;
    for (int i = 1; i < D; ++i) {
      if (math::abs(v[i]) < math::abs(v[k])) k = i;
    }
    p[k] = S(1);
    p -= v.dot(p) * v;
    p /= p.norm();
  }
  return p;
}

/// An orthonormal basis whose first column is the unit vector `v` (the tangent columns follow
/// the reference implementation's `get_orthogonal_basis` in 2D and 3D).
template <typename S, int D>
inline Matrix<S, D> orthogonal_basis(const Vector<S, D>& v) {
  Matrix<S, D> b = Matrix<S, D>::Identity();
  b.col(0) = v;
  if constexpr (D == 2) {
    b(0, 1) = -v[1];
    b(1, 1) = v[0];
  } else if constexpr (D == 3) {
    Vector<S, 3> e1(-v[1], v[0], S(0));
    const S n1 = e1.norm();
    e1 = n1 > S(0) ? Vector<S, 3>(e1 / n1) : Vector<S, 3>(S(1), S(0), S(0));
    b.col(1) = e1;
    b.col(2) = v.cross(e1).normalized();
  } else {
    // Modified Gram–Schmidt against the unit axes, skipping the one closest to v.
    int col = 1;
    for (int axis = 0; axis < D && col < D; ++axis) {
      Vector<S, D> e = Vector<S, D>::Unit(axis);
      for (int j = 0; j < col; ++j) e -= b.col(j).dot(e) * b.col(j);
      const S n = e.norm();
      if (n > S(1e-3)) b.col(col++) = e / n;
    }
  }
  return b;
}

/// Angle in [0, π] between two unit vectors; atan2 keeps it accurate near 0 and π.
template <typename S, int D>
inline S angle_between(const Vector<S, D>& a, const VectorArg<S, D>& b) {
  const S c = a.dot(b);
  const S s = math::norm(b - c * a);
  return math::atan2(s, c);
}

/// 2D: signed angle from unit `a` to unit `b`, in (−π, π].
template <typename S>
inline S signed_angle(const Vector<S, 2>& a, const Vector<S, 2>& b) {
  return math::atan2(a[0] * b[1] - a[1] * b[0], a.dot(b));
}

/// 2D: `v` rotated counter-clockwise by `angle`.
template <typename S>
inline Vector<S, 2> rotate_by(const Vector<S, 2>& v, S angle) {
  const math::SinCos<S> t = math::sin_cos(angle);
  const S c = t.cos, s = t.sin;
  return Vector<S, 2>(c * v[0] - s * v[1], s * v[0] + c * v[1]);
}

/// log_{b0}(v) for unit b0 and unit v: a tangent vector at b0 (orthogonal to it) of length
/// angle(b0, v).
template <typename S, int D>
inline Vector<S, D> log_map(const Vector<S, D>& b0, const VectorArg<S, D>& v) {
  const S c = b0.dot(v);
  Vector<S, D> t = v - c * b0;
  // Near ±b0 the rounding of c·b0 is as large as t itself (float: ~1e-7), so t is neither
  // tangent nor meaningful, and exp_map of it is no unit vector: project once more
  // (Gram–Schmidt twice), and below the rounding noise take v as exactly ±b0.
  t -= b0.dot(t) * b0;
  const S s = math::norm(t);
  if (!(s > detail::direction_noise<S>())) {
    if (c >= S(0)) return Vector<S, D>::Zero();
    return math::pi<S>() * any_perpendicular(b0);
  }
  return (math::atan2(s, c) / s) * t;
}

/// exp_{b0}(t): the unit vector at angle |t| from b0 in the direction of t.
template <typename S, int D>
inline Vector<S, D> exp_map(const Vector<S, D>& b0, const VectorArg<S, D>& t) {
  const S a = math::norm(t);
  if (!(a > S(0))) return b0;
  const math::SinCos<S> sc = math::sin_cos(a);
  return sc.cos * b0 + (sc.sin / a) * t;
}

/// The unit vector orthogonal to unit `a` in the plane of `a` and unit `b`, pointing toward
/// `b` (any perpendicular when they are (anti)parallel).
template <typename S, int D>
inline Vector<S, D> plane_direction(const Vector<S, D>& a, const VectorArg<S, D>& b) {
  Vector<S, D> e = b - a.dot(b) * a;
  e -= a.dot(e) * a;  // Gram–Schmidt twice, as in log_map: rotate_in_plane needs e ⊥ a
  const S n = math::norm(e);
  if (!(n > math::max(S(1e-12), detail::direction_noise<S>()))) return any_perpendicular(a);
  return math::unit(e, n);
}

/// Rotation of `y` by `phi` in the plane spanned by the orthonormal pair (e1, e2), turning e1
/// toward e2; the orthogonal complement is left unchanged.
template <typename S, int D>
inline Vector<S, D> rotate_in_plane(const Vector<S, D>& y, const VectorArg<S, D>& e1,
                                    const VectorArg<S, D>& e2, S phi) {
  const S y1 = y.dot(e1);
  const S y2 = y.dot(e2);
  const math::SinCos<S> t = math::sin_cos(phi);
  const S c = t.cos, s = t.sin;
  return y + ((c - S(1)) * y1 - s * y2) * e1 + (s * y1 + (c - S(1)) * y2) * e2;
}

/// Weighted directional sum exp_{null}(Σ w_k log_{null}(d_k)) of `count` unit directions.
/// Weights need not sum to one (their sum is the fraction of the way taken from `null`).
template <typename S, int D>
inline Vector<S, D> weighted_directional_sum(const Vector<S, D>& null_direction,
                                             const Vector<S, D>* directions, const S* weights,
                                             int count) {
  if constexpr (D == 2) {
    S angle = S(0);
    for (int k = 0; k < count; ++k) {
      if (weights[k] > S(0)) angle += weights[k] * signed_angle(null_direction, directions[k]);
    }
    return rotate_by(null_direction, angle);
  } else {
    Vector<S, D> t = Vector<S, D>::Zero();
    for (int k = 0; k < count; ++k) {
      if (weights[k] > S(0)) t += weights[k] * log_map(null_direction, directions[k]);
    }
    return exp_map(null_direction, t);
  }
}

}  // namespace roam

#endif  // ROAM_DIRECTIONAL_SPACE_HPP_INCLUDED
