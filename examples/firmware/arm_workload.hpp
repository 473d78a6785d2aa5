// arm_workload.hpp — the firmware's arm workload, shared with the host check
// (tests/target/target_check.cpp) so that both run exactly the same cycle: a planar 3-link arm
// (the arm of examples/robots/planar_3link.json: links 0.4, 0.3, 0.2 m, limits ±150°, 2, 2 and
// 3 rad/s, link radii 0.03, 0.025, 0.02 m) whose tool point follows the firmware's learned model
// with its two obstacles: one roam::arm_step (FK → field at the tool → DLS → link check) per
// 1 kHz cycle.
//
// Coordinates. The learned model and its obstacles live in the units of the LASA demonstrations
// (the Angle path runs 45 of them, from (−25, 37) to the attractor at the origin); the arm works
// in metres. The field is evaluated in the model's own coordinates — the tool point mapped in,
// the velocity mapped back:
//   x_model = (x_arm − model_origin) / metres_per_unit,   v_arm = metres_per_unit · v_model,
// with 1/64 m per unit (a power of two: exact in float and Q16.16; the path becomes 0.7 m long)
// and the model's attractor at (−0.32, −0.16) m from the base. The base then sits to the right
// of the path, whose obstacles lie on its left: the links reach the tool from the side away
// from them. The link check needs the obstacles in metres; the same map turns the loaded
// obstacles into Arm::obstacles once at start-up.
//
// The tool point carries a link of radius 0.02 m, and ROAM lets the tool graze an obstacle
// (Γ → 1): so the field avoids the obstacles grown by tool_clearance_m (Arm::field_obstacles),
// else the tool's own link would touch every obstacle it passes (a link-collision fault).
#ifndef ROAM_FIRMWARE_ARM_WORKLOAD_HPP
#define ROAM_FIRMWARE_ARM_WORKLOAD_HPP

#include <roam/arm_controller.hpp>
#include <roam/roam.hpp>

namespace arm_workload {

template <typename S>
using V2 = roam::Vector<S, 2>;
template <typename S>
using Q = roam::Vector<S, 3>;

/// The control period (s): 1 kHz.
template <typename S>
S period_s() {
  return S(0.001);
}
/// Metres per model unit, and where the model's origin (its attractor) sits in the arm's frame.
template <typename S>
S metres_per_unit() {
  return S(1.0 / 64.0);
}
template <typename S>
V2<S> model_origin_m() {
  return V2<S>(S(-0.32), S(-0.16));
}
/// Where the start's inverse kinematics begins (rad): elbow up, so the links stay on the
/// base's side of the path.
template <typename S>
Q<S> ik_seed() {
  return Q<S>(S(-0.5), S(1.5), S(1.0));
}

template <typename S>
V2<S> to_arm(const V2<S>& x_model) {
  return model_origin_m<S>() + metres_per_unit<S>() * x_model;
}
template <typename S>
V2<S> to_model(const V2<S>& x_arm) {
  return (x_arm - model_origin_m<S>()) * S(64);
}

/// A normalized point of a learned model (its attractor, a cluster center) in model units.
template <typename S>
V2<S> physical(const roam::LearnedModel<S, 2>& m, const S* normalized) {
  return V2<S>(m.position_mean[0] + m.position_scale[0] * normalized[0],
               m.position_mean[1] + m.position_scale[1] * normalized[1]);
}

/// The center of the model's region farthest from its attractor: where the firmware's model
/// rollout starts, and the arm's.
template <typename S>
V2<S> farthest_center(const roam::LearnedModel<S, 2>& m) {
  const V2<S> attractor = physical(m, m.attractor);
  int far = 0;
  S far_d = S(0);
  for (int k = 0; k < m.cluster_count; ++k) {
    const S d = (physical(m, m.centers + 2 * k) - attractor).norm();
    if (d > far_d) {
      far_d = d;
      far = k;
    }
  }
  return physical(m, m.centers + 2 * far);
}

/// How much farther than their own margins the tool keeps from the obstacles (m): the tool
/// link's radius, half its sample spacing in roam::link_clearance, and 5 mm to spare.
template <typename S>
S tool_clearance_m(const roam::PlanarChain<S, 3>& c) {
  return c.link_radius[2] + c.lengths[2] / S(2 * (roam::kLinkSamples - 1)) + S(0.005);
}

template <typename S, int N>
struct Arm {
  roam::PlanarChain<S, 3> chain;
  roam::ArmConfig<S, 2> config;
  roam::ObstacleSet<S, 2, N> field_obstacles;  ///< what the tool avoids: model units, margins grown
  roam::ObstacleSet<S, 2, N> obstacles;        ///< what the links are checked against: metres
};

/// The arm, its cycle's settings and both obstacle sets, from the model's obstacles and the
/// model's attractor (model units).
template <typename S, int N>
void make_arm(const roam::ObstacleSet<S, 2, N>& model_obstacles, const V2<S>& attractor_model, Arm<S, N>* arm) {
  roam::PlanarChain<S, 3>& c = arm->chain;
  c.lengths = Q<S>(S(0.4), S(0.3), S(0.2));
  const S limit = S(2.6179938779914944);  // 150°
  c.limits.q_min = Q<S>::Constant(-limit);
  c.limits.q_max = Q<S>::Constant(limit);
  c.limits.qdot_max = Q<S>(S(2), S(2), S(3));
  c.link_radius[0] = S(0.03);
  c.link_radius[1] = S(0.025);
  c.link_radius[2] = S(0.02);
  roam::ArmConfig<S, 2>& cfg = arm->config;
  cfg.attractor = to_arm(attractor_model);
  cfg.goal_tolerance = metres_per_unit<S>();  // one model unit, as the firmware's model rollout
  cfg.lookahead_s = S(0.02);                  // 20 cycles: ~1 cm at the path's 0.5 m/s
  cfg.dls.horizon_s = period_s<S>();          // no joint overshoots a limit within a cycle
  arm->field_obstacles.clear();
  arm->obstacles.clear();
  const S grow = tool_clearance_m(c) / metres_per_unit<S>();
  for (int i = 0; i < model_obstacles.size(); ++i) {
    roam::Obstacle<S, 2> o = model_obstacles[i];
    roam::Obstacle<S, 2> grown = o;
    grown.margin += grow;
    arm->field_obstacles.push_back(grown);
    o.center = to_arm(o.center);
    o.semi_axes *= metres_per_unit<S>();
    o.margin *= metres_per_unit<S>();
    o.reference_point *= metres_per_unit<S>();
    o.velocity *= metres_per_unit<S>();
    arm->obstacles.push_back(o);
  }
}

/// The field at the tool point: the learned model with ROAM around the grown obstacles.
template <typename S, int N>
roam::Result<S, 2> field(const Arm<S, N>& arm, const roam::LearnedModel<S, 2>& model, const roam::RoamParams<S>& roam,
                         const V2<S>& x_arm) {
  roam::Result<S, 2> r = roam::evaluate<N>(model, arm.field_obstacles.view(), roam, to_model(x_arm));
  r.velocity *= metres_per_unit<S>();
  return r;
}

/// One control cycle at joint positions q.
template <typename S, int N>
roam::ArmStep<S, 2, 3> step(const Arm<S, N>& arm, const roam::LearnedModel<S, 2>& model, const roam::RoamParams<S>& roam,
                            const Q<S>& q) {
  return roam::arm_step(arm.chain, arm.config, arm.obstacles.view(),
                        [&](const V2<S>& x) { return field(arm, model, roam, x); }, q);
}

}  // namespace arm_workload

#endif  // ROAM_FIRMWARE_ARM_WORKLOAD_HPP
