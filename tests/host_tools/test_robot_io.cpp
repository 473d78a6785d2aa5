// Robot files: every example loads; the chains made from them put the tool where the DH product
// worked by hand puts it; drive coordinates; and one bad document per mistake, each changed in
// one place from a valid one, with the JSON path the message must name.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "host_checks.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/robot_io.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using roam_host::Robot;
using roam_host::RobotKind;

namespace {

const fs::path kRobots = fs::path(ROAM_SOURCE_DIR) / "examples" / "robots";
constexpr double kPi = 3.14159265358979323846;

Robot load(const char* name) { return roam_host::load_robot(kRobots / name); }

template <int D>
void check_point(const roam::Vector<double, D>& got, const roam::Vector<double, D>& want) {
  CAPTURE(got.transpose());
  CAPTURE(want.transpose());
  CHECK((got - want).cwiseAbs().maxCoeff() <= 1e-12);
}

roam::Vector<double, 3> p3(double x, double y, double z) {
  return roam::Vector<double, 3>(x, y, z);
}
roam::Vector<double, 2> p2(double x, double y) { return roam::Vector<double, 2>(x, y); }

// The UR5's published standard DH lengths (m).
constexpr double kD1 = 0.089159, kA2 = -0.425, kA3 = -0.39225, kD4 = 0.10915, kD5 = 0.09465,
                 kD6 = 0.0823;

}  // namespace

TEST_CASE("every example robot loads") {
  int count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(kRobots)) {
    if (entry.path().extension() != ".json") continue;
    CAPTURE(entry.path().string());
    const Robot robot = roam_host::load_robot(entry.path());
    CHECK(robot.drives.size() == robot.joints.size());
    CHECK(robot.task_dimension == (robot.kind == RobotKind::planar ? 2 : 3));
    ++count;
  }
  CHECK(count == 4);

  const Robot ur5 = load("ur5.json");
  CHECK(ur5.name == "ur5");
  CHECK(ur5.kind == RobotKind::serial);
  REQUIRE(ur5.joint_count() == 6);
  CHECK(ur5.joints[1].a_m == kA2);
  CHECK(ur5.joints[4].alpha_rad == doctest::Approx(-kPi / 2));
  CHECK(ur5.joints[5].limits.velocity == 3.14);
  CHECK(roam_test::contains(ur5.description, "DH parameters for calculations of kinematics"));

  const Robot scara = load("scara.json");
  REQUIRE(scara.joint_count() == 4);
  CHECK(scara.joints[2].type == roam::JointType::prismatic);
  CHECK(scara.drives[3].turns_per_unit < 0);  // the roll's drive turns the other way

  const Robot arm = load("planar_3link.json");
  CHECK(arm.kind == RobotKind::planar);
  REQUIRE(arm.joint_count() == 3);
  CHECK(arm.joints[0].limits.min == doctest::Approx(-150 * kPi / 180));
  CHECK(arm.drives[2].node == 3);
}

TEST_CASE("UR5 at q = 0 and upright: tool and joint origins as the DH product by hand") {
  const roam::SerialChain<double, 6> ur5 = roam_host::to_serial_chain<6>(load("ur5.json"));
  // q = 0: the arm stretched along −x; frame 1 turns z to −y, so d4 and d6 go along −y, and
  // frame 4 turns it to −z, so d5 goes down.
  roam::Vector<double, 6> q = roam::Vector<double, 6>::Zero();
  check_point<3>(roam::tool_position(ur5, q), p3(kA2 + kA3, -(kD4 + kD6), kD1 - kD5));
  check_point<3>(roam::tool_position(ur5, q), p3(-0.81725, -0.19145, -0.005491));
  roam::Vector<double, 3> origins[8];
  REQUIRE(roam::joint_origins(ur5, q, origins) == 8);
  check_point<3>(origins[0], p3(0, 0, 0));
  check_point<3>(origins[1], p3(0, 0, kD1));
  check_point<3>(origins[2], p3(kA2, 0, kD1));
  check_point<3>(origins[3], p3(kA2 + kA3, 0, kD1));
  check_point<3>(origins[4], p3(kA2 + kA3, -kD4, kD1));
  check_point<3>(origins[5], p3(kA2 + kA3, -kD4, kD1 - kD5));
  check_point<3>(origins[6], p3(kA2 + kA3, -(kD4 + kD6), kD1 - kD5));
  check_point<3>(origins[7], origins[6]);  // the tool is the flange centre

  // q2 = −π/2: upper arm and forearm straight up (x2 = −z0, so a2 < 0 lifts); the wrist then
  // points d5 along −x.
  q[1] = -kPi / 2;
  check_point<3>(roam::tool_position(ur5, q), p3(-kD5, -(kD4 + kD6), kD1 - kA2 - kA3));
}

