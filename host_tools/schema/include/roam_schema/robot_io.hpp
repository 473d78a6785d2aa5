// roam_schema/robot_io.hpp — robot description files (JSON, written by hand): the arm's joints,
// limits, link radii, base pose and which drive moves which joint; and the core's kinematic
// chains (roam/kinematic_chain.hpp) made from them. Full format and examples: docs/robots.md.
//
// Format (keys not listed are errors; lengths in m, angles in rad):
//   name            string, not empty                                               (required)
//   description     string: where the numbers come from (JSON has no comments)       = ""
//   kind            "serial": 3D chain from a standard Denavit–Hartenberg table,
//                   frame k from frame k−1 by Rz(θ) Tz(d) Tx(a) Rx(α)
//                   "planar": revolute joints about z in the x-y plane               (required)
//   task_dimension  3 for serial, 2 for planar (must match kind)                    (required)
//   joints          [1 to 7 × {                                                     (required)
//                     name: string, not empty, unique                               (required)
//                     type: "revolute" | "prismatic" (planar: revolute only)        (required)
//                     serial: a, alpha, d, theta — the DH row; q adds to θ
//                             (revolute) or to d (prismatic)                     (required each)
//                     planar: length > 0                                            (required)
//                     limits: {min < max, velocity > 0}: rad or m, rad/s or m/s     (required)
//                     link_radius: ≥ 0 = 0, the link from this joint's origin to the next}]
//   tool            serial only: [x, y, z] in the last frame                   = [0, 0, 0]
//   tool_radius     serial only: ≥ 0, the segment last frame's origin → tool          = 0
//   tool_length     planar only: ≥ 0, added to the last link (the tool is its end)    = 0
//   base            serial: {position: [x, y, z] = 0, rotation: {w, x, y, z} unit quaternion
//                   = identity}; planar: {position: [x, y] = 0, angle: rad = 0}   = identity
//   drives          [one per joint, in joint order: {                               (required)
//                     joint: that joint's name                                      (required)
//                     node: integer 0..127, unique                                  (required)
//                     turns_per_unit: motor turns per rad (revolute) or per m
//                       (prismatic), |·| in [1e-6, 1e6]; the sign is the direction  (required)
//                     zero_offset: the joint coordinate at 0 motor turns            = 0}]
// Bounds, so that every number is one a real arm has and fits the core's scalars:
//   lengths, positions, radii and prismatic coordinates |x| ≤ 100 m (kMaxRobotLength_m): the
//   core's Q16.16 chains hold ±100 m (kinematic_chain.hpp) — their sums and the Jacobian's
//   products of lengths stay far inside Q16.16's ±32768; DH angles and the base angle |x| ≤ 2π;
//   revolute limits and zero offsets |q| ≤ 4π (two turns either way); joint speeds ≤ 100 rad/s
//   or m/s.
// The drive protocol is chosen on the command line, not here, so `node` is checked against
// the widest range (0..127: ODrive takes 0..63, CiA 402 1..127); a command that knows the
// protocol calls check_drive_nodes. Every error is an InputError `file: json.path: what`, e.g.
//   arm.json: joints[2].limits.max: must be > limits.min (got -1 <= 0.5)
#ifndef ROAM_SCHEMA_ROBOT_IO_HPP_INCLUDED
#define ROAM_SCHEMA_ROBOT_IO_HPP_INCLUDED

#include <filesystem>
#include <roam/kinematic_chain.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "roam_schema/errors.hpp"

namespace roam_host {

inline constexpr int kMaxRobotJoints = roam::kMaxJoints;
inline constexpr double kMaxRobotLength_m = 100.0;
inline constexpr double kMaxRobotRevolute_rad = 4.0 * 3.14159265358979323846;
inline constexpr double kMaxRobotSpeed = 100.0;  ///< rad/s or m/s
inline constexpr double kMinTurnsPerUnit = 1e-6;
inline constexpr double kMaxTurnsPerUnit = 1e6;
inline constexpr int kMaxRobotNode = 127;

enum class RobotKind { serial, planar };

struct RobotJointLimits {
  double min = 0.0;       ///< rad or m
  double max = 0.0;       ///< rad or m, > min
  double velocity = 0.0;  ///< rad/s or m/s, > 0
};

struct RobotJoint {
  std::string name;
  roam::JointType type = roam::JointType::revolute;
  double a_m = 0.0, alpha_rad = 0.0, d_m = 0.0, theta_rad = 0.0;  ///< serial: the DH row
  double length_m = 0.0;                                          ///< planar
  RobotJointLimits limits;
  double link_radius_m = 0.0;
};

/// Joint k's drive: joint coordinate q = zero_offset + motor_turns / turns_per_unit.
struct RobotDrive {
  std::string joint;
  int node = 0;
  double turns_per_unit = 1.0;  ///< motor turns per rad or per m; the sign is the direction
  double zero_offset = 0.0;     ///< rad or m
};

struct Robot {
  std::string source;  ///< the file as given, for messages
  std::string name;
  std::string description;
  RobotKind kind = RobotKind::serial;
  int task_dimension = 3;
  std::vector<RobotJoint> joints;
  std::vector<RobotDrive> drives;  ///< drives[k] moves joints[k]
  // serial
  roam::Vector<double, 3> tool_m = roam::Vector<double, 3>::Zero();  ///< in the last frame
  double tool_radius_m = 0.0;
  roam::Vector<double, 3> base_position_m = roam::Vector<double, 3>::Zero();  ///< planar: z = 0
  roam::Matrix<double, 3> base_rotation = roam::Matrix<double, 3>::Identity();
  // planar
  double tool_length_m = 0.0;
  double base_angle_rad = 0.0;

