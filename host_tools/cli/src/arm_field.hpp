// arm_field.hpp — `roam stream --robot`'s field: the streamer works in joint space (one drive
// per joint), this maps joint positions to joint velocities through roam::arm_step (FK → the
// task-space field at the tool point → DLS with the limits → link check) and answers the
// streamer with a FieldVerdict: the goal (tool at the attractor) and the arm's faults
// (link-collision, joint-limit) decided in task space.
#ifndef ROAM_CLI_ARM_FIELD_HPP_INCLUDED
#define ROAM_CLI_ARM_FIELD_HPP_INCLUDED

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <roam/roam.hpp>

#include "roam/port/drive.hpp"
#include "roam/port/streamer.hpp"

namespace roam_cli {

/// The type-erased joint-space field the streamer calls (one Streamer instance per joint
/// count, whatever the chain and the task field).
struct JointField {
  void* context = nullptr;
  roam::port::FieldVerdict (*fn)(void*, const double* q, double* qdot) = nullptr;
  roam::port::FieldVerdict operator()(const double* q, double* qdot) const { return fn(context, q, qdot); }
};

/// What the stream reports of an arm after the run (and writes in its log).
struct ArmReport {
  int task_dimension = 0;
  std::vector<double> attractor;
  std::function<void(const double* q, double* tool)> tool;  ///< FK
  std::function<std::string()> summary;                     ///< one line of counters
};

/// How far the tool must keep from an obstacle so that its own link passes the link check: the
/// radius of the links that end at the tool point, plus half their sample spacing (the check's
/// allowance between samples, joint_velocity_solver.hpp), at mid-range joint positions. The
/// stream grows the obstacles the field avoids by this (+ kToolSlack_m); the links are checked
/// against the obstacles as they are.
constexpr double kToolSlack_m = 0.005;
template <typename Chain>
double tool_link_allowance_m(const Chain& chain) {
  constexpr int N = Chain::kJoints;
  const roam::Vector<double, N> q = (chain.limits.q_min + chain.limits.q_max) / 2.0;
  roam::Vector<double, Chain::kTaskDim> origins[Chain::kOrigins];
  const int n = roam::joint_origins(chain, q, origins);
  double allowance = 0.0;
  // The last link, and the ones before it while the links after them have no length (a tool
  // point on the last frame's origin makes the last link a point).
  for (int k = n - 2; k >= 0; --k) {
    const double length = (origins[k + 1] - origins[k]).norm();
    allowance = std::fmax(allowance, roam::link_radius(chain, k) + length / (2.0 * (roam::kLinkSamples - 1)));
    if (length > 1e-9) break;
  }
  return allowance;
}

/// roam::arm_step as a streamer field. Owns a copy of the chain; `task` evaluates the scene or
/// the learned model at a tool position; `obstacles` are what the links are checked against.
template <typename Chain>
class ArmField {
 public:
  static constexpr int D = Chain::kTaskDim;
  static constexpr int N = Chain::kJoints;
  using Task = std::function<roam::Result<double, D>(const roam::Vector<double, D>&)>;

  ArmField(const Chain& chain, const roam::ArmConfig<double, D>& cfg, roam::ObstacleView<double, D> obstacles,
           Task task)
      : chain_(chain), cfg_(cfg), obstacles_(obstacles), task_(std::move(task)) {}

  roam::port::FieldVerdict operator()(const double* q, double* qdot) {
    const roam::Vector<double, N> qv = Eigen::Map<const roam::Vector<double, N>>(q);
    const roam::ArmStep<double, D, N> s = roam::arm_step(chain_, cfg_, obstacles_, task_, qv);
    ++cycles_;
    roam::port::FieldVerdict v;
    for (int k = 0; k < N; ++k) qdot[k] = s.qdot[k];
    if (s.goal) {
      v.goal = true;
      return v;
    }
    if (!s.ok()) {
      v.fault = (s.status & roam::kFaultLinkCollision) ? roam::port::kDriveFaultLinkCollision
                : (s.status & roam::kFaultJointLimit)  ? roam::port::kDriveFaultJointLimit
                                                       : roam::port::kDriveFaultNonFinite;
      if (v.fault == roam::port::kDriveFaultLinkCollision) ++link_collisions_;
      return v;
    }
    if (s.status & roam::kInfoJointHeld) ++held_;
    if (s.status & roam::kInfoJointSpeedScaled) ++scaled_;
    if (s.clearance < least_clearance_m_) least_clearance_m_ = s.clearance;
    if (s.dls.damping > 0.0) ++damped_;
    return v;
  }

  JointField erased() {
    return JointField{this, [](void* c, const double* q, double* qdot) { return (*static_cast<ArmField*>(c))(q, qdot); }};
  }

  ArmReport report(const std::vector<double>& attractor) const {
    ArmReport r;
    r.task_dimension = D;
    r.attractor = attractor;
    r.tool = [chain = chain_](const double* q, double* tool) {
      const roam::Vector<double, D> x = roam::tool_position(chain, roam::Vector<double, N>(Eigen::Map<const roam::Vector<double, N>>(q)));
      for (int i = 0; i < D; ++i) tool[i] = x[i];
    };
    r.summary = [this] {
      std::ostringstream m;
      m << "arm: " << cycles_ << " cycles; joints held at a limit in " << held_ << ", speeds scaled in " << scaled_
        << ", damped (near a singularity) in " << damped_ << "; least link clearance ";
      if (least_clearance_m_ == std::numeric_limits<double>::max()) m << "- (no obstacles)";
      else m << least_clearance_m_ << " m";
      m << "; link-collision stops " << link_collisions_;
      return m.str();
    };
    return r;
  }

 private:
  Chain chain_;
  roam::ArmConfig<double, D> cfg_;
  roam::ObstacleView<double, D> obstacles_;
  Task task_;
  std::uint64_t cycles_ = 0, held_ = 0, scaled_ = 0, damped_ = 0, link_collisions_ = 0;
  double least_clearance_m_ = std::numeric_limits<double>::max();
};

}  // namespace roam_cli

#endif  // ROAM_CLI_ARM_FIELD_HPP_INCLUDED