TEST_CASE("SCARA: the quill lowers the tool, the roll leaves it in place") {
  const roam::SerialChain<double, 4> scara = roam_host::to_serial_chain<4>(load("scara.json"));
  // Arms 0.325 + 0.275 along x at column height 0.4; z turned down by α2 = π; tool 0.05 below
  // the 0.05 flange.
  roam::Vector<double, 4> q = roam::Vector<double, 4>::Zero();
  check_point<3>(roam::tool_position(scara, q), p3(0.6, 0, 0.3));
  q << kPi / 2, 0, 0.1, 0;
  check_point<3>(roam::tool_position(scara, q), p3(0, 0.6, 0.2));
  q[3] = 1.0;
  check_point<3>(roam::tool_position(scara, q), p3(0, 0.6, 0.2));
  q << 0, kPi / 2, 0, 0;
  check_point<3>(roam::tool_position(scara, q), p3(0.325, 0.275, 0.3));
  CHECK(scara.joints[2].type == roam::JointType::prismatic);
  CHECK(scara.limits.q_max[2] == 0.2);
  CHECK(scara.link_radius[4] == 0.015);  // tool_radius: last origin → tool
  CHECK(scara.link_radius[0] == 0.06);
}

TEST_CASE("planar arms: tool and link ends") {
  const roam::PlanarChain<double, 3> arm = roam_host::to_planar_chain<3>(load("planar_3link.json"));
  check_point<2>(roam::tool_position(arm, roam::Vector<double, 3>::Zero()), p2(0.9, 0));
  const roam::Vector<double, 3> q(kPi / 2, -kPi / 2, -kPi / 2);
  roam::Vector<double, 2> origins[4];
  REQUIRE(roam::joint_origins(arm, q, origins) == 4);
  check_point<2>(origins[1], p2(0, 0.4));
  check_point<2>(origins[2], p2(0.3, 0.4));
  check_point<2>(origins[3], p2(0.3, 0.2));
  CHECK(arm.limits.q_min[1] == doctest::Approx(-150 * kPi / 180));
  CHECK(arm.limits.qdot_max[2] == 3.0);
  CHECK(arm.link_radius[2] == 0.02);

  const roam::PlanarChain<double, 2> two = roam_host::to_planar_chain<2>(load("planar_2link.json"));
  check_point<2>(roam::tool_position(two, roam::Vector<double, 2>(0, kPi / 2)), p2(0.4, 0.3));
}

TEST_CASE("base pose and tool offsets reach the chain") {
  const Robot planar = roam_host::parse_robot(R"({
      "name": "p", "kind": "planar", "task_dimension": 2,
      "joints": [{"name": "j", "type": "revolute", "length": 0.5,
                  "limits": {"min": -1, "max": 1, "velocity": 1}}],
      "tool_length": 0.25, "base": {"position": [1, 2], "angle": 1.5707963267948966},
      "drives": [{"joint": "j", "node": 0, "turns_per_unit": 1}]})",
                                              "p.json");
  const roam::PlanarChain<double, 1> p = roam_host::to_planar_chain<1>(planar);
  CHECK(p.lengths[0] == 0.75);  // tool_length adds to the last link
  check_point<2>(roam::tool_position(p, roam::Vector<double, 1>(0)), p2(1, 2.75));
  CHECK(p.link_radius[0] == 0.0);  // default

  // Base turned 90° about z (quaternion w = z = √½) and moved; tool 0.1 along z1.
  const Robot serial = roam_host::parse_robot(R"({
      "name": "s", "kind": "serial", "task_dimension": 3,
      "joints": [{"name": "j", "type": "revolute", "a": 1, "alpha": 0, "d": 0, "theta": 0,
                  "limits": {"min": -1, "max": 1, "velocity": 1}}],
      "tool": [0, 0, 0.1], "tool_radius": 0.5,
      "base": {"position": [1, 2, 3],
               "rotation": {"w": 0.7071067811865476, "x": 0, "y": 0, "z": 0.7071067811865476}},
      "drives": [{"joint": "j", "node": 127, "turns_per_unit": -1e6}]})",
                                              "s.json");
  const roam::SerialChain<double, 1> s = roam_host::to_serial_chain<1>(serial);
  check_point<3>(roam::tool_position(s, roam::Vector<double, 1>(0)), p3(1, 3, 3.1));
  check_point<3>(roam::tool_position(s, roam::Vector<double, 1>(kPi / 2)), p3(0, 2, 3.1));
  CHECK(s.link_radius[1] == 0.5);
}

