// roam drive-sim — simulated ODrive axes (CAN Simple) on a CAN interface, for people without
// hardware and for the HIL tests: the axis state machine, velocity following with a
// first-order lag and an acceleration limit, position integration, cyclic heartbeat and
// encoder estimates, the watchdog, and fault injection. The model is roam/port/sim/odrive_sim.hpp.
// --protocol cia402: simulated CiA 402 drives (CANopen slaves) instead, one per --node
// (roam/port/sim/cia402_sim.hpp): object dictionary + SDO server, NMT, PDOs on SYNC, the 402 state
// machine, producer/consumer heartbeat, RPDO timer, and their fault injection.
//
// --play demos.csv: a person's hand moves the simulated drives along the demonstrations while
// they hold no torque (ODrive: not in closed loop; CiA 402: not Operation enabled), in real time
// (roam_demonstrations/demo_player.hpp): --play-axis x=NODE ... with --play-turns-per-unit K
// (turns = x · K, the inverse of `roam record --axis`), --play-start-delay-s, --play-pause-s.
// The encoder estimates / TPDO2 then report the played positions, for `roam record`.
// --robot ROBOT.json: the simulated drives are that arm's (its drives' nodes): each joint has
// end stops at its limits; --play then moves the tool along the demonstrations (task space,
// m) by inverse kinematics from the previous joint positions (roam::inverse_kinematics, limits
// enforced), joint velocities by roam::joint_velocities; --scene SCENE.json: a link entering
// one of its obstacles (roam::link_clearance < 0) is reported on stderr, whoever moves the arm.
//
// Runs until --duration-s or SIGINT/SIGTERM; state changes go to stderr as they happen, a
// summary per axis at the end.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cia402_options.hpp"
#include "cli_options.hpp"
#include "commands.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/linux/monotonic_clock.hpp"
#include "roam/port/linux/socketcan_transport.hpp"
#include "roam/port/linux/stop_signals.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/sim/drain.hpp"
#include "roam/port/sim/odrive_sim.hpp"
#include "roam_demonstrations/demo_player.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/robot_io.hpp"
#include "roam_schema/scene_io.hpp"
#include <roam/joint_velocity_solver.hpp>
#include <roam/kinematic_chain.hpp>

namespace roam_cli {

namespace {

constexpr int kMaxAxes = 16;

/// --node values: each within [lo, hi] (`range` says so in the message), none twice.
void check_node_ids(const std::vector<int>& nodes, int lo, int hi, const char* range) {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i] < lo || nodes[i] > hi) {
      throw roam_host::InputError(std::string("--node: ") + range + " (got " + std::to_string(nodes[i]) + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (nodes[j] == nodes[i]) {
        throw roam_host::InputError("--node: node " + std::to_string(nodes[i]) + " given twice");
      }
    }
  }
}

struct DriveSimOptions : roam_cli::Cia402Units {  // cia402: --counts-per-turn, --vel-units-per-turn-per-s
  std::string iface = "vcan0";
  std::string protocol = "odrive";
  std::vector<int> nodes;
  std::vector<std::string> start_turns;  // NODE=TURNS
  double vel_limit = 10.0;
  double accel_limit = 50.0;
  double time_constant_ms = 20.0;
  double heartbeat_ms = 100.0;
  double encoder_ms = 10.0;
  double watchdog_ms = 0.0;  // off, as a real ODrive ships (axis.config.enable_watchdog)
  double duration_s = 0.0;
  double tick_ms = 1.0;
  std::string fault;
  int fault_node = -1;
  double fault_after_s = 0.0;
  std::string fault_error;  // default: 0x200 (odrive axis error), 0x2310 (cia402 EMCY code)
  // cia402 only
  std::string fault_object = "0x6060:0";
  std::string fault_abort_code = "0x06090030";
  double sdo_delay_ms = 0.0;  // a slow drive: each SDO reply this late
  // --play: a hand moves the idle drives along demonstrations
  std::string play;
  std::vector<std::string> play_axes;  // x=NODE, y=NODE[, z=NODE]
  double play_turns_per_unit = 0.0;
  double play_start_delay_s = 1.0;
  double play_pause_s = 1.0;
  std::string robot;  // the drives form this arm
  std::string scene;  // with --robot: report links entering its obstacles
  const CLI::App* cmd = nullptr;  // which options were given explicitly
  bool given(const char* option) const { return cmd != nullptr && cmd->count(option) > 0; }
};

// ---- --robot: the drives form an arm ----
struct SimArm {
  roam_host::Robot robot;
  int dim = 0;
  std::vector<double> lo_turns, hi_turns;  // per joint: its end stops in motor turns
  /// IK to x from q_prev (`iterations` DLS steps, limits enforced) and the joint velocities of
  /// the tool velocity v there; returns the tool position error (m).
  std::function<double(const double* x, const double* v, const std::vector<double>& q_prev, int iterations,
                       std::vector<double>* q, std::vector<double>* qdot)>
      solve;
  std::function<double(const std::vector<double>& q)> clearance;  // empty without --scene
  std::vector<bool> at_stop;
  bool inside = false;
  double least_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> q(const std::vector<double>& turns) const {
    std::vector<double> out(turns.size());
    for (std::size_t k = 0; k < turns.size(); ++k) out[k] = roam_host::joint_position_from_turns(robot.drives[k], turns[k]);
    return out;
  }
};