  int joint_count() const { return static_cast<int>(joints.size()); }
};

/// Reads and validates `file`; messages name the file as given.
Robot load_robot(const std::filesystem::path& file);
/// Same, from text; `source` names it in messages.
Robot parse_robot(std::string_view text, const std::string& source);

/// InputError `file: drives[k].node: N is outside LO..HI of PROTOCOL` unless every node is in
/// [lo, hi] (ODrive 0..63, CiA 402 1..127).
void check_drive_nodes(const Robot& robot, int lo, int hi, const std::string& protocol);

const char* kind_name(RobotKind kind);
const char* joint_type_name(roam::JointType type);
/// "rad" or "m": the unit of a joint's coordinate.
const char* joint_unit(roam::JointType type);

// ---- drive coordinates ----------------------------------------------------------------------

inline double joint_position_from_turns(const RobotDrive& drive, double motor_turns) {
  return drive.zero_offset + motor_turns / drive.turns_per_unit;
}
inline double turns_from_joint_position(const RobotDrive& drive, double q) {
  return (q - drive.zero_offset) * drive.turns_per_unit;
}
/// rad/s or m/s → motor turns/s.
inline double turns_per_s_from_joint_velocity(const RobotDrive& drive, double qdot) {
  return qdot * drive.turns_per_unit;
}

// ---- the core's chains ----------------------------------------------------------------------

namespace detail {
[[noreturn]] void throw_chain_mismatch(const Robot& robot, RobotKind kind, int joints);
[[noreturn]] void throw_bad_joint_count(const Robot& robot);

template <int N>
roam::JointLimits<double, N> chain_limits(const Robot& robot) {
  roam::JointLimits<double, N> limits;
  for (int k = 0; k < N; ++k) {
    const RobotJointLimits& l = robot.joints[static_cast<std::size_t>(k)].limits;
    limits.q_min[k] = l.min;
    limits.q_max[k] = l.max;
    limits.qdot_max[k] = l.velocity;
  }
  return limits;
}
}  // namespace detail

/// The serial chain of a `kind: "serial"` robot with N joints (else an InputError naming the
/// file). Link radius k is joint k's; link N (last origin → tool) is tool_radius.
template <int N>
roam::SerialChain<double, N> to_serial_chain(const Robot& robot) {
  if (robot.kind != RobotKind::serial || robot.joint_count() != N) {
    detail::throw_chain_mismatch(robot, RobotKind::serial, N);
  }
  roam::SerialChain<double, N> chain;
  for (int k = 0; k < N; ++k) {
    const RobotJoint& j = robot.joints[static_cast<std::size_t>(k)];
    chain.joints[k].type = j.type;
    chain.joints[k].a = j.a_m;
    chain.joints[k].alpha = j.alpha_rad;
    chain.joints[k].d = j.d_m;
    chain.joints[k].theta = j.theta_rad;
    chain.link_radius[k] = j.link_radius_m;
  }
  chain.link_radius[N] = robot.tool_radius_m;
  chain.limits = detail::chain_limits<N>(robot);
  chain.base_rotation = robot.base_rotation;
  chain.base_position = robot.base_position_m;
  chain.tool = robot.tool_m;
  return chain;
}

/// The planar chain of a `kind: "planar"` robot with N joints (else an InputError naming the
/// file); tool_length is added to the last link.
template <int N>
roam::PlanarChain<double, N> to_planar_chain(const Robot& robot) {
  if (robot.kind != RobotKind::planar || robot.joint_count() != N) {
    detail::throw_chain_mismatch(robot, RobotKind::planar, N);
  }
  roam::PlanarChain<double, N> chain;
  for (int k = 0; k < N; ++k) {
    const RobotJoint& j = robot.joints[static_cast<std::size_t>(k)];
    chain.lengths[k] = j.length_m;
    chain.link_radius[k] = j.link_radius_m;
  }
  chain.lengths[N - 1] += robot.tool_length_m;
  chain.limits = detail::chain_limits<N>(robot);
  chain.base_position = robot.base_position_m.head<2>();
  chain.base_angle = robot.base_angle_rad;
  return chain;
}

namespace detail {
template <int N, typename F>
decltype(auto) visit_chain_from(const Robot& robot, F& f) {
  if constexpr (N < kMaxRobotJoints) {
    if (robot.joint_count() != N) return visit_chain_from<N + 1>(robot, f);
  }
  if (robot.joint_count() != N) throw_bad_joint_count(robot);  // a Robot not from a file
  if (robot.kind == RobotKind::planar) return f(to_planar_chain<N>(robot));
  return f(to_serial_chain<N>(robot));
}
}  // namespace detail

/// Calls `f` with the robot's chain, a roam::SerialChain<double, N> or a
/// roam::PlanarChain<double, N> (N = its joint count), and returns what `f` returns (which must
/// be the same type for every chain): one generic lambda serves every arm,
///   visit_chain(robot, [&](const auto& chain) { ... decltype(chain)::kTaskDim ... });
template <typename F>
decltype(auto) visit_chain(const Robot& robot, F&& f) {
  return detail::visit_chain_from<1>(robot, f);
}

}  // namespace roam_host

#endif  // ROAM_SCHEMA_ROBOT_IO_HPP_INCLUDED
