// roam/math.hpp — the scalar functions and fixed-size types the core is written against.
//
// Every core function is a template on the scalar `S` and the dimension `D`. The functions
// below are the only way core code reaches a transcendental function: for float they are
// roam's own (roam/float_math.hpp), for every other scalar the unqualified name after
// `using std::…`, so that a user scalar (fixed point, for example) takes part through
// argument-dependent lookup without core knowing it. No function here allocates, throws or
// touches errno-dependent state beyond what <cmath> does for double.
#ifndef ROAM_MATH_HPP_INCLUDED
#define ROAM_MATH_HPP_INCLUDED

#include "roam/float_math.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

// A core function called from several places of one evaluation and big enough that inlining
// each call would multiply its code (on a microcontroller, kilobytes): one copy.
#if defined(__GNUC__) || defined(__clang__)
#define ROAM_DETAIL_OUT_OF_LINE __attribute__((noinline))
#else
#define ROAM_DETAIL_OUT_OF_LINE
#endif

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

/// True for a fixed-point scalar: a number type that std::numeric_limits calls exact but not
/// an integer (roam::Fixed of roam/fixed_point.hpp; a user's own fixed-point type qualifies by
/// its numeric_limits). False for float and double. Core code asks this one question wherever
/// fixed point takes a path of its own (exact doubling before a division by a norm, no
/// rounding-noise tolerance, the scalar's own capped power).
template <typename S>
struct is_fixed_point
    : std::integral_constant<bool, std::numeric_limits<S>::is_specialized &&
                                       std::numeric_limits<S>::is_exact &&
                                       !std::numeric_limits<S>::is_integer> {};
template <typename S>
constexpr bool is_fixed_point_v = is_fixed_point<S>::value;