std::unique_ptr<SimArm> make_arm(const DriveSimOptions& o) {
  if (o.robot.empty()) {
    if (!o.scene.empty()) throw roam_host::InputError("--scene: only with --robot (the links it checks)");
    return nullptr;
  }
  auto arm = std::make_unique<SimArm>();
  arm->robot = roam_host::load_robot(o.robot);
  const roam_host::Robot& r = arm->robot;
  if (o.protocol == "cia402") roam_host::check_drive_nodes(r, 1, 127, "cia402");
  else roam_host::check_drive_nodes(r, 0, roam::port::odrive::kMaxNodeId, "odrive");
  arm->dim = r.task_dimension;
  for (std::size_t k = 0; k < r.drives.size(); ++k) {
    const double a = roam_host::turns_from_joint_position(r.drives[k], r.joints[k].limits.min);
    const double b = roam_host::turns_from_joint_position(r.drives[k], r.joints[k].limits.max);
    arm->lo_turns.push_back(std::fmin(a, b));
    arm->hi_turns.push_back(std::fmax(a, b));
  }
  arm->at_stop.assign(r.drives.size(), false);
  std::optional<roam_host::AnyScene> scene;
  if (!o.scene.empty()) {
    scene = roam_host::load_scene(o.scene);
    if (roam_host::dimension_of(*scene) != r.task_dimension) {
      throw roam_host::InputError("--scene " + o.scene + ": a " + std::to_string(roam_host::dimension_of(*scene)) +
                                  "D scene for a robot of task dimension " + std::to_string(r.task_dimension));
    }
  }
  roam_host::visit_chain(r, [&](const auto& chain) {
    using Chain = std::decay_t<decltype(chain)>;
    constexpr int N = Chain::kJoints;
    constexpr int D = Chain::kTaskDim;
    arm->solve = [chain](const double* x, const double* v, const std::vector<double>& q_prev, int iterations,
                         std::vector<double>* q, std::vector<double>* qdot) {
      roam::Vector<double, D> xt, vt;
      for (int i = 0; i < D; ++i) {
        xt[i] = x[i];
        vt[i] = v[i];
      }
      roam::Vector<double, N> q0, qs, qd;
      for (int k = 0; k < N; ++k) q0[k] = q_prev[std::size_t(k)];
      const roam::DlsConfig<double> cfg;
      const double err = roam::inverse_kinematics(chain, xt, q0, cfg, iterations, &qs);
      roam::joint_velocities(chain, qs, vt, cfg, &qd);
      q->resize(std::size_t(N));
      qdot->resize(std::size_t(N));
      for (int k = 0; k < N; ++k) {
        (*q)[std::size_t(k)] = qs[k];
        (*qdot)[std::size_t(k)] = qd[k];
      }
      return err;
    };
    if (scene) {
      if (const roam_host::Scene<D>* sc = std::get_if<roam_host::Scene<D>>(&*scene)) {
        auto kept = std::make_shared<roam_host::Scene<D>>(*sc);
        arm->clearance = [chain, kept](const std::vector<double>& q) {
          roam::Vector<double, N> qv;
          for (int k = 0; k < N; ++k) qv[k] = q[std::size_t(k)];
          return roam::link_clearance(chain, qv, kept->obstacles.view());
        };
      }
    }
  });
  return arm;
}

/// --robot: each drive at its end stops (limit(i, lo, hi): the simulator's limit_position),
/// and with --scene the links' clearance from the obstacles at the drives' positions
/// (turns(i)); both reported on stderr as they change.
template <class Limit, class Turns>
void check_arm(SimArm* arm, double t_s, const std::vector<int>& nodes, Limit&& limit, Turns&& turns) {
  if (arm == nullptr) return;
  std::vector<double> pos(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const bool stopped = limit(int(k), arm->lo_turns[k], arm->hi_turns[k]);
    if (stopped && !arm->at_stop[k]) {
      const roam_host::RobotJoint& j = arm->robot.joints[k];
      std::cerr << "roam drive-sim: t=" << t_s << " s: node " << nodes[k] << ": joint " << j.name
                << " at its end stop (limits " << j.limits.min << ".." << j.limits.max << " "
                << roam_host::joint_unit(j.type) << ")" << std::endl;
    }
    arm->at_stop[k] = stopped;
    pos[k] = turns(int(k));
  }
  if (!arm->clearance) return;
  const double c = arm->clearance(arm->q(pos));
  arm->least_clearance = std::fmin(arm->least_clearance, c);
  if ((c < 0.0) != arm->inside) {
    arm->inside = c < 0.0;
    std::cerr << "roam drive-sim: t=" << t_s << " s: "
              << (arm->inside ? "link collision: a link of the arm entered an obstacle" : "the arm's links are clear again")
              << " (clearance " << c << " m)" << std::endl;
  }
}

// ---- --play: the hand ----
// Which simulated drive (index into --node) each task coordinate moves, and how far; with
// --robot, the joints the hand's inverse kinematics moves.
struct Hand {
  std::unique_ptr<roam_host::DemoPlayer> player;
  std::vector<int> index;  // per task coordinate: the drive's index in --node
  double turns_per_unit = 1.0;
  SimArm* arm = nullptr;
  std::vector<double> q;  // --robot: the hand's joint positions (the last IK solution)
  bool unreachable = false;  // --robot: reported for this phase
  roam_host::PlayPhase phase = roam_host::PlayPhase::waiting;
  int demo = -1;
  std::vector<bool> refused;  // per drive: the hand could not move it (powered), reported once
  bool active() const { return player != nullptr; }
};

