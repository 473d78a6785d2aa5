// roam robot — checks a robot description file and prints what it describes: the chain (kind,
// joints, DH rows or link lengths, limits, link radii, base and tool) and each joint's drive;
// with --q, the joint origins and the tool position at those joint coordinates (forward
// kinematics by the core, as `roam stream --robot` computes it); with --ik, the joint
// coordinates that put the tool at a point (inverse kinematics from --q) and, with
// --print-start-turns, the motor positions as `roam drive-sim --start-turns` arguments.
#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "cli_options.hpp"
#include "commands.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/robot_io.hpp"

namespace roam_cli {

namespace {

struct RobotOptions {
  std::string file;
  std::string q;
  std::string protocol;
  std::string ik;
  bool print_start_turns = false;
};

constexpr double kIkTolerance_m = 1e-4;  // --ik: a point the tool cannot reach closer is refused

// Parameters as typed: the shortest text that reads back the same number.
std::string num(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// Positions to the micrometre, fixed, so that they read the same on every machine.
template <int D>
std::string position(const roam::Vector<double, D>& p) {
  std::string text;
  for (int i = 0; i < D; ++i) {
    char buffer[32];
    // Below half a micrometre is 0, not "-0.000000" from rounding.
    const double v = std::abs(p[i]) < 5e-7 ? 0.0 : p[i];
    std::snprintf(buffer, sizeof buffer, "%s%.6f", i ? " " : "", v);
    text += buffer;
  }
  return text;
}

void print_summary(const roam_host::Robot& r) {
  const bool serial = r.kind == roam_host::RobotKind::serial;
  std::cout << "robot " << r.name << ": " << roam_host::kind_name(r.kind) << ", "
            << r.joint_count() << " joints, task dimension " << r.task_dimension << "\n";
  if (!r.description.empty()) std::cout << "  " << r.description << "\n";
  if (serial) {
    const Eigen::Quaterniond q(r.base_rotation);
    std::cout << "base: position " << num(r.base_position_m[0]) << " " << num(r.base_position_m[1])
              << " " << num(r.base_position_m[2]) << " m, rotation {w " << num(q.w()) << ", x "
              << num(q.x()) << ", y " << num(q.y()) << ", z " << num(q.z()) << "}\n";
    std::cout << "tool: " << num(r.tool_m[0]) << " " << num(r.tool_m[1]) << " " << num(r.tool_m[2])
              << " m in frame " << r.joint_count() << ", radius " << num(r.tool_radius_m)
              << " m\n";
  } else {
    std::cout << "base: position " << num(r.base_position_m[0]) << " " << num(r.base_position_m[1])
              << " m, angle " << num(r.base_angle_rad) << " rad\n";
    std::cout << "tool: end of the last link + " << num(r.tool_length_m) << " m\n";
  }
  for (std::size_t k = 0; k < r.joints.size(); ++k) {
    const roam_host::RobotJoint& j = r.joints[k];
    const roam_host::RobotDrive& d = r.drives[k];
    const char* unit = roam_host::joint_unit(j.type);
    std::cout << "joint " << k + 1 << " " << j.name << ": " << roam_host::joint_type_name(j.type);
    if (serial) {
      std::cout << ", DH a " << num(j.a_m) << " m, alpha " << num(j.alpha_rad) << " rad, d "
                << num(j.d_m) << " m, theta " << num(j.theta_rad) << " rad";
    } else {
      std::cout << ", length " << num(j.length_m) << " m";
    }
    std::cout << "; limits [" << num(j.limits.min) << ", " << num(j.limits.max) << "] " << unit
              << ", " << num(j.limits.velocity) << " " << unit << "/s; link radius "
              << num(j.link_radius_m) << " m\n";
    std::cout << "  drive node " << d.node << ", " << num(d.turns_per_unit) << " motor turns/"
              << unit << ", zero offset " << num(d.zero_offset) << " " << unit << "\n";
  }
}

template <typename Chain>
void print_kinematics(const roam_host::Robot& robot, const Chain& chain,
                      const std::vector<double>& values) {
  constexpr int N = Chain::kJoints;
  constexpr int D = Chain::kTaskDim;
  const roam::Vector<double, N> q = Eigen::Map<const roam::Vector<double, N>>(values.data());
  std::cout << "at q =";
  for (int k = 0; k < N; ++k) std::cout << " " << num(q[k]);
  std::cout << "\n";
  for (int k = 0; k < N; ++k) {
    const roam_host::RobotJointLimits& l = robot.joints[static_cast<std::size_t>(k)].limits;
    if (q[k] < l.min || q[k] > l.max) {
      std::cout << "  note: q" << k + 1 << " is outside its limits [" << num(l.min) << ", "
                << num(l.max) << "]\n";
    }
  }
  roam::Vector<double, D> origins[Chain::kOrigins];
  const int count = roam::joint_origins(chain, q, origins);
  for (int i = 0; i < count; ++i) {
    // Serial: base, frames 1..N, tool; planar: base, link ends 1..N (the last is the tool).
    std::string label = i == 0 ? "base" : "origin " + std::to_string(i);
    if (i == count - 1) label = "tool";
    std::cout << "  " << label << ": " << position<D>(origins[i]) << "\n";
  }
  std::cout << "tool position: " << position<D>(roam::tool_position(chain, q)) << " m\n";
}

// --ik: damped least-squares steps from q0 (roam::inverse_kinematics, limits enforced).
template <typename Chain>
std::vector<double> solve_ik(const Chain& chain, const std::vector<double>& q0, const std::vector<double>& x) {
  constexpr int N = Chain::kJoints;
  constexpr int D = Chain::kTaskDim;
  roam::DlsConfig<double> cfg;
  cfg.damping_max = 0.01;
  roam::Vector<double, N> q;
  const double err = roam::inverse_kinematics(chain, roam::Vector<double, D>(Eigen::Map<const roam::Vector<double, D>>(x.data())),
                                              roam::Vector<double, N>(Eigen::Map<const roam::Vector<double, N>>(q0.data())),
                                              cfg, 2000, &q);
  if (!(err <= kIkTolerance_m)) {
    throw roam_host::InputError("--ik: the tool cannot reach that point from --q within the joint limits (" +
                                num(err) + " m away at best)");
  }
  return std::vector<double>(q.data(), q.data() + N);
}

void run_robot(const RobotOptions& opts) {
  const roam_host::Robot robot = roam_host::load_robot(opts.file);
  // The protocols' node ranges (ODrive CAN Simple: 6-bit node IDs; CANopen: 1..127).
  if (opts.protocol == "odrive") roam_host::check_drive_nodes(robot, 0, 63, "odrive");
  if (opts.protocol == "cia402") roam_host::check_drive_nodes(robot, 1, 127, "cia402");
  if (opts.print_start_turns && opts.ik.empty()) throw roam_host::InputError("--print-start-turns: needs --ik");
  if (!opts.print_start_turns) print_summary(robot);
  if (opts.q.empty() && opts.ik.empty()) return;
  std::vector<std::string> names;
  for (int k = 1; k <= robot.joint_count(); ++k) names.push_back("q" + std::to_string(k));
  std::vector<double> q = opts.q.empty() ? std::vector<double>(std::size_t(robot.joint_count()), 0.0)
                                         : parse_number_list(opts.q, "--q", names);
  if (!opts.ik.empty()) {
    const std::vector<std::string> axes = {"x", "y", "z"};
    const std::vector<double> x =
        parse_number_list(opts.ik, "--ik", std::vector<std::string>(axes.begin(), axes.begin() + robot.task_dimension));
    q = roam_host::visit_chain(robot, [&](const auto& chain) { return solve_ik(chain, q, x); });
    if (opts.print_start_turns) {
      for (std::size_t k = 0; k < q.size(); ++k) {
        std::cout << (k ? " " : "") << "--start-turns " << robot.drives[k].node << "="
                  << num(roam_host::turns_from_joint_position(robot.drives[k], q[k]));
      }
      std::cout << "\n";
      return;
    }
  }
  roam_host::visit_chain(robot, [&](const auto& chain) { print_kinematics(robot, chain, q); });
}

}  // namespace

void add_robot_command(CLI::App& roam) {
  auto opts = std::make_shared<RobotOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "robot", "Check a robot description file and print its chain and drives; with --q, the "
               "joint origins and the tool position");
  cmd->footer(
      "The format is in docs/robots.md; examples in examples/robots/. A bad file is exit 2 with "
      "a message naming the JSON path. Positions are printed in m to 6 decimals (world frame). "
      "With --q, a joint outside its limits is noted, not refused.\n");
  cmd->add_option("robot", opts->file, "Robot description file (JSON)")->required();
  cmd->add_option("--q", opts->q, "Joint coordinates q1,q2,... (rad or m), one per joint (--ik: where it starts)");
  cmd->add_option("--ik", opts->ik, "Inverse kinematics: the joint coordinates that put the tool at X,Y[,Z] (m)");
  cmd->add_flag("--print-start-turns", opts->print_start_turns,
                "With --ik: print only the motor positions, as roam drive-sim --start-turns NODE=TURNS arguments");
  cmd->add_option("--protocol", opts->protocol,
                  "Also check the drive nodes against a protocol's range (odrive 0..63, "
                  "cia402 1..127)")
      ->check(CLI::IsMember({"odrive", "cia402"}));
  cmd->callback([opts] { run_robot(*opts); });
}

}  // namespace roam_cli