namespace math {

/// π in the scalar's precision.
template <typename S>
constexpr S pi() {
  return S(3.14159265358979323846264338327950288);
}

/// π/2 in the scalar's precision (a constant: in fixed point `pi<S>() / S(2)` is a division at
/// run time).
template <typename S>
constexpr S half_pi() {
  return S(1.57079632679489661923132169163975144);
}

// sqrt and abs (S → S): each calls the unqualified name after `using std::name`, so that a
// user scalar takes part through argument-dependent lookup.
#define ROAM_MATH_FORWARD_1(name) \
  template <typename S>           \
  inline S name(S x) {            \
    using std::name;              \
    return name(x);               \
  }
ROAM_MATH_FORWARD_1(sqrt)
ROAM_MATH_FORWARD_1(abs)
#undef ROAM_MATH_FORWARD_1

// sin, cos, exp, log (S → S), atan2(y, x) and pow(x, y) (S, S → S): float takes roam's own
// (roam/float_math.hpp: no libm in a float firmware, the same code on host and target);
// every other scalar the unqualified name after `using std::name` (double: <cmath>, the
// reference; fixed point: its own, by argument-dependent lookup).
#define ROAM_MATH_FORWARD_1(name)                                 \
  template <typename S>                                           \
  inline S name(S x) {                                            \
    if constexpr (std::is_same_v<S, float>) {                     \
      return float_math::name(x);                                 \
    } else {                                                      \
      using std::name;                                            \
      return name(x);                                             \
    }                                                             \
  }
#define ROAM_MATH_FORWARD_2(name)                                 \
  template <typename S>                                           \
  inline S name(S a, S b) {                                       \
    if constexpr (std::is_same_v<S, float>) {                     \
      return float_math::name(a, b);                              \
    } else {                                                      \
      using std::name;                                            \
      return name(a, b);                                          \
    }                                                             \
  }
ROAM_MATH_FORWARD_1(sin)
ROAM_MATH_FORWARD_1(cos)
ROAM_MATH_FORWARD_1(exp)
ROAM_MATH_FORWARD_1(log)
ROAM_MATH_FORWARD_2(atan2)
ROAM_MATH_FORWARD_2(pow)
#undef ROAM_MATH_FORWARD_1
#undef ROAM_MATH_FORWARD_2

/// sin x and cos x.
template <typename S>
struct SinCos {
  S sin;
  S cos;
};

namespace detail {
template <typename S, typename = void>
struct has_sin_and_cos : std::false_type {};
template <typename S>
struct has_sin_and_cos<S, std::void_t<decltype(sin_and_cos(std::declval<S>()))>> : std::true_type {};
}  // namespace detail

/// sin x and cos x: from one call where the scalar type provides `sin_and_cos(x)`, found by
/// argument-dependent lookup (fixed point does: its sin and cos are one out-of-line function
/// that computes both), else sin(x) and cos(x) (float's are inline: the compiler shares their
/// reduction already; as a pair they were inlined more widely, +12% M4F text at -O2 for 1.5%
/// fewer instructions). The same values as math::sin and math::cos, to the bit.
template <typename S>
inline SinCos<S> sin_cos(S x) {
  if constexpr (detail::has_sin_and_cos<S>::value) {
    return sin_and_cos(x);
  } else {
    const S c = cos(x);
    return {sin(x), c};
  }
}

/// x^y capped at the scalar's largest value (for Γ, whose cap means "as far as it gets"):
/// float and double cap an infinite power; fixed point caps without counting an overflow.
template <typename S>
inline S pow_capped(S x, S y) {
  if constexpr (!is_fixed_point_v<S>) {
    const S r = pow(x, y);
    return r > std::numeric_limits<S>::max() ? std::numeric_limits<S>::max() : r;  // NaN stays NaN
  } else {
    return capped_pow(x, y);  // the scalar's own, found by argument-dependent lookup
  }
}
/// e^x for x ≤ 0, the RBF kernel's exponential (a learned model's evaluation is mostly these).
/// float: roam/float_math.hpp's exp without its range checks (within 1.2 ulp; tests sweep it
/// against double): 0 at and below −87 (e^x leaves float's normal range), NaN stays NaN, x > 0
/// counts as 0. double and fixed point: their own exp.
template <typename S>
inline S kernel_exp(S x) {
  if constexpr (std::is_same_v<S, float>) {
    if (x != x) return x;
    if (!(x > -87.0f)) return 0.0f;
    if (x > 0.0f) x = 0.0f;
    return float_math::detail::exp_in_range(x);
  } else {
    return exp(x);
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
/// rbf_sum term by term in the scalar's own arithmetic (the generic form).
template <typename S, int D>
inline S rbf_sum_term_by_term(S bias, S root_gamma, const Vector<S, D>& x, const S* points,
                              const S* coefficients, std::uint32_t count) {
  S sum = bias;
  for (std::uint32_t i = 0; i < count; ++i) {
    const Eigen::Map<const Vector<S, D>> s(points + static_cast<std::ptrdiff_t>(i) * D);
    const S d2 = (root_gamma * (x - s)).squaredNorm();
    sum += coefficients[i] * kernel_exp(-d2);
  }
  return sum;
}

template <typename S, int D>
struct RbfSumImpl {
  static S run(S bias, S root_gamma, const Vector<S, D>& x, const S* points, const S* coefficients,
               std::uint32_t count) {
    return rbf_sum_term_by_term(bias, root_gamma, x, points, coefficients, count);
  }
};
}  // namespace detail

/// An RBF regression's value, b + Σ_i c_i e^(−‖√γ (x − s_i)‖²) over `count` points s_i (rows of
/// D scalars at `points`, coefficients c_i at `coefficients`), given √γ. (γ goes inside the
/// squares so that in fixed point their rounding error does not grow with γ.) For float and
/// double exactly that expression, term by term; a scalar type may specialize
/// `math::detail::RbfSumImpl` — fixed point does (roam/fixed_point.hpp): it sums in 64 bits
/// with one rounding at the end and a kernel exponential of its own.
template <typename S, int D>
inline S rbf_sum(S bias, S root_gamma, const Vector<S, D>& x, const S* points, const S* coefficients,
                 std::uint32_t count) {
  return detail::RbfSumImpl<S, D>::run(bias, root_gamma, x, points, coefficients, count);
}

namespace detail {
template <typename S, int D>
struct QuotientImpl {
  static Vector<S, D> run(const Vector<S, D>& v, S b) { return v / b; }
};
}  // namespace detail

/// v / b, coefficient by coefficient: exactly that for float and double. Fixed point
/// specializes `math::detail::QuotientImpl` (roam/fixed_point.hpp) to give the same quotients
/// from one shared reciprocal of b (on a Cortex-M3 a third of the instructions of D divisions).
template <typename S, int D>
inline Vector<S, D> divide(const Vector<S, D>& v, S b) {
  return detail::QuotientImpl<S, D>::run(v, b);
}

namespace detail {
/// v / n for `unit`: exactly that for float and double; fixed point specializes it
/// (roam/fixed_point.hpp) to multiply by one reciprocal of n.
template <typename S, int D>
struct UnitImpl {
  static Vector<S, D> run(const Vector<S, D>& v, S n) { return divide(v, n); }
};

/// True when every coefficient of v lies strictly inside (−h, h). (Compares instead of taking
/// abs, which saturates — and counts — at a fixed-point type's lowest().)
template <typename S, int D>
inline bool inside_open_box(const Vector<S, D>& v, S h) {
  for (int i = 0; i < D; ++i) {
    if (!(v[i] < h) || !(-h < v[i])) return false;
  }
  return true;
}

/// True when v ≠ 0 and every coefficient lies strictly inside (−h, h).
template <typename S, int D>
inline bool nonzero_below(const Vector<S, D>& v, S h) {
  if (!inside_open_box(v, h)) return false;
  for (int i = 0; i < D; ++i) {
    if (v[i] != S(0)) return true;
  }
  return false;
}

// Out of line and cold: normalizing_unit's rare path (below), a compare at each call.
#if defined(__GNUC__) || defined(__clang__)
#define ROAM_MATH_COLD __attribute__((noinline, cold))
#else
#define ROAM_MATH_COLD
#endif
/// float and double: v scaled by its largest coefficient (exact ratios), then by its norm;
/// v / n for v = 0.
template <typename S, int D>
ROAM_MATH_COLD Vector<S, D> unit_by_largest(const Vector<S, D>& v, S n) {
  S m = S(0);
  for (int i = 0; i < D; ++i) m = max(m, abs(v[i]));
  if (!(m > S(0))) return v / n;
  const Vector<S, D> w = v / m;
  return w / w.norm();
}

/// doubled_up_to's loop; fixed point specializes it (roam/fixed_point.hpp) to one shift.
template <typename S, int D>
struct DoubledUpToImpl {
  static Vector<S, D> run(Vector<S, D> v, S h) {
    for (int i = 0; i < std::numeric_limits<S>::digits && nonzero_below(v, h); ++i) v += v;
    return v;
  }
};

/// Fixed point: v doubled until some coefficient reaches h (exact: no doubling rounds, none
/// can saturate below h ≤ max/2); v itself when it is zero or already that long.
template <typename S, int D>
inline Vector<S, D> doubled_up_to(const Vector<S, D>& v, S h) {
  return DoubledUpToImpl<S, D>::run(v, h);
}
}  // namespace detail

/// The unit vector of v ≠ 0, given the norm n > 0 the caller computed for it: for float and
/// double exactly v / n (for a v that may be tiny, see normalizing_unit). In fixed point ‖v‖
/// is a whole number of LSB, so dividing a vector a few LSB long by its (correctly rounded)
/// norm misses unit length by up to 0.5/‖v‖_LSB —
/// ‖(2, 1) LSB‖ = √5 rounds to 2, and (1, 0.5) is 11.8% long (found by tests/fuzz/fixed_point:
/// the normal deep inside a huge ellipse made ROAM 11% faster than f). There v is doubled
/// first (exactly) until a coefficient reaches 1/2, and divided by its own norm, ≥ 2^(F−1) LSB:
/// the length is 1 within 1.5 LSB however short v was. (The direction is of course no better
/// than the few digits v has.) A v with a coefficient ≥ 1/2 is divided by n as it is. Fixed
/// point divides by multiplying with one reciprocal of the norm (each coefficient within
/// 0.5 + 2^−14 LSB of the exact quotient: the same bounds, without a division per coefficient).
template <typename S, int D>
inline Vector<S, D> unit(const Vector<S, D>& v, S n) {
  if constexpr (!is_fixed_point_v<S>) {
    return v / n;
  } else {
    const Vector<S, D> u = detail::doubled_up_to(v, S(0.5));
    if (u == v) return detail::UnitImpl<S, D>::run(v, n);  // long enough already: the caller's norm is as good
    return detail::UnitImpl<S, D>::run(u, norm(u));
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

/// ‖v‖ for turning v into a unit vector (`normalizing_unit(v, normalizing_norm(v))`): for float and double
/// the scaled safe_norm, because where v is tiny (near an obstacle's center or reference point)
/// its squares fall into the denormal range, lose their digits, and v/‖v‖ is no unit vector;
/// fixed point's `norm` is exact already.
template <typename S, int D>
inline S normalizing_norm(const Vector<S, D>& v) {
  if constexpr (!is_fixed_point_v<S>) {
    return safe_norm(v);
  } else {
    return norm(v);
  }
}

/// The unit vector of v given n = normalizing_norm(v) > 0: `unit(v, n)`, except where v is so
/// small (float, double) that n itself lies on the denormal grid, with a few significant bits,
/// and v / n would miss unit length by as much — 3.6% for the normal at 1e-38 from the centre of
/// a 1e6 ellipse in float (found by tests/fuzz/core_eval; ROAM's speed was 3.6% above ‖f‖).
/// There v is scaled by its largest coefficient first (exact ratios): length 1 to rounding.
template <typename S, int D>
inline Vector<S, D> normalizing_unit(const Vector<S, D>& v, S n) {
  if constexpr (!is_fixed_point_v<S>) {
    if (n < std::numeric_limits<S>::min() / std::numeric_limits<S>::epsilon()) return detail::unit_by_largest(v, n);
  }
  return unit(v, n);
}

}  // namespace math
}  // namespace roam

#endif  // ROAM_MATH_HPP_INCLUDED
