#include "roam_schema/robot_io.hpp"

#include <cmath>
#include <roam/pose.hpp>
#include <string>

#include "json_input.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"

namespace roam_host {

namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// A finite number with |x| <= bound; `unit` follows the bound in the message.
double read_bounded(const JsonNode& node, double bound, const char* unit) {
  const double v = node.number();
  if (!(std::abs(v) <= bound)) {
    node.fail("must be within ±" + format_number(bound) + " " + unit + " (got " +
              format_number(v) + ")");
  }
  return v;
}

double read_length(const JsonNode& node) { return read_bounded(node, kMaxRobotLength_m, "m"); }
double read_angle(const JsonNode& node) { return read_bounded(node, kTwoPi, "rad"); }

// A length >= 0 (radii, the tool's extra length).
double read_non_negative_length(const JsonNode& node) {
  const double v = read_length(node);
  if (!(v >= 0.0)) node.fail("must be >= 0 (got " + format_number(v) + ")");
  return v;
}

// A joint coordinate: rad within ±4π (revolute) or m within ±100 (prismatic).
double read_joint_coordinate(const JsonNode& node, roam::JointType type) {
  return type == roam::JointType::revolute ? read_bounded(node, kMaxRobotRevolute_rad, "rad")
                                           : read_length(node);
}

roam::Vector<double, 3> read_point_3d(const JsonNode& node) {
  roam::Vector<double, 3> v;
  read_numbers(node, v.data(), 3, "x, y, z");
  for (int i = 0; i < 3; ++i) (void)read_length(node.element(static_cast<std::size_t>(i)));
  return v;
}

roam::Vector<double, 3> read_point_2d(const JsonNode& node) {
  roam::Vector<double, 3> v = roam::Vector<double, 3>::Zero();
  read_numbers(node, v.data(), 2, "x and y");
  for (int i = 0; i < 2; ++i) (void)read_length(node.element(static_cast<std::size_t>(i)));
  return v;
}

std::string read_name(const JsonNode& node) {
  const std::string name = node.string();
  if (name.empty()) node.fail("must not be empty");
  return name;
}

RobotKind read_kind(const JsonNode& node) {
  const std::string kind = node.string();
  if (kind == "serial") return RobotKind::serial;
  if (kind == "planar") return RobotKind::planar;
  node.fail("unknown kind \"" + kind + "\" (known: serial, planar)");
}

RobotJointLimits read_limits(const JsonNode& node, roam::JointType type) {
  node.expect_object_with_keys({"min", "max", "velocity"});
  RobotJointLimits limits;
  limits.min = read_joint_coordinate(node.member("min"), type);
  const JsonNode max = node.member("max");
  limits.max = read_joint_coordinate(max, type);
  if (!(limits.max > limits.min)) {
    max.fail("must be > limits.min (got " + format_number(limits.max) +
             " <= " + format_number(limits.min) + ")");
  }
  const JsonNode velocity = node.member("velocity");
  limits.velocity = read_positive(velocity);
  if (!(limits.velocity <= kMaxRobotSpeed)) {
    velocity.fail("must be <= " + format_number(kMaxRobotSpeed) + " " + joint_unit(type) +
                  "/s (got " + format_number(limits.velocity) + ")");
  }
  return limits;
}

RobotJoint read_joint(const JsonNode& node, RobotKind kind) {
  if (kind == RobotKind::serial) {
    node.expect_object_with_keys({"name", "type", "a", "alpha", "d", "theta", "limits",
                                  "link_radius"});
  } else {
    node.expect_object_with_keys({"name", "type", "length", "limits", "link_radius"});
  }
  RobotJoint joint;
  joint.name = read_name(node.member("name"));
  const JsonNode type = node.member("type");
  const std::string type_name = type.string();
  if (type_name == "revolute") {
    joint.type = roam::JointType::revolute;
  } else if (type_name == "prismatic" && kind == RobotKind::serial) {
    joint.type = roam::JointType::prismatic;
  } else if (type_name == "prismatic") {
    type.fail("a planar robot has revolute joints only (got \"prismatic\")");
  } else {
    type.fail("unknown joint type \"" + type_name + "\" (known: revolute, prismatic)");
  }
  if (kind == RobotKind::serial) {
    joint.a_m = read_length(node.member("a"));
    joint.alpha_rad = read_angle(node.member("alpha"));
    joint.d_m = read_length(node.member("d"));
    joint.theta_rad = read_angle(node.member("theta"));
  } else {
    const JsonNode length = node.member("length");
    joint.length_m = read_length(length);
    if (!(joint.length_m > 0.0)) {
      length.fail("must be > 0 (got " + format_number(joint.length_m) + ")");
    }
  }
  joint.limits = read_limits(node.member("limits"), joint.type);
  if (auto radius = node.optional_member("link_radius")) {
    joint.link_radius_m = read_non_negative_length(*radius);
  }
  return joint;
}

void read_base(const JsonNode& node, Robot* robot) {
  if (robot->kind == RobotKind::serial) {
    node.expect_object_with_keys({"position", "rotation"});
    if (auto position = node.optional_member("position")) {
      robot->base_position_m = read_point_3d(*position);
    }
    if (auto rotation = node.optional_member("rotation")) {
      const UnitQuaternion q = read_unit_quaternion(*rotation);
      robot->base_rotation = roam::rotation_from_quaternion(q.w, q.x, q.y, q.z);
    }
  } else {
    node.expect_object_with_keys({"position", "angle"});
    if (auto position = node.optional_member("position")) {
      robot->base_position_m = read_point_2d(*position);
    }
    if (auto angle = node.optional_member("angle")) robot->base_angle_rad = read_angle(*angle);
  }
}

RobotDrive read_drive(const JsonNode& node, const RobotJoint& joint) {
  node.expect_object_with_keys({"joint", "node", "turns_per_unit", "zero_offset"});
  RobotDrive drive;
  const JsonNode joint_name = node.member("joint");
  drive.joint = joint_name.string();
  if (drive.joint != joint.name) {
    joint_name.fail("must be \"" + joint.name + "\": drives are listed in joint order (got \"" +
                    drive.joint + "\")");
  }
  const JsonNode id = node.member("node");
  const long long n = id.integer();
  if (n < 0 || n > kMaxRobotNode) {
    id.fail("must be a node ID 0.." + std::to_string(kMaxRobotNode) + " (got " +
            std::to_string(n) + ")");
  }
  drive.node = static_cast<int>(n);
  const JsonNode turns = node.member("turns_per_unit");
  drive.turns_per_unit = turns.number();
  const double magnitude = std::abs(drive.turns_per_unit);
  if (!(magnitude >= kMinTurnsPerUnit && magnitude <= kMaxTurnsPerUnit)) {
    turns.fail("must have a magnitude in [" + format_number(kMinTurnsPerUnit) + ", " +
               format_number(kMaxTurnsPerUnit) + "] motor turns per " + joint_unit(joint.type) +
               " (got " + format_number(drive.turns_per_unit) + ")");
  }
  if (auto offset = node.optional_member("zero_offset")) {
    drive.zero_offset = read_joint_coordinate(*offset, joint.type);
  }
  return drive;
}

}  // namespace