TEST_CASE("visit_chain hands the generic lambda the chain of the file's kind and joint count") {
  struct Shape {
    int joints, task_dimension;
    double reach_m;
  };
  const auto shape = [](const Robot& robot) {
    return roam_host::visit_chain(robot, [](const auto& chain) {
      using Chain = std::decay_t<decltype(chain)>;
      const roam::Vector<double, Chain::kJoints> q = roam::Vector<double, Chain::kJoints>::Zero();
      return Shape{Chain::kJoints, Chain::kTaskDim, roam::tool_position(chain, q).norm()};
    });
  };
  const Shape ur5 = shape(load("ur5.json"));
  CHECK(ur5.joints == 6);
  CHECK(ur5.task_dimension == 3);
  CHECK(ur5.reach_m == doctest::Approx(p3(-0.81725, -0.19145, -0.005491).norm()));
  const Shape scara = shape(load("scara.json"));
  CHECK(scara.joints == 4);
  CHECK(scara.task_dimension == 3);
  const Shape arm = shape(load("planar_3link.json"));
  CHECK(arm.joints == 3);
  CHECK(arm.task_dimension == 2);
  CHECK(arm.reach_m == doctest::Approx(0.9));
  CHECK(shape(load("planar_2link.json")).joints == 2);

  Robot empty;  // not from a file: no joints
  empty.source = "built.json";
  CHECK(roam_test::error_of([&] { (void)shape(empty); }) ==
        "built.json: has 0 joints (a chain has 1 to 7)");
}

TEST_CASE("a chain of the wrong kind or joint count is an error naming the file") {
  const Robot arm = load("planar_3link.json");
  CHECK(roam_test::contains(roam_test::error_of([&] { (void)roam_host::to_serial_chain<3>(arm); }),
                            "planar_3link.json: is a planar robot with 3 joints, not a serial "
                            "chain of 3"));
  CHECK(roam_test::contains(roam_test::error_of([&] { (void)roam_host::to_planar_chain<2>(arm); }),
                            "is a planar robot with 3 joints, not a planar chain of 2"));
}

TEST_CASE("drive coordinates: q = zero_offset + turns / turns_per_unit, sign = direction") {
  roam_host::RobotDrive drive;
  drive.turns_per_unit = -16.0;  // reversed 16:1 per rad
  drive.zero_offset = 0.5;
  CHECK(roam_host::joint_position_from_turns(drive, 0.0) == 0.5);
  CHECK(roam_host::joint_position_from_turns(drive, -8.0) == 1.0);
  CHECK(roam_host::turns_from_joint_position(drive, 1.0) == -8.0);
  CHECK(roam_host::turns_per_s_from_joint_velocity(drive, 2.0) == -32.0);
  const double turns = roam_host::turns_from_joint_position(drive, 0.3);
  CHECK(roam_host::joint_position_from_turns(drive, turns) == doctest::Approx(0.3));
}

TEST_CASE("check_drive_nodes holds the file's nodes to a protocol's range") {
  Robot robot = load("planar_3link.json");  // nodes 1, 2, 3
  CHECK_NOTHROW(roam_host::check_drive_nodes(robot, 0, 63, "odrive"));
  CHECK_NOTHROW(roam_host::check_drive_nodes(robot, 1, 127, "cia402"));
  robot.drives[2].node = 64;
  CHECK(roam_test::contains(
      roam_test::error_of([&] { roam_host::check_drive_nodes(robot, 0, 63, "odrive"); }),
      "planar_3link.json: drives[2].node: 64 is outside 0..63 of odrive"));
  robot.drives[2].node = 0;
  CHECK(roam_test::contains(
      roam_test::error_of([&] { roam_host::check_drive_nodes(robot, 1, 127, "cia402"); }),
      "drives[2].node: 0 is outside 1..127 of cia402"));
}

TEST_CASE("a missing robot file is an error naming it") {
  CHECK(roam_test::contains(
      roam_test::error_of([] { (void)roam_host::load_robot("/nonexistent/arm.json"); }),
      "/nonexistent/arm.json: cannot open"));
}

// ---- bad documents ----------------------------------------------------------------------------