Hand make_hand(const DriveSimOptions& o, SimArm* arm) {
  Hand h;
  if (o.play.empty()) {
    for (const char* opt : {"--play-axis", "--play-turns-per-unit", "--play-start-delay-s", "--play-pause-s"}) {
      if (o.given(opt)) throw roam_host::InputError(std::string(opt) + ": only with --play");
    }
    return h;
  }
  roam_cli::check_option_range(o.play_start_delay_s, "--play-start-delay-s", 0, 3600, "s", false);
  roam_cli::check_option_range(o.play_pause_s, "--play-pause-s", 0, 3600, "s", false);
  if (arm != nullptr) {
    for (const char* opt : {"--play-axis", "--play-turns-per-unit"}) {
      if (o.given(opt)) {
        throw roam_host::InputError(std::string(opt) + ": not with --robot (the hand moves the tool; the robot file "
                                    "maps the joints to the drives)");
      }
    }
  } else if (!(std::isfinite(o.play_turns_per_unit) && o.play_turns_per_unit != 0.0 &&
               std::fabs(o.play_turns_per_unit) <= 1e6)) {
    throw roam_host::InputError("--play-turns-per-unit: required with --play-axis, a finite non-zero number, "
                                "|value| <= 1e6 (motor turns per task unit, as roam record --turns-per-unit)");
  }
  const roam_host::DemonstrationSet set = roam_host::load_demonstration_csv(o.play, 1);
  if (arm != nullptr) {
    if (set.dimension != arm->dim) {
      throw roam_host::InputError("--play " + o.play + ": " + std::to_string(set.dimension) +
                                  "D demonstrations for a robot of task dimension " + std::to_string(arm->dim));
    }
    h.arm = arm;
    for (std::size_t k = 0; k < o.nodes.size(); ++k) {
      h.q.push_back(roam_host::joint_position_from_turns(arm->robot.drives[k], 0.0));
    }
  } else {
    static const char kNames[] = {'x', 'y', 'z'};
    if (int(o.play_axes.size()) != set.dimension) {
      throw roam_host::InputError("--play-axis: " + o.play + " holds " + std::to_string(set.dimension) +
                                  "D demonstrations, so give " + std::to_string(set.dimension) +
                                  " axes (x=NODE, y=NODE" + (set.dimension == 3 ? ", z=NODE" : "") + "), got " +
                                  std::to_string(o.play_axes.size()));
    }
    for (std::size_t i = 0; i < o.play_axes.size(); ++i) {
      const std::string& a = o.play_axes[i];
      char* end = nullptr;
      const long node = a.size() > 2 ? std::strtol(a.c_str() + 2, &end, 10) : -1;
      int index = -1;
      for (std::size_t k = 0; k < o.nodes.size(); ++k) {
        if (o.nodes[k] == node) index = int(k);
      }
      if (a.size() < 3 || a[0] != kNames[i] || a[1] != '=' || *end != '\0' || index < 0) {
        throw roam_host::InputError(std::string("--play-axis: expected ") + kNames[i] +
                                    "=NODE with NODE one of the --node IDs, in the order x, y[, z] (got \"" + a + "\")");
      }
      for (const int k : h.index) {
        if (k == index) throw roam_host::InputError("--play-axis: node " + std::to_string(node) + " used twice");
      }
      h.index.push_back(index);
    }
    h.turns_per_unit = o.play_turns_per_unit;
  }
  for (const std::string& st : o.start_turns) {
    const std::size_t eq = st.find('=');
    const int node = std::atoi(st.substr(0, eq).c_str());
    if (arm != nullptr) {
      // --robot: where the hand takes the arm from — the joint positions inverse kinematics
      // starts from (a bent elbow rather than the stretched, singular q = 0). Checked below.
      for (std::size_t k = 0; k < o.nodes.size(); ++k) {
        if (o.nodes[k] == node && eq != std::string::npos) {
          h.q[k] = roam_host::joint_position_from_turns(arm->robot.drives[k], std::strtod(st.c_str() + eq + 1, nullptr));
        }
      }
      continue;
    }
    bool played = false;
    for (const int k : h.index) played = played || o.nodes[std::size_t(k)] == node;
    if (played) {
      throw roam_host::InputError("--start-turns: node " + std::to_string(node) +
                                  " is played (--play): its position comes from the demonstrations");
    }
  }
  h.player = std::make_unique<roam_host::DemoPlayer>(
      set, roam_host::PlayerConfig{o.play_start_delay_s, o.play_pause_s});
  h.refused.assign(o.nodes.size(), false);
  return h;
}

std::string task_point(const double* x, int d) {
  std::ostringstream s;
  s << "(";
  for (int i = 0; i < d; ++i) s << (i ? ", " : "") << x[i];
  s << ")";
  return s.str();
}

/// Moves the played drives to the hand's position at t_s (since the start); `move(index,
/// turns, turns_per_s)` is the simulator's move_by_hand. Reports the play's progress on stderr.
template <class Move>
void play_hand(Hand& h, double t_s, const std::vector<int>& nodes, Move&& move) {
  if (!h.active()) return;
  double x[3], v[3];
  int k = 0;
  const roam_host::PlayPhase p = h.player->at(t_s, x, v, &k);
  const int d = h.player->dimension();
  const bool changed = p != h.phase || k != h.demo;
  if (changed) {
    std::cerr << "roam drive-sim: t=" << t_s << " s: play: ";
    const roam_host::Demonstration& demo = h.player->demo(k);
    const double* last = demo.position.data() + (demo.size() - 1) * std::size_t(d);
    switch (p) {
      case roam_host::PlayPhase::waiting: std::cerr << "holding the arm at " << task_point(x, d); break;
      case roam_host::PlayPhase::playing:
        std::cerr << "demonstration " << k + 1 << " of " << h.player->count() << " (" << demo.t.back() - demo.t.front()
                  << " s) from " << task_point(demo.position.data(), d) << " to " << task_point(last, d);
        break;
      case roam_host::PlayPhase::pausing: std::cerr << "demonstration " << k + 1 << " ended at " << task_point(x, d); break;
      case roam_host::PlayPhase::done: std::cerr << "done, holding the arm at " << task_point(x, d); break;
    }
    std::cerr << std::endl;
    h.phase = p;
    h.demo = k;
  }
  const auto hand_moves = [&](int i, double turns, double vel) {
    const bool moved = move(i, turns, vel);
    if (!moved && !h.refused[std::size_t(i)]) {
      std::cerr << "roam drive-sim: t=" << t_s << " s: play: node " << nodes[std::size_t(i)]
                << " holds torque: the hand cannot move it" << std::endl;
    }
    h.refused[std::size_t(i)] = !moved;
  };
  if (h.arm == nullptr) {
    for (int c = 0; c < d; ++c) {
      hand_moves(h.index[std::size_t(c)], x[c] * h.turns_per_unit, v[c] * h.turns_per_unit);
    }
    return;
  }
  // The tool by inverse kinematics from the hand's last joint positions: a few steps follow
  // the motion; a new phase (the first start, a lift to the next start) may be far: many.
  std::vector<double> q, qdot;
  const double err = h.arm->solve(x, v, h.q, changed ? 500 : 20, &q, &qdot);
  h.q = q;
  if (changed) h.unreachable = false;
  if (err > 1e-3 && !h.unreachable) {
    std::cerr << "roam drive-sim: t=" << t_s << " s: play: the arm cannot reach " << task_point(x, d)
              << " within its joint limits (inverse kinematics off by " << err << " m)" << std::endl;
    h.unreachable = true;
  }
  for (std::size_t j = 0; j < q.size(); ++j) {
    const roam_host::RobotDrive& drive = h.arm->robot.drives[j];
    hand_moves(int(j), roam_host::turns_from_joint_position(drive, q[j]),
               roam_host::turns_per_s_from_joint_velocity(drive, qdot[j]));
  }
}

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%X", v);
  return b;
}