Robot parse_robot(std::string_view text, const std::string& source) {
  const nlohmann::json document = parse_json_document(text, source);
  const JsonNode root(document, "", source);
  // The kind decides which keys exist, so it is read before the key check.
  Robot robot;
  robot.source = source;
  robot.kind = read_kind(root.member("kind"));
  if (robot.kind == RobotKind::serial) {
    root.expect_object_with_keys({"name", "description", "kind", "task_dimension", "joints",
                                  "tool", "tool_radius", "base", "drives"});
  } else {
    root.expect_object_with_keys({"name", "description", "kind", "task_dimension", "joints",
                                  "tool_length", "base", "drives"});
  }
  robot.name = read_name(root.member("name"));
  if (auto description = root.optional_member("description")) {
    robot.description = description->string();
  }

  const JsonNode dimension = root.member("task_dimension");
  const long long d = dimension.integer();
  const int expected = robot.kind == RobotKind::serial ? 3 : 2;
  if (d != expected) {
    dimension.fail("must be " + std::to_string(expected) + " for a " + kind_name(robot.kind) +
                   " robot (got " + std::to_string(d) + ")");
  }
  robot.task_dimension = expected;

  const JsonNode joints = root.member("joints");
  const std::size_t count = joints.array_size();
  if (count < 1 || count > static_cast<std::size_t>(kMaxRobotJoints)) {
    joints.fail("must have 1 to " + std::to_string(kMaxRobotJoints) + " joints (got " +
                std::to_string(count) + ")");
  }
  for (std::size_t k = 0; k < count; ++k) {
    const JsonNode element = joints.element(k);
    RobotJoint joint = read_joint(element, robot.kind);
    for (std::size_t i = 0; i < k; ++i) {
      if (robot.joints[i].name == joint.name) {
        element.member("name").fail("\"" + joint.name + "\" is also joints[" + std::to_string(i) +
                                    "]'s name");
      }
    }
    robot.joints.push_back(std::move(joint));
  }

  if (robot.kind == RobotKind::serial) {
    if (auto tool = root.optional_member("tool")) robot.tool_m = read_point_3d(*tool);
    if (auto radius = root.optional_member("tool_radius")) {
      robot.tool_radius_m = read_non_negative_length(*radius);
    }
  } else if (auto length = root.optional_member("tool_length")) {
    robot.tool_length_m = read_non_negative_length(*length);
  }
  if (auto base = root.optional_member("base")) read_base(*base, &robot);

  const JsonNode drives = root.member("drives");
  const std::size_t drive_count = drives.array_size();
  if (drive_count != count) {
    drives.fail("must have one drive per joint, " + std::to_string(count) + " (got " +
                std::to_string(drive_count) + ")");
  }
  for (std::size_t k = 0; k < count; ++k) {
    const JsonNode element = drives.element(k);
    RobotDrive drive = read_drive(element, robot.joints[k]);
    for (std::size_t i = 0; i < k; ++i) {
      if (robot.drives[i].node == drive.node) {
        element.member("node").fail("node " + std::to_string(drive.node) +
                                    " is also drives[" + std::to_string(i) + "]'s");
      }
    }
    robot.drives.push_back(std::move(drive));
  }
  return robot;
}

