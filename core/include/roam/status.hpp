// roam/status.hpp — errors as values: every evaluation returns its velocity with status bits.
//
// Formulas: docs/algorithm.md §7 (edge cases).
#ifndef ROAM_STATUS_HPP_INCLUDED
#define ROAM_STATUS_HPP_INCLUDED

#include "roam/math.hpp"

namespace roam {

/// Status bits of one evaluation. Fault bits mean the velocity was forced to zero; the others
/// are information about a valid, finite result.
enum StatusBits : std::uint32_t {
  kStatusOk = 0,
  /// Fault: the position (or a parameter the evaluation read) was NaN or infinite.
  kFaultNonFiniteInput = 1u << 0,
  /// Fault: the computation broke down numerically (e.g. overflow on huge coordinates).
  kFaultNonFiniteResult = 1u << 1,
  /// Info: the position is inside an obstacle (or outside a hull); Γ was taken as 1 there.
  kInfoInsideObstacle = 1u << 2,
  /// Info: more obstacles than the evaluator's capacity; only the first ones were used.
  kInfoCapacityExceeded = 1u << 3,
  /// Info (learned models): the position is outside every region of influence.
  kInfoOutsideRegions = 1u << 4,
  /// Fault (arms): a link is in, or within the look-ahead would enter, an obstacle.
  kFaultLinkCollision = 1u << 5,
  /// Fault (arms): a joint is beyond a position limit by more than the tolerance.
  kFaultJointLimit = 1u << 6,
  /// Info (arms): a joint at a position limit was held still (the others took over).
  kInfoJointHeld = 1u << 7,
  /// Info (arms): the joint speeds were scaled down to their limits (direction kept).
  kInfoJointSpeedScaled = 1u << 8,
};

constexpr std::uint32_t kFaultMask = kFaultNonFiniteInput | kFaultNonFiniteResult | kFaultLinkCollision | kFaultJointLimit;

template <typename S, int D>
struct Result {
  Vector<S, D> velocity = Vector<S, D>::Zero();
  std::uint32_t status = kStatusOk;

  /// False when a fault bit is set (the velocity is then zero).
  bool ok() const { return (status & kFaultMask) == 0; }
};

/// The zero-velocity result carrying `fault`.
template <typename S, int D>
inline Result<S, D> fault_result(std::uint32_t fault) {
  Result<S, D> r;
  r.status = fault;
  return r;
}

}  // namespace roam

#endif  // ROAM_STATUS_HPP_INCLUDED
