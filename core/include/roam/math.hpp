// roam/math.hpp — the scalar functions and fixed-size types the core is written against.
//
// Every core function is a template on the scalar `S` and the dimension `D`. The functions
// below are the only way core code reaches a transcendental function: each one calls the
// unqualified name after `using std::…`, so a user scalar (fixed point, for example) takes part
// through argument-dependent lookup without core knowing it. No function here allocates,
// throws or touches errno-dependent state beyond what <cmath> does.
#ifndef ROAM_MATH_HPP_INCLUDED
#define ROAM_MATH_HPP_INCLUDED

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace roam {

template <typename S, int D>
using Vector = Eigen::Matrix<S, D, 1>;

template <typename S, int D>
using Matrix = Eigen::Matrix<S, D, D>;

namespace detail {
template <typename T>
struct identity {
  using type = T;
};
}  // namespace detail

/// A vector parameter that does not take part in template argument deduction, so that an
/// Eigen expression can be passed where the scalar and dimension are known from another one.
template <typename S, int D>
using VectorArg = typename detail::identity<Vector<S, D>>::type;

namespace math {

/// π in the scalar's precision.
template <typename S>
constexpr S pi() {
  return S(3.14159265358979323846264338327950288);
}

template <typename S>
inline S sqrt(S x) {
  using std::sqrt;
  return sqrt(x);
}
template <typename S>
inline S abs(S x) {
  using std::abs;
  return abs(x);
}
template <typename S>
inline S sin(S x) {
  using std::sin;
  return sin(x);
}
template <typename S>
inline S cos(S x) {
  using std::cos;
  return cos(x);
}
template <typename S>
inline S atan2(S y, S x) {
  using std::atan2;
  return atan2(y, x);
}
template <typename S>
inline S exp(S x) {
  using std::exp;
  return exp(x);
}
template <typename S>
inline S log(S x) {
  using std::log;
  return log(x);
}
template <typename S>
inline S pow(S x, S y) {
  using std::pow;
  return pow(x, y);
}
/// x^y capped at the scalar's largest value (for Γ, whose cap means "as far as it gets"):
/// float and double cap an infinite power; fixed point caps without counting an overflow.
template <typename S>
inline S pow_capped(S x, S y) {
  if constexpr (std::is_floating_point<S>::value) {
    const S r = std::pow(x, y);
    return r > std::numeric_limits<S>::max() ? std::numeric_limits<S>::max() : r;  // NaN stays NaN
  } else {
    return capped_pow(x, y);  // the scalar's own, found by argument-dependent lookup
  }
}
template <typename S>
inline bool isfinite(S x) {
  using std::isfinite;
  return isfinite(x);
}

template <typename S>
inline S min(S a, S b) {
  return b < a ? b : a;
}
template <typename S>
inline S max(S a, S b) {
  return a < b ? b : a;
}
template <typename S>
inline S clamp(S x, S lo, S hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}

/// Wraps an angle into (−π, π].
template <typename S>
inline S wrap_angle(S a) {
  const S two_pi = S(2) * pi<S>();
  // Two corrections suffice for the sums of at most three angles in (−π, π] the core forms;
  // the loop bound keeps a pathological input from spinning.
  for (int i = 0; i < 4 && a > pi<S>(); ++i) a -= two_pi;
  for (int i = 0; i < 4 && a <= -pi<S>(); ++i) a += two_pi;
  return a;
}

namespace detail {
template <typename S>
struct NormImpl {
  template <typename Derived>
  static S run(const Eigen::MatrixBase<Derived>& v) {
    return v.norm();
  }
};
}  // namespace detail

/// Euclidean norm ‖v‖: exactly `v.norm()` for float and double. A scalar type may specialize
/// `math::detail::NormImpl`; fixed point does (roam/fixed_point.hpp), because there the squares
/// of coefficients below √LSB round to zero and `v.norm()` loses short vectors. Used where a
/// vector can be short (tangents, near-parallel differences, distances to a surface).
template <typename Derived>
inline typename Derived::Scalar norm(const Eigen::MatrixBase<Derived>& v) {
  return detail::NormImpl<typename Derived::Scalar>::run(v);
}

namespace detail {
/// True when v ≠ 0 and every coefficient lies strictly inside (−h, h). (Compares instead of
/// taking abs, which saturates — and counts — at a fixed-point type's lowest().)
template <typename S, int D>
inline bool nonzero_below(const Vector<S, D>& v, S h) {
  bool nonzero = false;
  for (int i = 0; i < D; ++i) {
    if (!(v[i] < h) || !(-h < v[i])) return false;
    if (v[i] != S(0)) nonzero = true;
  }
  return nonzero;
}

/// Fixed point: v doubled until some coefficient reaches h (exact: no doubling rounds, none
/// can saturate below h ≤ max/2); v itself when it is zero or already that long.
template <typename S, int D>
inline Vector<S, D> doubled_up_to(Vector<S, D> v, S h) {
  for (int i = 0; i < std::numeric_limits<S>::digits && nonzero_below(v, h); ++i) v += v;
  return v;
}
}  // namespace detail

/// The unit vector of v ≠ 0, given the norm n > 0 the caller computed for it: for float and
/// double exactly v / n. In fixed point ‖v‖ is a whole number of LSB, so dividing a vector a
/// few LSB long by its (correctly rounded) norm misses unit length by up to 0.5/‖v‖_LSB —
/// ‖(2, 1) LSB‖ = √5 rounds to 2, and (1, 0.5) is 11.8% long (found by tests/fuzz/fixed_point:
/// the normal deep inside a huge ellipse made ROAM 11% faster than f). There v is doubled
/// first (exactly) until a coefficient reaches 1/2, and divided by its own norm, ≥ 2^(F−1) LSB:
/// the length is 1 within 1.5 LSB however short v was. (The direction is of course no better
/// than the few digits v has.) A v with a coefficient ≥ 1/2 is divided by n as it is.
template <typename S, int D>
inline Vector<S, D> unit(const Vector<S, D>& v, S n) {
  if constexpr (std::numeric_limits<S>::is_iec559) {
    return v / n;
  } else {
    const Vector<S, D> u = detail::doubled_up_to(v, S(0.5));
    if (u == v) return v / n;  // long enough already: the caller's norm is as good (no second norm)
    return u / norm(u);
  }
}

/// True when every coefficient is finite.
template <typename Derived>
inline bool all_finite(const Eigen::MatrixBase<Derived>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!isfinite(v.coeff(i))) return false;
  }
  return true;
}

/// Euclidean norm that neither overflows nor underflows for huge or tiny coefficients
/// (it scales by the largest magnitude first). Used on user-supplied vectors only: unit vectors
/// inside the algorithms use the plain norm.
template <typename S, int D>
inline S safe_norm(const Vector<S, D>& v) {
  S m = S(0);
  for (int i = 0; i < D; ++i) m = max(m, abs(v[i]));
  if (!(m > S(0)) || !isfinite(m)) return m;
  return m * (v / m).norm();
}

}  // namespace math
}  // namespace roam

#endif  // ROAM_MATH_HPP_INCLUDED