Robot load_robot(const std::filesystem::path& file) {
  return parse_robot(read_text_file(file), file.string());
}

void check_drive_nodes(const Robot& robot, int lo, int hi, const std::string& protocol) {
  for (std::size_t k = 0; k < robot.drives.size(); ++k) {
    const int node = robot.drives[k].node;
    if (node < lo || node > hi) {
      throw InputError(robot.source + ": drives[" + std::to_string(k) + "].node: " +
                       std::to_string(node) + " is outside " + std::to_string(lo) + ".." +
                       std::to_string(hi) + " of " + protocol);
    }
  }
}

const char* kind_name(RobotKind kind) { return kind == RobotKind::planar ? "planar" : "serial"; }

const char* joint_type_name(roam::JointType type) {
  return type == roam::JointType::prismatic ? "prismatic" : "revolute";
}

const char* joint_unit(roam::JointType type) {
  return type == roam::JointType::prismatic ? "m" : "rad";
}

namespace detail {
void throw_chain_mismatch(const Robot& robot, RobotKind kind, int joints) {
  throw InputError(robot.source + ": is a " + kind_name(robot.kind) + " robot with " +
                   std::to_string(robot.joint_count()) + " joints, not a " + kind_name(kind) +
                   " chain of " + std::to_string(joints));
}
void throw_bad_joint_count(const Robot& robot) {
  throw InputError(robot.source + ": has " + std::to_string(robot.joint_count()) +
                   " joints (a chain has 1 to " + std::to_string(kMaxRobotJoints) + ")");
}
}  // namespace detail

}  // namespace roam_host