// Every number option has a documented range (an upper bound too: no int64(ms · 1000)
// overflow, no huge value that switches something off).
void require_positive(double v, const std::string& option, bool allow_zero, double hi, const char* unit) {
  roam_cli::check_option_range(v, option, 0.0, hi, unit, !allow_zero);
}

std::uint32_t parse_error_code(const std::string& text, const std::string& option = "--fault-error",
                               std::uint32_t max = 0xFFFFFFFFu, const char* example = "0x200") {
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(text.c_str(), &end, 0);
  if (text.empty() || *end != '\0' || errno != 0 || v == 0 || v > max) {
    throw roam_host::InputError(option + ": expected a non-zero " + (max == 0xFFFFu ? "16" : "32") +
                                "-bit code such as " + example + " (got \"" + text + "\")");
  }
  return std::uint32_t(v);
}

void run_cia402_sim(const DriveSimOptions& o, SimArm* arm);
void run_odrive_sim(const DriveSimOptions& o, SimArm* arm);

void run_drive_sim(const DriveSimOptions& given) {
  // --robot: the drives are the arm's (its drives' nodes, in joint order)
  DriveSimOptions o = given;
  std::unique_ptr<SimArm> arm = make_arm(o);
  if (arm) {
    if (o.given("--node")) {
      throw roam_host::InputError("--node: not with --robot (the robot file's drives are the simulated drives)");
    }
    o.nodes.clear();
    for (const roam_host::RobotDrive& d : arm->robot.drives) o.nodes.push_back(d.node);
  }
  if (o.protocol == "cia402") run_cia402_sim(o, arm.get());
  else run_odrive_sim(o, arm.get());
}