namespace {

const char* const kPlanar = R"({
  "name": "arm", "kind": "planar", "task_dimension": 2,
  "joints": [
    {"name": "a", "type": "revolute", "length": 0.4,
     "limits": {"min": -2, "max": 2, "velocity": 1}, "link_radius": 0.03},
    {"name": "b", "type": "revolute", "length": 0.3,
     "limits": {"min": -2, "max": 2, "velocity": 1}},
    {"name": "c", "type": "revolute", "length": 0.2,
     "limits": {"min": -2, "max": 2, "velocity": 1}}],
  "tool_length": 0.05, "base": {"position": [0, 0], "angle": 0},
  "drives": [{"joint": "a", "node": 1, "turns_per_unit": 1.5},
             {"joint": "b", "node": 2, "turns_per_unit": 1.5},
             {"joint": "c", "node": 3, "turns_per_unit": 1.5, "zero_offset": 0.1}]})";

const char* const kSerial = R"({
  "name": "arm", "kind": "serial", "task_dimension": 3,
  "joints": [
    {"name": "a", "type": "revolute", "a": 0, "alpha": 1.5707963267948966, "d": 0.1, "theta": 0,
     "limits": {"min": -3, "max": 3, "velocity": 2}},
    {"name": "b", "type": "prismatic", "a": 0.3, "alpha": 0, "d": 0, "theta": 0,
     "limits": {"min": 0, "max": 0.5, "velocity": 0.5}}],
  "tool": [0, 0, 0.1], "tool_radius": 0.02,
  "base": {"position": [0, 0, 0], "rotation": {"w": 1, "x": 0, "y": 0, "z": 0}},
  "drives": [{"joint": "a", "node": 1, "turns_per_unit": 10},
             {"joint": "b", "node": 2, "turns_per_unit": 50}]})";

// A valid document with one change: `pointer` (a JSON pointer) set to `value`, or removed when
// `value` is discarded.
struct BadRobot {
  const char* what;
  const char* base;
  const char* pointer;
  json value;
  std::string expected;  // the message starts with it
};

std::string changed(const BadRobot& bad) {
  json doc = json::parse(bad.base);
  const json::json_pointer pointer(bad.pointer);
  if (bad.value.is_discarded()) {
    json& parent = doc.at(pointer.parent_pointer());
    if (parent.is_array()) {
      parent.erase(std::stoul(pointer.back()));
    } else {
      parent.erase(pointer.back());
    }
  } else {
    doc[pointer] = bad.value;
  }
  return doc.dump();
}

const json kRemove = json(json::value_t::discarded);

}  // namespace

TEST_CASE("the valid base documents of the bad-document table load") {
  CHECK(roam_host::parse_robot(kPlanar, "arm.json").joint_count() == 3);
  CHECK(roam_host::parse_robot(kSerial, "arm.json").joint_count() == 2);
}

