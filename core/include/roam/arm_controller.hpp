// roam/arm_controller.hpp — one control cycle of an arm: joint positions → tool point (FK) →
// the task-space field there (a scene or a learned model, with its obstacle avoidance) →
// joint velocities (damped least squares with the limits) → a link check against the
// obstacles. What `roam stream --robot` and the arm firmware run each cycle.
//
//   roam::ArmConfig<double, 2> cfg;                       // DLS settings, goal, look-ahead
//   cfg.attractor << 0.5, 0.2;  cfg.goal_tolerance = 0.005;
//   auto field = [&](const roam::Vector<double, 2>& x) { return roam::evaluate(scene, x); };
//   roam::ArmStep<double, 2, 3> s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, q);
//   if (s.goal) stop();  else if (!s.ok()) fault(s.status);  else command(s.qdot);
//
// Order and meaning (docs/kinematics.md §5):
//  1. a non-finite joint position: kFaultNonFiniteInput;
//  2. a joint beyond a position limit by more than joint_limit_tolerance: kFaultJointLimit (the
//     solver never drives a joint out, so this means a bad start or a drive not following);
//  3. the tool within goal_tolerance of the attractor: `goal`, zero joint velocities;
//  4. a link in an obstacle now (link_clearance < 0): kFaultLinkCollision;
//  5. the field at the tool point (its faults pass through), joint velocities by
//     joint_velocities() (kInfoJointHeld, kInfoJointSpeedScaled tell what the limits did);
//  6. the links where these joint velocities take the arm within lookahead_s: if any would be
//     in an obstacle, kFaultLinkCollision — the arm is stopped *before* a link enters one (only
//     whether: link_clearance_or_bound, which samples no link that its bound shows clear).
// Obstacles are avoided by the tool point through the field; the links are only checked. Every
// fault gives zero joint velocities. One forward kinematics at q (chain_frames) serves the tool
// point, the link check and the Jacobian. No allocation.
#ifndef ROAM_ARM_CONTROLLER_HPP_INCLUDED
#define ROAM_ARM_CONTROLLER_HPP_INCLUDED

#include "roam/joint_velocity_solver.hpp"

namespace roam {

template <typename S, int D>
struct ArmConfig {
  DlsConfig<S> dls;
  Vector<S, D> attractor = Vector<S, D>::Zero();
  /// The goal: the tool within this distance of the attractor (m); ≤ 0: never.
  S goal_tolerance = S(0);
  /// How far ahead (s) the links are checked along the commanded joint velocities, ≥ 0.
  S lookahead_s = S(0.1);
  /// A joint further than this beyond a limit (rad or m) is a fault.
  S joint_limit_tolerance = S(0.02);
};

template <typename S, int D, int N>
struct ArmStep {
  Vector<S, N> qdot = Vector<S, N>::Zero();
  Vector<S, D> tool = Vector<S, D>::Zero();           ///< tool point (FK of q)
  Vector<S, D> task_velocity = Vector<S, D>::Zero();  ///< the field at the tool point
  S clearance = S(0);                                 ///< link_clearance now
  DlsInfo<S> dls;
  std::uint32_t status = kStatusOk;
  bool goal = false;
  bool ok() const { return (status & kFaultMask) == 0; }
};

/// One cycle (header comment). `field(x)` returns a roam::Result<S, D>.
// Out of line: a controller calls it from its loop and perhaps a check beside it; inlined
// into each, it is kilobytes of code twice on a microcontroller.
template <typename Chain, typename Field>
ROAM_DETAIL_OUT_OF_LINE ArmStep<typename Chain::Scalar, Chain::kTaskDim, Chain::kJoints> arm_step(
    const Chain& chain, const ArmConfig<typename Chain::Scalar, Chain::kTaskDim>& cfg,
    ObstacleView<typename Chain::Scalar, Chain::kTaskDim> obstacles, Field&& field,
    const Vector<typename Chain::Scalar, Chain::kJoints>& q) {
  using S = typename Chain::Scalar;
  constexpr int D = Chain::kTaskDim;
  constexpr int N = Chain::kJoints;
  ArmStep<S, D, N> out;
  if (!detail::all_finite(q)) {
    out.status = kFaultNonFiniteInput;
    return out;
  }
  for (int k = 0; k < N; ++k) {
    if (q[k] > chain.limits.q_max[k] + cfg.joint_limit_tolerance ||
        q[k] < chain.limits.q_min[k] - cfg.joint_limit_tolerance) {
      out.status = kFaultJointLimit;
      return out;
    }
  }
  // One forward kinematics at q for the tool point, the link check and the Jacobian.
  const ChainFrames<Chain> frames = chain_frames(chain, q);
  out.tool = tool_position(frames);
  if (!detail::all_finite(out.tool)) {
    out.status = kFaultNonFiniteResult;
    return out;
  }
  if (cfg.goal_tolerance > S(0) && math::norm(out.tool - cfg.attractor) <= cfg.goal_tolerance) {
    out.goal = true;
    return out;
  }
  out.clearance = link_clearance(chain, frames, obstacles);
  if (!(out.clearance >= S(0))) {
    out.status = math::isfinite(out.clearance) ? kFaultLinkCollision : kFaultNonFiniteResult;
    return out;
  }
  const Result<S, D> r = field(out.tool);
  out.status = r.status;
  if (!r.ok()) return out;
  out.task_velocity = r.velocity;
  Vector<S, N> qdot;
  out.dls = joint_velocities(chain, q, frames, r.velocity, cfg.dls, &qdot);
  out.status |= out.dls.status;
  if (!out.dls.ok()) return out;
  if (out.dls.frozen != 0) out.status |= kInfoJointHeld;
  if (out.dls.scale < S(1)) out.status |= kInfoJointSpeedScaled;
  if (cfg.lookahead_s > S(0)) {
    // Only the sign matters here: pairs whose bound shows them clear are not sampled.
    const Vector<S, N> ahead = q + qdot * cfg.lookahead_s;
    const S c = link_clearance_or_bound(chain, chain_frames(chain, ahead), obstacles);
    if (!(c >= S(0))) {
      out.status |= math::isfinite(c) ? kFaultLinkCollision : kFaultNonFiniteResult;
      return out;
    }
  }
  out.qdot = qdot;
  return out;
}

}  // namespace roam

#endif  // ROAM_ARM_CONTROLLER_HPP_INCLUDED