void run_odrive_sim(const DriveSimOptions& o, SimArm* arm) {
  for (const char* opt : {"--counts-per-turn", "--vel-units-per-turn-per-s", "--fault-object", "--fault-abort-code",
                          "--sdo-delay-ms"}) {
    if (o.cmd != nullptr && o.cmd->count(opt) > 0) {
      throw roam_host::InputError(std::string(opt) + ": only with --protocol cia402");
    }
  }
  if (o.fault == "reboot" || o.fault == "sdo-abort" || o.fault == "drive-fault") {
    throw roam_host::InputError("--fault " + o.fault + ": only with --protocol cia402 (odrive: heartbeat-stop, "
                                "estimates-stop, silent, axis-error)");
  }
  if (o.nodes.empty()) throw roam_host::InputError("--node: give at least one node ID (0..63)");
  if (o.nodes.size() > std::size_t(kMaxAxes)) {
    throw roam_host::InputError("--node: at most " + std::to_string(kMaxAxes) + " axes");
  }
  check_node_ids(o.nodes, 0, roam::port::odrive::kMaxNodeId, "node IDs are 0..63");
  require_positive(o.vel_limit, "--vel-limit-turns-per-s", false, 10000, "turns/s");
  require_positive(o.accel_limit, "--accel-limit-turns-per-s2", false, 1e6, "turns/s^2");
  require_positive(o.time_constant_ms, "--time-constant-ms", true, 10000, "ms");
  require_positive(o.heartbeat_ms, "--heartbeat-ms", false, 10000, "ms");
  require_positive(o.encoder_ms, "--encoder-ms", false, 10000, "ms");
  require_positive(o.watchdog_ms, "--watchdog-timeout-ms", true, 10000, "ms");
  require_positive(o.duration_s, "--duration-s", true, 604800, "s");
  require_positive(o.tick_ms, "--tick-ms", false, 100, "ms");
  require_positive(o.fault_after_s, "--fault-after-s", true, 604800, "s");

  static roam::port::OdriveSim<kMaxAxes> sim;  // static: 16 axes are not stack material
  sim.set_axis_count(int(o.nodes.size()));
  for (std::size_t i = 0; i < o.nodes.size(); ++i) {
    roam::port::OdriveSimConfig c;
    c.node_id = std::uint8_t(o.nodes[i]);
    c.vel_limit_turns_per_s = o.vel_limit;
    c.accel_limit_turns_per_s2 = o.accel_limit;
    c.vel_time_constant_s = o.time_constant_ms * 1e-3;
    c.heartbeat_period_us = std::int64_t(o.heartbeat_ms * 1000.0);
    c.encoder_period_us = std::int64_t(o.encoder_ms * 1000.0);
    c.watchdog_timeout_us = std::int64_t(o.watchdog_ms * 1000.0);
    sim.axis(int(i)).configure(c);
  }
  for (const std::string& s : o.start_turns) {
    const std::size_t eq = s.find('=');
    char* end = nullptr;
    const long node = eq == std::string::npos ? -1 : std::strtol(s.c_str(), &end, 10);
    const double turns = eq == std::string::npos ? 0.0 : std::strtod(s.c_str() + eq + 1, nullptr);
    int index = -1;
    for (std::size_t i = 0; i < o.nodes.size(); ++i) {
      if (o.nodes[i] == node) index = int(i);
    }
    if (eq == std::string::npos || end != s.c_str() + eq || index < 0 || !std::isfinite(turns)) {
      throw roam_host::InputError("--start-turns: expected NODE=TURNS for one of the --node IDs (got \"" +
                                  s + "\")");
    }
    roam::port::OdriveSimConfig c = sim.axis(index).config();
    c.initial_pos_turns = turns;
    sim.axis(index).configure(c);
  }
  int fault_index = -1;
  std::uint32_t fault_code = 0;
  if (!o.fault.empty()) {
    for (std::size_t i = 0; i < o.nodes.size(); ++i) {
      if (o.nodes[i] == (o.fault_node < 0 ? o.nodes[0] : o.fault_node)) fault_index = int(i);
    }
    if (fault_index < 0) {
      throw roam_host::InputError("--fault-node: " + std::to_string(o.fault_node) + " is not one of the --node IDs");
    }
    if (o.fault == "axis-error") fault_code = parse_error_code(o.fault_error.empty() ? "0x200" : o.fault_error);
  }

  Hand hand = make_hand(o, arm);

  roam::port::CanFilter filters[kMaxAxes];
  for (std::size_t i = 0; i < o.nodes.size(); ++i) {
    filters[i].id = std::uint32_t(o.nodes[i]) << 5;
    filters[i].mask = 0x7E0;  // every command of the node
  }
  roam::port::SocketCanOptions so;
  so.filters = filters;
  so.filter_count = int(o.nodes.size());
  roam::port::SocketCanTransport can;
  if (const int err = can.open(o.iface.c_str(), so)) {
    throw roam_host::InputError("--iface " + o.iface + ": cannot open the CAN interface: " + std::strerror(err));
  }
  if (const int err = roam::port::install_stop_signals()) {
    throw roam_host::InputError(std::string("roam drive-sim: cannot install the stop signal handlers: ") + std::strerror(err));
  }
  roam::port::MonotonicClock clock;

  std::cerr << "roam drive-sim: " << o.nodes.size() << " ODrive axes on " << o.iface << " (nodes";
  for (int n : o.nodes) std::cerr << ' ' << n;
  std::cerr << "), heartbeat " << o.heartbeat_ms << " ms, estimates " << o.encoder_ms << " ms, watchdog "
            << (o.watchdog_ms > 0 ? std::to_string(std::llround(o.watchdog_ms)) + " ms" : std::string("off")) << std::endl;

  const std::int64_t tick_us = std::int64_t(o.tick_ms * 1000.0) > 0 ? std::int64_t(o.tick_ms * 1000.0) : 1;
  const std::int64_t t0 = clock.now_us();
  const std::int64_t fault_at = t0 + std::int64_t(o.fault_after_s * 1e6);
  bool fault_done = o.fault.empty();
  std::int64_t next = t0;
  while (!roam::port::stop_flag().load()) {
    const std::int64_t now = clock.now_us();
    if (o.duration_s > 0 && now - t0 >= std::int64_t(o.duration_s * 1e6)) break;
    if (!fault_done && now >= fault_at) {
      roam::port::OdriveSimAxis& a = sim.axis(fault_index);
      if (o.fault == "heartbeat-stop") a.set_heartbeats(false);
      if (o.fault == "estimates-stop") a.set_estimates(false);
      if (o.fault == "silent") a.set_silent(true);
      if (o.fault == "axis-error") a.inject_error(fault_code);
      std::cerr << "roam drive-sim: t=" << double(now - t0) * 1e-6 << " s: node " << o.nodes[std::size_t(fault_index)]
                << ": injected fault " << o.fault << (fault_code ? " " + hex(fault_code) : std::string()) << std::endl;
      fault_done = true;
    }
    play_hand(hand, double(now - t0) * 1e-6, o.nodes, [&](int i, double turns, double vel) {
      return sim.axis(i).move_by_hand(turns, vel, now);
    });
    check_arm(arm, double(now - t0) * 1e-6, o.nodes,
              [&](int i, double lo, double hi) { return sim.axis(i).limit_position(lo, hi, now); },
              [&](int i) { return sim.axis(i).pos_turns(); });
    sim.poll(can, now);
    for (std::size_t i = 0; i < o.nodes.size(); ++i) {
      roam::port::OdriveSimAxis& a = sim.axis(int(i));
      const std::uint32_t ev = a.take_events();
      if (ev == 0) continue;
      std::cerr << "roam drive-sim: t=" << double(now - t0) * 1e-6 << " s: node " << o.nodes[i] << ": ";
      if (ev & roam::port::kSimEventWatchdog) std::cerr << "WATCHDOG_TIMER_EXPIRED, ";
      if (ev & roam::port::kSimEventEstop) std::cerr << "ESTOP_REQUESTED, ";
      if (ev & roam::port::kSimEventCleared) std::cerr << "errors cleared, ";
      std::cerr << roam::port::odrive::axis_state_name(a.state()) << " (error " << hex(a.axis_error())
                << ", pos " << a.pos_turns() << " turns)" << std::endl;
    }
    next += tick_us;
    if (next < now) next = now + tick_us;
    clock.sleep_until_us(next);
  }
  for (std::size_t i = 0; i < o.nodes.size(); ++i) {
    const roam::port::OdriveSimAxis& a = sim.axis(int(i));
    std::cout << "node " << o.nodes[i] << ": " << roam::port::odrive::axis_state_name(a.state())
              << " error " << hex(a.axis_error()) << " pos " << a.pos_turns() << " turns, vel "
              << a.vel_turns_per_s() << " turns/s; " << a.counters().commands << " commands, "
              << a.counters().malformed << " malformed, " << a.counters().watchdog_expiries
              << " watchdog expiries, " << a.counters().heartbeats_sent << " heartbeats, "
              << a.counters().estimates_sent << " estimates sent\n";
  }
  if (arm != nullptr && arm->clearance) {
    std::cout << "arm: least link clearance " << arm->least_clearance << " m from the --scene obstacles\n";
  }
  const roam::port::TransportCounters& c = can.counters();
  std::cout << "bus: " << c.rx_frames << " frames received, " << c.tx_frames << " sent, " << c.tx_dropped
            << " dropped, " << c.rx_overflow_drops << " kernel RX drops; " << sim.unknown_frames()
            << " frames for no axis\n";
}

using roam::port::canopen::nmt_state_name;

// INDEX:SUB, e.g. 0x6060:0 or 0x1016:01
void parse_object(const std::string& text, std::uint16_t* index, std::uint8_t* sub) {
  const std::size_t colon = text.find(':');
  char* end = nullptr;
  errno = 0;
  const unsigned long i = colon == std::string::npos ? 0 : std::strtoul(text.c_str(), &end, 16);
  const bool index_ok = colon != std::string::npos && colon > 0 && end == text.c_str() + colon && i <= 0xFFFF && errno == 0;
  char* end2 = nullptr;
  const unsigned long sb = index_ok ? std::strtoul(text.c_str() + colon + 1, &end2, 16) : 0;
  if (!index_ok || colon + 1 >= text.size() || *end2 != '\0' || sb > 0xFF || errno != 0) {
    throw roam_host::InputError("--fault-object: expected INDEX:SUB in hex, e.g. 0x6060:0 (got \"" + text + "\")");
  }
  *index = std::uint16_t(i);
  *sub = std::uint8_t(sb);
}