TEST_CASE("bad robot files are rejected with the JSON path") {
  const std::vector<BadRobot> cases = {
      // the top level
      {"top level not an object", kPlanar, "", json::array(),
       "arm.json: top level: must be an object (got array)"},
      {"unknown top-level key", kPlanar, "/joint", 1, "arm.json: joint: unknown key"},
      {"serial key in a planar file", kPlanar, "/tool", json::array({0, 0}),
       "arm.json: tool: unknown key"},
      {"planar key in a serial file", kSerial, "/tool_length", 0.1,
       "arm.json: tool_length: unknown key"},
      {"missing kind", kPlanar, "/kind", kRemove, "arm.json: kind: missing (required)"},
      {"unknown kind", kPlanar, "/kind", "scara",
       "arm.json: kind: unknown kind \"scara\" (known: serial, planar)"},
      {"missing name", kPlanar, "/name", kRemove, "arm.json: name: missing (required)"},
      {"empty name", kPlanar, "/name", "", "arm.json: name: must not be empty"},
      {"description not a string", kPlanar, "/description", 1,
       "arm.json: description: must be a string (got number)"},
      {"task dimension of the other kind", kPlanar, "/task_dimension", 3,
       "arm.json: task_dimension: must be 2 for a planar robot (got 3)"},
      {"serial task dimension 2", kSerial, "/task_dimension", 2,
       "arm.json: task_dimension: must be 3 for a serial robot (got 2)"},
      {"missing task dimension", kSerial, "/task_dimension", kRemove,
       "arm.json: task_dimension: missing (required)"},
      // joints
      {"no joints", kPlanar, "/joints", json::array(),
       "arm.json: joints: must have 1 to 7 joints (got 0)"},
      {"eight joints", kPlanar, "/joints", json::array({1, 2, 3, 4, 5, 6, 7, 8}),
       "arm.json: joints: must have 1 to 7 joints (got 8)"},
      {"joints not an array", kPlanar, "/joints", json::object(),
       "arm.json: joints: must be an array (got object)"},
      {"joint not an object", kPlanar, "/joints/1", 5,
       "arm.json: joints[1]: must be an object (got number)"},
      {"unknown joint key", kPlanar, "/joints/1/radius", 0.1,
       "arm.json: joints[1].radius: unknown key"},
      {"DH key in a planar joint", kPlanar, "/joints/0/a", 0.1,
       "arm.json: joints[0].a: unknown key"},
      {"length in a serial joint", kSerial, "/joints/0/length", 0.1,
       "arm.json: joints[0].length: unknown key"},
      {"duplicate joint name", kPlanar, "/joints/2/name", "a",
       "arm.json: joints[2].name: \"a\" is also joints[0]'s name"},
      {"missing joint type", kPlanar, "/joints/1/type", kRemove,
       "arm.json: joints[1].type: missing (required)"},
      {"unknown joint type", kSerial, "/joints/1/type", "spherical",
       "arm.json: joints[1].type: unknown joint type \"spherical\" (known: revolute, prismatic)"},
      {"prismatic joint in a planar arm", kPlanar, "/joints/2/type", "prismatic",
       "arm.json: joints[2].type: a planar robot has revolute joints only (got \"prismatic\")"},
      {"missing DH parameter", kSerial, "/joints/1/alpha", kRemove,
       "arm.json: joints[1].alpha: missing (required)"},
      {"DH length too long", kSerial, "/joints/1/a", 150,
       "arm.json: joints[1].a: must be within ±100 m (got 150)"},
      {"DH angle beyond 2π", kSerial, "/joints/0/theta", 7,
       "arm.json: joints[0].theta: must be within ±6.283185307179586 rad (got 7)"},
      {"DH parameter as a string", kSerial, "/joints/0/d", "0.1",
       "arm.json: joints[0].d: must be a number (got string)"},
      {"zero planar length", kPlanar, "/joints/1/length", 0,
       "arm.json: joints[1].length: must be > 0 (got 0)"},
      {"negative planar length", kPlanar, "/joints/1/length", -0.3,
       "arm.json: joints[1].length: must be > 0 (got -0.3)"},
      {"missing limits", kPlanar, "/joints/0/limits", kRemove,
       "arm.json: joints[0].limits: missing (required)"},
      {"unknown limits key", kPlanar, "/joints/0/limits/acceleration", 1,
       "arm.json: joints[0].limits.acceleration: unknown key"},
      {"max below min", kPlanar, "/joints/2/limits/max", -2.5,
       "arm.json: joints[2].limits.max: must be > limits.min (got -2.5 <= -2)"},
      {"max equal to min", kSerial, "/joints/1/limits/max", 0,
       "arm.json: joints[1].limits.max: must be > limits.min (got 0 <= 0)"},
      {"revolute limit beyond 4π", kPlanar, "/joints/0/limits/min", -13,
       "arm.json: joints[0].limits.min: must be within ±12.566370614359172 rad (got -13)"},
      {"prismatic limit beyond 100 m", kSerial, "/joints/1/limits/max", 101,
       "arm.json: joints[1].limits.max: must be within ±100 m (got 101)"},
      {"zero velocity limit", kPlanar, "/joints/1/limits/velocity", 0,
       "arm.json: joints[1].limits.velocity: must be > 0 (got 0)"},
      {"velocity limit too high", kSerial, "/joints/1/limits/velocity", 1000,
       "arm.json: joints[1].limits.velocity: must be <= 100 m/s (got 1000)"},
      {"negative link radius", kPlanar, "/joints/0/link_radius", -0.01,
       "arm.json: joints[0].link_radius: must be >= 0 (got -0.01)"},
      // tool and base
      {"tool of two numbers", kSerial, "/tool", json::array({0, 0}),
       "arm.json: tool: must have 3 numbers, x, y, z (got 2)"},
      {"tool too far", kSerial, "/tool/2", -200,
       "arm.json: tool[2]: must be within ±100 m (got -200)"},
      {"negative tool radius", kSerial, "/tool_radius", -1,
       "arm.json: tool_radius: must be >= 0 (got -1)"},
      {"negative tool length", kPlanar, "/tool_length", -0.05,
       "arm.json: tool_length: must be >= 0 (got -0.05)"},
      {"unknown base key", kPlanar, "/base/rotation", 0, "arm.json: base.rotation: unknown key"},
      {"planar base of three numbers", kPlanar, "/base/position", json::array({0, 0, 0}),
       "arm.json: base.position: must have 2 numbers, x and y (got 3)"},
      {"serial base angle", kSerial, "/base/angle", 0, "arm.json: base.angle: unknown key"},
      {"non-unit base quaternion", kSerial, "/base/rotation/w", 0.9,
       "arm.json: base.rotation: must be a unit quaternion (got norm 0.9)"},
      {"base quaternion missing w", kSerial, "/base/rotation/w", kRemove,
       "arm.json: base.rotation.w: missing (required)"},
      {"base quaternion as an angle", kSerial, "/base/rotation", 0.5,
       "arm.json: base.rotation: must be an object (got number)"},
      {"base far away", kSerial, "/base/position/0", 1e3,
       "arm.json: base.position[0]: must be within ±100 m (got 1000)"},
      {"base angle beyond 2π", kPlanar, "/base/angle", -10,
       "arm.json: base.angle: must be within ±6.283185307179586 rad (got -10)"},
      // drives
      {"missing drives", kPlanar, "/drives", kRemove, "arm.json: drives: missing (required)"},
      {"a drive short", kPlanar, "/drives/2", kRemove,
       "arm.json: drives: must have one drive per joint, 3 (got 2)"},
      {"drives out of joint order", kPlanar, "/drives/1/joint", "c",
       "arm.json: drives[1].joint: must be \"b\": drives are listed in joint order (got \"c\")"},
      {"unknown drive key", kPlanar, "/drives/0/protocol", "odrive",
       "arm.json: drives[0].protocol: unknown key"},
      {"node as a number with a fraction", kPlanar, "/drives/0/node", 1.5,
       "arm.json: drives[0].node: must be an integer (got 1.5)"},
      {"negative node", kPlanar, "/drives/0/node", -1,
       "arm.json: drives[0].node: must be a node ID 0..127 (got -1)"},
      {"node 128", kPlanar, "/drives/1/node", 128,
       "arm.json: drives[1].node: must be a node ID 0..127 (got 128)"},
      {"node used twice", kPlanar, "/drives/2/node", 1,
       "arm.json: drives[2].node: node 1 is also drives[0]'s"},
      {"zero turns per unit", kPlanar, "/drives/1/turns_per_unit", 0,
       "arm.json: drives[1].turns_per_unit: must have a magnitude in [1e-06, 1e+06] motor "
       "turns per rad (got 0)"},
      {"huge turns per unit", kSerial, "/drives/1/turns_per_unit", -2e6,
       "arm.json: drives[1].turns_per_unit: must have a magnitude in [1e-06, 1e+06] motor "
       "turns per m (got -2e+06)"},
      {"missing turns per unit", kPlanar, "/drives/0/turns_per_unit", kRemove,
       "arm.json: drives[0].turns_per_unit: missing (required)"},
      {"zero offset beyond 4π", kPlanar, "/drives/2/zero_offset", 20,
       "arm.json: drives[2].zero_offset: must be within ±12.566370614359172 rad (got 20)"},
  };
  for (const BadRobot& bad : cases) {
    const std::string what = bad.what;
    CAPTURE(what);
    const std::string text = bad.pointer[0] == '\0' ? bad.value.dump() : changed(bad);
    const std::string message =
        roam_test::error_of([&] { (void)roam_host::parse_robot(text, "arm.json"); });
    CAPTURE(message);
    CHECK(message.rfind(bad.expected, 0) == 0);
  }
}

TEST_CASE("malformed JSON, duplicate keys and non-finite numbers name the place") {
  const auto error = [](const std::string& text) {
    return roam_test::error_of([&] { (void)roam_host::parse_robot(text, "arm.json"); });
  };
  CHECK(roam_test::contains(error(R"({"name": "a", "name": "b"})"),
                            "arm.json: name: duplicate key"));
  CHECK(roam_test::contains(error(R"({"kind": "planar",)"), "arm.json: parse error at line 1"));
  std::string huge = kPlanar;
  huge.replace(huge.find("0.4"), 3, "1e999");
  CHECK(roam_test::contains(error(huge), "arm.json: joints[0].length: must be a finite number"));
}