void run_cia402_sim(const DriveSimOptions& o, SimArm* arm) {
  using namespace roam::port;
  for (const char* opt : {"--vel-limit-turns-per-s", "--accel-limit-turns-per-s2", "--heartbeat-ms", "--encoder-ms",
                          "--watchdog-timeout-ms"}) {
    if (o.cmd != nullptr && o.cmd->count(opt) > 0) {
      throw roam_host::InputError(std::string(opt) +
                                  ": only with --protocol odrive (a CiA 402 drive gets its heartbeat "
                                  "period and watchdogs from the master's SDO writes)");
    }
  }
  if (o.nodes.empty()) throw roam_host::InputError("--node: give at least one node ID (1..127)");
  if (o.nodes.size() > std::size_t(kMaxAxes)) {
    throw roam_host::InputError("--node: at most " + std::to_string(kMaxAxes) + " drives");
  }
  check_node_ids(o.nodes, 1, 127, "CANopen node IDs are 1..127");
  roam_cli::check_cia402_units(o);
  require_positive(o.time_constant_ms, "--time-constant-ms", true, 10000, "ms");
  require_positive(o.duration_s, "--duration-s", true, 604800, "s");
  require_positive(o.tick_ms, "--tick-ms", false, 100, "ms");
  require_positive(o.fault_after_s, "--fault-after-s", true, 604800, "s");
  require_positive(o.sdo_delay_ms, "--sdo-delay-ms", true, 10000, "ms");
  if (o.fault == "estimates-stop" || o.fault == "axis-error") {
    throw roam_host::InputError("--fault " + o.fault + ": only with --protocol odrive (cia402: heartbeat-stop, "
                                "silent, reboot, sdo-abort, drive-fault)");
  }

  static Cia402Sim sims[kMaxAxes];  // static: not stack material
  const int count = int(o.nodes.size());
  for (int i = 0; i < count; ++i) {
    Cia402SimConfig c;
    c.node_id = std::uint8_t(o.nodes[std::size_t(i)]);
    c.counts_per_turn = o.counts_per_turn;
    c.vel_units_per_turn_per_s = o.vel_units_per_turn_per_s;
    c.vel_time_constant_s = o.time_constant_ms * 1e-3;
    // the defaults' dynamics (100 turns/s² profile, 200 turns/s² quick stop) in these units
    c.profile_accel_units = std::uint32_t(std::fmin(100.0 * o.vel_units_per_turn_per_s, 4e9));
    c.quick_stop_decel_units = std::uint32_t(std::fmin(200.0 * o.vel_units_per_turn_per_s, 4e9));
    sims[i].configure(c);  // boots: the boot-up message goes out at the first step
    sims[i].set_sdo_reply_delay_us(std::int64_t(o.sdo_delay_ms * 1000.0));
  }
  for (const std::string& s : o.start_turns) {
    const std::size_t eq = s.find('=');
    char* end = nullptr;
    const long node = eq == std::string::npos ? -1 : std::strtol(s.c_str(), &end, 10);
    const double turns = eq == std::string::npos ? 0.0 : std::strtod(s.c_str() + eq + 1, nullptr);
    int index = -1;
    for (int i = 0; i < count; ++i) {
      if (o.nodes[std::size_t(i)] == node) index = i;
    }
    if (eq == std::string::npos || end != s.c_str() + eq || index < 0 || !std::isfinite(turns)) {
      throw roam_host::InputError("--start-turns: expected NODE=TURNS for one of the --node IDs (got \"" +
                                  s + "\")");
    }
    Cia402SimConfig c = sims[index].config();
    c.initial_pos_turns = turns;
    sims[index].configure(c);
  }
  int fault_index = -1;
  std::uint32_t fault_code = 0;
  std::uint16_t fault_index_od = 0;
  std::uint8_t fault_sub = 0;
  if (!o.fault.empty()) {
    for (int i = 0; i < count; ++i) {
      if (o.nodes[std::size_t(i)] == (o.fault_node < 0 ? o.nodes[0] : o.fault_node)) fault_index = i;
    }
    if (fault_index < 0) {
      throw roam_host::InputError("--fault-node: " + std::to_string(o.fault_node) + " is not one of the --node IDs");
    }
    if (o.fault == "drive-fault") {
      fault_code = parse_error_code(o.fault_error.empty() ? "0x2310" : o.fault_error, "--fault-error", 0xFFFFu,
                                    "0x2310");
    }
    if (o.fault == "sdo-abort") {
      parse_object(o.fault_object, &fault_index_od, &fault_sub);
      fault_code = parse_error_code(o.fault_abort_code, "--fault-abort-code", 0xFFFFFFFFu, "0x06090030");
    }
  }

  Hand hand = make_hand(o, arm);

  // NMT, SYNC, every heartbeat (the consumer picks the master's), per node RPDO1/2 and SDO requests
  CanFilter filters[3 + 3 * kMaxAxes];
  int nf = 0;
  filters[nf++] = CanFilter{canopen::kCobNmt, 0x7FF, false};
  filters[nf++] = CanFilter{canopen::kCobSync, 0x7FF, false};
  filters[nf++] = CanFilter{canopen::kCobHeartbeat, 0x780, false};
  for (int i = 0; i < count; ++i) {
    const std::uint32_t n = std::uint32_t(o.nodes[std::size_t(i)]);
    filters[nf++] = CanFilter{canopen::kCobRpdo1 + n, 0x7FF, false};
    filters[nf++] = CanFilter{canopen::kCobRpdo2 + n, 0x7FF, false};
    filters[nf++] = CanFilter{canopen::kCobSdoRx + n, 0x7FF, false};
  }
  SocketCanOptions so;
  so.filters = filters;
  so.filter_count = nf;
  SocketCanTransport can;
  if (const int err = can.open(o.iface.c_str(), so)) {
    throw roam_host::InputError("--iface " + o.iface + ": cannot open the CAN interface: " + std::strerror(err));
  }
  if (const int err = install_stop_signals()) {
    throw roam_host::InputError(std::string("roam drive-sim: cannot install the stop signal handlers: ") + std::strerror(err));
  }
  MonotonicClock clock;

  std::cerr << "roam drive-sim: " << count << " CiA 402 drives on " << o.iface << " (nodes";
  for (int n : o.nodes) std::cerr << ' ' << n;
  std::cerr << "), " << o.counts_per_turn << " counts/turn, " << o.vel_units_per_turn_per_s
            << " velocity units per turn/s" << std::endl;

  struct Seen {
    cia402::State state;
    std::uint8_t nmt;
    std::uint64_t emcys;
    std::uint64_t boots;
    std::uint64_t sdo_requests;
  };
  Seen seen[kMaxAxes];
  for (int i = 0; i < count; ++i) {
    seen[i] = Seen{sims[i].state(), 0xFF, 0, sims[i].counters().boots, 0};
  }
  const std::int64_t tick_us = std::int64_t(o.tick_ms * 1000.0) > 0 ? std::int64_t(o.tick_ms * 1000.0) : 1;
  const std::int64_t t0 = clock.now_us();
  const std::int64_t fault_at = t0 + std::int64_t(o.fault_after_s * 1e6);
  bool fault_done = o.fault.empty();
  std::uint64_t unknown = 0;
  std::int64_t next = t0;
  while (!stop_flag().load()) {
    const std::int64_t now = clock.now_us();
    if (o.duration_s > 0 && now - t0 >= std::int64_t(o.duration_s * 1e6)) break;
    if (!fault_done && now >= fault_at) {
      Cia402Sim& d = sims[fault_index];
      std::string what = o.fault;
      if (o.fault == "heartbeat-stop") d.set_heartbeats(false);
      if (o.fault == "silent") d.set_silent(true);
      if (o.fault == "reboot") d.reboot();
      if (o.fault == "drive-fault") {
        d.inject_fault(std::uint16_t(fault_code), can);
        what += " EMCY " + hex(fault_code);
      }
      if (o.fault == "sdo-abort") {
        d.inject_sdo_abort(fault_index_od, fault_sub, fault_code);
        char b[64];
        std::snprintf(b, sizeof b, " on the next access to 0x%04X:%02X with 0x%08X", fault_index_od, fault_sub,
                      fault_code);
        what += b;
      }
      std::cerr << "roam drive-sim: t=" << double(now - t0) * 1e-6 << " s: node " << o.nodes[std::size_t(fault_index)]
                << ": injected fault " << what << std::endl;
      fault_done = true;
    }
    play_hand(hand, double(now - t0) * 1e-6, o.nodes, [&](int i, double turns, double vel) {
      return sims[i].move_by_hand(turns, vel, now);
    });
    check_arm(arm, double(now - t0) * 1e-6, o.nodes,
              [&](int i, double lo, double hi) { return sims[i].limit_position(lo, hi, now); },
              [&](int i) { return sims[i].pos_turns(); });
    roam::port::sim::drain(can, [&](const CanFrame& f) {
      bool mine = f.id == canopen::kCobNmt || f.id == canopen::kCobSync || (f.id & 0x780) == canopen::kCobHeartbeat;
      for (int i = 0; i < count; ++i) {
        const std::uint32_t id = std::uint32_t(o.nodes[std::size_t(i)]);
        mine = mine || f.id == canopen::kCobRpdo1 + id || f.id == canopen::kCobRpdo2 + id ||
               f.id == canopen::kCobSdoRx + id;
        sims[i].on_frame(f, now, can);
      }
      if (!mine) ++unknown;
    });
    for (int i = 0; i < count; ++i) {
      Cia402Sim& d = sims[i];
      d.step(now, can);
      Seen& s = seen[i];
      const Cia402SimCounters& c = d.counters();
      if (o.sdo_delay_ms > 0 && c.sdo_requests != s.sdo_requests) {  // a slow drive: its configuration's progress
        std::cerr << "roam drive-sim: t=" << double(now - t0) * 1e-6 << " s: node " << o.nodes[std::size_t(i)]
                  << ": SDO requests: " << c.sdo_requests << std::endl;
        s.sdo_requests = c.sdo_requests;
      }
      if (d.state() == s.state && d.nmt_state() == s.nmt && c.emcys_sent == s.emcys && c.boots == s.boots) continue;
      std::cerr << "roam drive-sim: t=" << double(now - t0) * 1e-6 << " s: node " << o.nodes[std::size_t(i)] << ": ";
      if (c.boots != s.boots) std::cerr << "rebooted, ";
      if (c.emcys_sent != s.emcys) std::cerr << "EMCY " << hex(d.last_emcy()) << ", ";
      std::cerr << cia402::state_name(d.state()) << ", NMT " << nmt_state_name(d.nmt_state()) << " (statusword "
                << hex(d.statusword()) << ", pos " << d.pos_turns() << " turns)" << std::endl;
      s = Seen{d.state(), d.nmt_state(), c.emcys_sent, c.boots, c.sdo_requests};
    }
    next += tick_us;
    if (next < now) next = now + tick_us;
    clock.sleep_until_us(next);
  }
  for (int i = 0; i < count; ++i) {
    const Cia402Sim& d = sims[i];
    const Cia402SimCounters& c = d.counters();
    std::cout << "node " << o.nodes[std::size_t(i)] << ": " << cia402::state_name(d.state()) << " NMT "
              << nmt_state_name(d.nmt_state()) << " error " << hex(d.object(0x603F, 0)) << " pos " << d.pos_turns()
              << " turns, vel " << d.vel_turns_per_s() << " turns/s; " << c.rpdos << " RPDOs ("
              << c.rpdos_ignored << " ignored), " << c.syncs << " SYNCs, " << c.tpdos_sent << " TPDOs, "
              << c.sdo_requests << " SDO requests (" << c.sdo_aborts << " aborted), " << c.heartbeats_sent
              << " heartbeats, " << c.emcys_sent << " EMCYs, " << c.consumer_timeouts << " heartbeat-consumer timeouts, "
              << c.rpdo_timeouts << " RPDO timeouts, " << c.malformed << " malformed, " << c.boots << " boots; consumer 0x1016:01 "
              << hex(d.object(0x1016, 1)) << ", error register " << hex(d.object(0x1001, 0)) << "\n";
  }
  if (arm != nullptr && arm->clearance) {
    std::cout << "arm: least link clearance " << arm->least_clearance << " m from the --scene obstacles\n";
  }
  const TransportCounters& c = can.counters();
  std::cout << "bus: " << c.rx_frames << " frames received, " << c.tx_frames << " sent, " << c.tx_dropped
            << " dropped, " << c.rx_overflow_drops << " kernel RX drops; " << unknown << " frames for no drive\n";
}

}  // namespace

void add_drive_sim_command(CLI::App& roam) {
  auto o = std::make_shared<DriveSimOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "drive-sim", "Simulated ODrive axes (CAN Simple) or CiA 402 drives on a CAN interface, e.g. vcan0");
  o->cmd = cmd;
  cmd->footer(
      "Each --node is one axis: IDLE / CLOSED_LOOP_CONTROL, velocity control following "
      "Set_Input_Vel with a first-order lag and an acceleration limit, heartbeat and encoder "
      "estimates at the ODrive default rates, and the watchdog (off by default, as on a real "
      "ODrive; --watchdog-timeout-ms: fed by every message to the axis; on expiry "
      "WATCHDOG_TIMER_EXPIRED and IDLE; Clear_Errors clears it). Fault injection: --fault "
      "heartbeat-stop | estimates-stop | silent | axis-error (--fault-error CODE) on "
      "--fault-node after --fault-after-s. Runs until --duration-s or SIGINT/SIGTERM.\n"
      "--protocol cia402: each --node (1..127) is a CiA 402 drive (CANopen): SDO server, NMT, "
      "TPDO1/2 on SYNC, RPDO1/2, the 402 state machine, PV/CSV velocity following; the master "
      "configures its heartbeat (0x1017), master-heartbeat consumer (0x1016) and RPDO timer, "
      "whose expiry sends EMCY 0x8130 / 0x8250 and applies 0x6007 (quick stop). Units: "
      "--counts-per-turn, --vel-units-per-turn-per-s. Fault injection: --fault heartbeat-stop | "
      "silent | reboot (boot-up message, configuration lost) | sdo-abort (--fault-object "
      "INDEX:SUB, --fault-abort-code) | drive-fault (Fault state + EMCY --fault-error, default "
      "0x2310).\n"
      "--play FILE: a hand moves the drives along the demonstrations in real time (the CSV's t) while they "
      "hold no torque (ODrive: not in closed loop; CiA 402: not Operation enabled): turns = x · "
      "--play-turns-per-unit on the --play-axis nodes, after --play-start-delay-s at the first start, with "
      "--play-pause-s between demonstrations (the arm rests at the end, then at the next start); the "
      "estimates (TPDO2) carry the positions, for roam record. Progress goes to stderr.\n"
      "--robot FILE: the drives are the arm's (the file's nodes; no --node), each joint with end stops at its "
      "limits; --play moves the tool (m) by inverse kinematics from the previous joint positions; --scene: a "
      "link entering an obstacle (link clearance < 0) is reported on stderr.\n");
  cmd->add_option("--iface", o->iface, "CAN interface")->capture_default_str();
  cmd->add_option("--protocol", o->protocol, "Drive protocol")
      ->check(CLI::IsMember({"odrive", "cia402"}))
      ->capture_default_str();
  cmd->add_option("--node", o->nodes, "Node ID of an axis, 0..63 (cia402: 1..127; repeat for more axes; not with --robot)");
  cmd->add_option("--start-turns", o->start_turns,
                  "Initial position NODE=TURNS (repeatable; with --robot --play: the pose the hand starts from)");
  cmd->add_option("--vel-limit-turns-per-s", o->vel_limit, "Velocity limit (Set_Limits overrides)")
      ->capture_default_str();
  cmd->add_option("--accel-limit-turns-per-s2", o->accel_limit, "Acceleration limit")->capture_default_str();
  cmd->add_option("--time-constant-ms", o->time_constant_ms, "Velocity lag time constant, >= 0")
      ->capture_default_str();
  cmd->add_option("--heartbeat-ms", o->heartbeat_ms, "Heartbeat period")->capture_default_str();
  cmd->add_option("--encoder-ms", o->encoder_ms, "Encoder estimates period")->capture_default_str();
  cmd->add_option("--watchdog-timeout-ms", o->watchdog_ms, "Watchdog timeout, 0 = off (the ODrive default)")->capture_default_str();
  cmd->add_option("--duration-s", o->duration_s, "Stop after this time, 0 = until a signal")
      ->capture_default_str();
  cmd->add_option("--tick-ms", o->tick_ms, "Simulation step")->capture_default_str();
  cmd->add_option("--fault", o->fault, "Fault to inject")
      ->check(CLI::IsMember({"heartbeat-stop", "estimates-stop", "silent", "axis-error", "reboot", "sdo-abort",
                             "drive-fault"}));
  cmd->add_option("--fault-node", o->fault_node, "Axis of the fault (default: the first --node)");
  cmd->add_option("--fault-after-s", o->fault_after_s, "When to inject the fault")->capture_default_str();
  cmd->add_option("--fault-error", o->fault_error,
                  "Axis error code of --fault axis-error (default 0x200); cia402: EMCY code of --fault "
                  "drive-fault (default 0x2310)");
  roam_cli::add_cia402_unit_options(cmd, o.get());
  cmd->add_option("--fault-object", o->fault_object, "cia402: object INDEX:SUB of --fault sdo-abort")
      ->capture_default_str();
  cmd->add_option("--sdo-delay-ms", o->sdo_delay_ms,
                  "cia402: a slow drive: each SDO reply this late (0..10000 ms; prints the requests' progress)")
      ->capture_default_str();
  cmd->add_option("--fault-abort-code", o->fault_abort_code, "cia402: SDO abort code of --fault sdo-abort")
      ->capture_default_str();
  cmd->add_option("--robot", o->robot, "Robot description file: the drives are its joints' (nodes, end stops at the limits)");
  cmd->add_option("--scene", o->scene, "With --robot: report a link entering one of this scene's obstacles");
  cmd->add_option("--play", o->play,
                  "Demonstrations CSV (demo,t,x,y[,z]) a hand plays on the drives while they hold no torque");
  cmd->add_option("--play-axis", o->play_axes, "--play: task coordinate to node, x=NODE, y=NODE[, z=NODE], in this order");
  cmd->add_option("--play-turns-per-unit", o->play_turns_per_unit,
                  "--play: motor turns per task unit (as roam record --turns-per-unit)");
  cmd->add_option("--play-start-delay-s", o->play_start_delay_s, "--play: hold the first start this long (0..3600 s)")
      ->capture_default_str();
  cmd->add_option("--play-pause-s", o->play_pause_s,
                  "--play: pause between demonstrations; the hand lifts the arm to the next start halfway (0..3600 s)")
      ->capture_default_str();
  cmd->callback([o] { run_drive_sim(*o); });
}

}  // namespace roam_cli
