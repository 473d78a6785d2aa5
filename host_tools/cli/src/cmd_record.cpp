// roam record — kinesthetic teaching: a person moves the robot by hand while the drives stay
// torque-free, and this records the motion as demonstrations for `roam learn --csv`.
//
// The drives are read, never commanded (roam/port/feedback_reader.hpp): ODrive axes are only
// listened to (heartbeat, encoder estimates; nothing is sent to them); CiA 402 drives are
// configured by SDO for TPDOs on SYNC (RPDOs disabled), started, and sent SYNC each cycle —
// never a controlword. A drive that reports a state holding torque (ODrive: anything but IDLE;
// CiA 402: Operation enabled, Quick stop active, Fault reaction active) is refused: recording
// does not start, or ends (exit 3); switching it off instead could drop a gravity-loaded arm.
//
// Each cycle (--rate-hz; CiA 402: one SYNC) the frames received are read in order, and each
// time every drive has reported a new position since the last sample, those positions are one
// sample (t = the newest reception time, kernel timestamp: a late cycle loses none) → task
// space (axis mode: x_k = turns_k / --turns-per-unit, one axis per node as `roam stream
// --axis`) → the demonstration splitter (roam_demonstrations/demo_splitter.hpp). Each
// demonstration is printed as it ends, and --out is rewritten atomically with all of them, so
// a crash loses at most the one in progress.
//
// Exit codes (kExitCodesHelp): 0 stopped (--demos reached, --duration-s, SIGINT/SIGTERM/SIGHUP/
// SIGQUIT) with at least one demonstration written; 2 bad input or set-up error (nothing
// recorded), or --out could not be written at the end; 3 the feedback failed or was refused
// (heartbeat lost, stale positions, a drive holding torque, a reboot, a refused configuration,
// no answer at start-up, bus-off): the demonstrations completed before are written, the one in
// progress is not; 4 stopped normally with no demonstration recorded (--out not written).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "cia402_options.hpp"
#include "cli_options.hpp"
#include "commands.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/feedback_reader.hpp"
#include "roam/port/linux/monotonic_clock.hpp"
#include "roam/port/linux/socketcan_transport.hpp"
#include "roam/port/linux/stop_signals.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam_demonstrations/demo_splitter.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/robot_io.hpp"

namespace roam_cli {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFault = 3;
constexpr int kExitNothingRecorded = 4;
constexpr double kRobotStartSpeed_m_per_s = 0.02;

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 stopped (--demos reached, --duration-s, SIGINT/SIGTERM/SIGHUP/SIGQUIT) with at least "
    "one demonstration written to --out; 2 bad input or set-up error (options, files, the CAN interface, "
    "the --out destination, the signal handlers): nothing recorded; or --out could not be written at the "
    "end; 3 the feedback failed or was refused (heartbeat lost, stale positions, a drive holding torque, "
    "a reboot, a refused configuration, a drive not answering at start-up, bus-off): the demonstrations "
    "completed before are written, the one in progress is discarded; 4 stopped with no demonstration "
    "recorded (--out is not written).\n";

struct RecordOptions : Cia402Units {  // cia402: --counts-per-turn, --vel-units-per-turn-per-s
  std::string iface = "vcan0";
  std::string protocol = "odrive";
  std::vector<std::string> axes;
  std::string robot;
  std::string out;
  double turns_per_unit = 0.0;
  double rate_hz = 100.0;
  double start_speed = 0.0;  // 0: not given
  double rest_speed = 0.0;   // 0: start_speed / 2
  double rest_s = 0.5;
  double window_s = 0.1;
  double min_demo_s = 0.5;
  int demos = 0;
  double duration_s = 0.0;
  double heartbeat_timeout_ms = 250.0;
  double feedback_timeout_ms = 250.0;
  double startup_timeout_ms = 3000.0;
  int master_node = 1;
  int drive_heartbeat_ms = 100;
  int master_heartbeat_ms = 100;
  double sdo_timeout_ms = 100.0;
  const CLI::App* cmd = nullptr;  // which options were given explicitly
  bool cia402() const { return protocol == "cia402"; }
  bool given(const char* option) const { return cmd != nullptr && cmd->count(option) > 0; }
};

constexpr OptionBound kBounds[] = {
    {"--rate-hz", 0, 1000, "Hz", true},
    {"--start-speed", 0, 1e6, "task units/s", true},
    {"--rest-speed", 0, 1e6, "task units/s", false},
    {"--rest-s", 0, 60, "s", true},
    {"--speed-window-s", 0, 10, "s", true},
    {"--min-demo-s", 0, 3600, "s", false},
    {"--demos", 0, 100000, "demonstrations", false},
    {"--duration-s", 0, 604800, "s", false},
    {"--heartbeat-timeout-ms", 0, 10000, "ms", true},
    {"--feedback-timeout-ms", 0, 10000, "ms", true},
    {"--startup-timeout-ms", 0, 60000, "ms", true},
    {"--drive-heartbeat-ms", 1, 5000, "ms", false},
    {"--master-heartbeat-ms", 1, 5000, "ms", false},
    {"--sdo-timeout-ms", 0, 10000, "ms", true},
};

void check_bound(double v, const char* option) { roam_cli::check_bound(kBounds, std::size(kBounds), v, option); }
std::string range_text(const char* option) { return roam_cli::range_text(kBounds, std::size(kBounds), option); }

/// How drive positions become a tool position: which nodes, in which order, and the map.
struct TaskMap {
  int dimension = 2;
  std::vector<int> nodes;          ///< one per drive, in the order to_task takes them
  std::vector<std::string> names;  ///< of each drive's coordinate, for messages
  std::function<void(const double* turns, double* x)> to_task;
  /// Robot mode: the joint coordinates at these turns, and any beyond its limits (a wrong
  /// zero_offset or turns_per_unit shows here first), for the "recording" line.
  std::function<std::string(const double* turns)> describe;
  std::string units = "task units";
};

// --robot ROBOT.json: joint q_k = zero_offset_k + turns_k / turns_per_unit_k (drives in joint
// order), tool = roam::tool_position(chain, q): the forward kinematics `roam stream --robot` uses.
TaskMap robot_map(const RecordOptions& o) {
  for (const char* opt : {"--axis", "--turns-per-unit"}) {
    if (o.given(opt)) {
      throw roam_host::InputError(std::string(opt) + ": not with --robot (the robot file maps each drive to its joint)");
    }
  }
  const roam_host::Robot robot = roam_host::load_robot(o.robot);
  if (o.cia402()) roam_host::check_drive_nodes(robot, 1, 127, "cia402");
  else roam_host::check_drive_nodes(robot, 0, roam::port::odrive::kMaxNodeId, "odrive");
  TaskMap map;
  map.dimension = robot.task_dimension;
  map.units = "m";
  for (const roam_host::RobotDrive& d : robot.drives) map.nodes.push_back(d.node);
  for (const roam_host::RobotJoint& j : robot.joints) map.names.push_back(j.name);
  const std::vector<roam_host::RobotDrive> drives = robot.drives;
  map.to_task = roam_host::visit_chain(robot, [&](const auto& chain) -> std::function<void(const double*, double*)> {
    using Chain = std::decay_t<decltype(chain)>;
    return [chain, drives](const double* turns, double* x) {
      roam::Vector<double, Chain::kJoints> q;
      for (int k = 0; k < Chain::kJoints; ++k) {
        q[k] = roam_host::joint_position_from_turns(drives[std::size_t(k)], turns[k]);
      }
      const roam::Vector<double, Chain::kTaskDim> p = roam::tool_position(chain, q);
      for (int i = 0; i < Chain::kTaskDim; ++i) x[i] = p[i];
    };
  });
  const std::vector<roam_host::RobotJoint> joints = robot.joints;
  map.describe = [drives, joints](const double* turns) {
    std::ostringstream s;
    s << std::setprecision(4) << "joints";
    std::string beyond;
    for (std::size_t k = 0; k < drives.size(); ++k) {
      const double q = roam_host::joint_position_from_turns(drives[k], turns[k]);
      s << (k ? ", " : " ") << joints[k].name << " " << q << " " << roam_host::joint_unit(joints[k].type);
      if (q < joints[k].limits.min || q > joints[k].limits.max) beyond += " " + joints[k].name;
    }
    if (!beyond.empty()) {
      s << "; WARNING: beyond their limits:" << beyond << " (check the robot file's zero_offset and turns_per_unit)";
    }
    return s.str();
  };
  return map;
}

// --axis x=NODE --axis y=NODE [--axis z=NODE] --turns-per-unit K: x_k = turns_k / K.
TaskMap axis_map(const RecordOptions& o) {
  const long min_node = o.cia402() ? 1 : 0;
  const long max_node = o.cia402() ? 127 : roam::port::odrive::kMaxNodeId;
  static const char kNames[] = {'x', 'y', 'z'};
  if (o.axes.size() != 2 && o.axes.size() != 3) {
    throw roam_host::InputError("--axis: give 2 or 3 axes (x=NODE, y=NODE[, z=NODE]), or --robot; got " +
                                std::to_string(o.axes.size()));
  }
  if (!(std::isfinite(o.turns_per_unit) && o.turns_per_unit != 0.0 && std::fabs(o.turns_per_unit) <= 1e6)) {
    throw roam_host::InputError(
        "--turns-per-unit: required with --axis, a finite non-zero number, |value| <= 1e6 (motor turns per task unit)");
  }
  TaskMap map;
  map.dimension = int(o.axes.size());
  for (std::size_t i = 0; i < o.axes.size(); ++i) {
    const std::string& s = o.axes[i];
    char* end = nullptr;
    const long node = s.size() > 2 ? std::strtol(s.c_str() + 2, &end, 10) : -1;
    if (s.size() < 3 || s[0] != kNames[i] || s[1] != '=' || *end != '\0' || node < min_node || node > max_node) {
      throw roam_host::InputError(std::string("--axis: expected ") + kNames[i] + "=NODE with NODE " +
                                  std::to_string(min_node) + ".." + std::to_string(max_node) +
                                  ", in the order x, y[, z] (got \"" + s + "\")");
    }
    for (const int n : map.nodes) {
      if (n == node) throw roam_host::InputError("--axis: node " + std::to_string(node) + " used twice");
    }
    map.nodes.push_back(int(node));
    map.names.push_back(std::string(1, kNames[i]));
  }
  const double k = o.turns_per_unit;
  const int d = map.dimension;
  map.to_task = [k, d](const double* turns, double* x) {
    for (int i = 0; i < d; ++i) x[i] = turns[i] / k;
  };
  return map;
}

std::string point_text(const double* x, int d) {
  std::ostringstream s;
  s << std::setprecision(6) << "(";
  for (int i = 0; i < d; ++i) s << (i ? ", " : "") << x[i];
  s << ")";
  return s.str();
}

std::string fault_text(std::uint32_t faults) {
  char buf[128];
  return roam::port::feedback_fault_names(faults, buf, int(sizeof buf));
}

/// One drive, read through its protocol's reader.
struct Reader {
  int node = 0;
  std::unique_ptr<roam::port::OdriveFeedbackReader> odrive;
  std::unique_ptr<roam::port::Cia402FeedbackReader> cia402;

  void start(std::int64_t now) {
    if (odrive) odrive->start(now);
    else cia402->start(now);
  }
  bool on_frame(const roam::port::CanFrame& f, std::int64_t now) {
    return odrive ? odrive->on_frame(f, now) : cia402->on_frame(f, now);
  }
  void poll(std::int64_t now) {
    if (odrive) odrive->poll(now);
    else cia402->poll(now);
  }
  roam::port::FeedbackReading reading(std::int64_t now) const {
    return odrive ? odrive->reading(now) : cia402->reading(now);
  }
  void stop(std::int64_t now) {
    if (cia402) cia402->stop(now);
  }
  /// The drive's state in words, for messages.
  std::string state_text(const roam::port::FeedbackReading& r) const {
    std::ostringstream s;
    if (odrive) {
      s << roam::port::odrive::axis_state_name(r.drive_state) << ", axis error 0x" << std::hex << r.drive_error;
    } else {
      s << roam::port::cia402::state_name(roam::port::cia402::decode_state(std::uint16_t(r.drive_state)))
        << " (statusword 0x" << std::hex << r.drive_state << std::dec << "), NMT "
        << (cia402->nmt_heard() ? roam::port::canopen::nmt_state_name(cia402->nmt_state()) : "not heard yet");
      if (cia402->emcy_count() > 0) s << ", last EMCY 0x" << std::hex << r.drive_error;
    }
    return s.str();
  }
};

/// Why a reader faulted, in words a user can act on.
std::string fault_message(const Reader& rd, const roam::port::FeedbackReading& r, bool cia402) {
  using namespace roam::port;
  std::ostringstream m;
  m << "node " << rd.node << ": ";
  if (r.faults & kFeedbackFaultPowered) {
    m << "the drive holds torque (" << rd.state_text(r) << "): roam record never commands a drive and never "
      << "switches one off (an arm would drop); make it torque-free and start again ("
      << (cia402 ? "stop the other master, or disable the drive: controlword 0x06 or 0x00"
                 : "stop the other controller, or odrivetool: axis.requested_state = AXIS_STATE_IDLE")
      << ")";
  } else if (r.faults & kFeedbackFaultConfig) {
    const SdoResult& c = rd.cia402->config_result();
    char obj[64];
    std::snprintf(obj, sizeof obj, "0x%04X:%02X", unsigned(c.index), unsigned(c.sub));
    m << "the feedback configuration failed: ";
    if (c.status == SdoStatus::aborted) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%08X", unsigned(c.code));
      m << "SDO abort on " << obj << ", abort code " << code << " (" << canopen::sdo_abort_name(c.code) << ")";
    } else if (c.status == SdoStatus::timed_out) {
      m << "no SDO reply for " << obj << " within --sdo-timeout-ms";
    } else if (c.status == SdoStatus::tx_failed) {
      m << "could not send the SDO write of " << obj;
    } else {
      m << "not finished within --startup-timeout-ms";
    }
  } else if (r.faults & kFeedbackFaultRebooted) {
    m << "the drive rebooted (boot-up message): its TPDO configuration is gone";
  } else if (r.faults & kFeedbackFaultNotOperational) {
    m << "the drive left NMT operational (another master?): no more TPDOs";
  } else if (r.faults & kFeedbackFaultHeartbeatLost) {
    m << "heartbeat lost (none within --heartbeat-timeout-ms)";
  } else {
    m << fault_text(r.faults);
  }
  return m.str();
}

int record_exit_code(bool fault, std::size_t demos, bool written) {
  if (fault) return kExitFault;
  if (demos > 0 && !written) return kExitBadInput;
  if (demos == 0) return kExitNothingRecorded;
  return 0;
}

void validate(const RecordOptions& o) {
  if (o.cia402()) {
    check_cia402_units(o);
    if (o.master_node < 1 || o.master_node > 127) throw roam_host::InputError("--master-node: 1..127");
    check_bound(o.drive_heartbeat_ms, "--drive-heartbeat-ms");
    check_bound(o.master_heartbeat_ms, "--master-heartbeat-ms");
    check_bound(o.sdo_timeout_ms, "--sdo-timeout-ms");
    if (o.heartbeat_timeout_ms <= double(o.drive_heartbeat_ms)) {
      throw roam_host::InputError("--heartbeat-timeout-ms: must exceed --drive-heartbeat-ms");
    }
  } else {
    for (const char* opt : {"--counts-per-turn", "--vel-units-per-turn-per-s", "--master-node", "--drive-heartbeat-ms",
                            "--master-heartbeat-ms", "--sdo-timeout-ms"}) {
      if (o.given(opt)) throw roam_host::InputError(std::string(opt) + ": only with --protocol cia402");
    }
  }
  if (o.out.empty()) throw roam_host::InputError("--out: required");
  check_bound(o.rate_hz, "--rate-hz");
  if (o.given("--start-speed")) check_bound(o.start_speed, "--start-speed");
  check_bound(o.rest_speed, "--rest-speed");
  check_bound(o.rest_s, "--rest-s");
  check_bound(o.window_s, "--speed-window-s");
  check_bound(o.min_demo_s, "--min-demo-s");
  check_bound(o.demos, "--demos");
  check_bound(o.duration_s, "--duration-s");
  check_bound(o.heartbeat_timeout_ms, "--heartbeat-timeout-ms");
  check_bound(o.feedback_timeout_ms, "--feedback-timeout-ms");
  check_bound(o.startup_timeout_ms, "--startup-timeout-ms");
  if (o.window_s * o.rate_hz < 2.0 - 1e-9) {
    throw roam_host::InputError("--speed-window-s: must span at least 2 cycles of --rate-hz (>= " +
                                std::to_string(2.0 / o.rate_hz) + " s)");
  }
}

void run_record(const RecordOptions& o) {
  using namespace roam::port;
  if (o.protocol != "odrive" && o.protocol != "cia402") {
    throw roam_host::InputError("--protocol: \"odrive\" or \"cia402\" (got \"" + o.protocol + "\")");
  }
  validate(o);
  const TaskMap map = o.robot.empty() ? axis_map(o) : robot_map(o);
  if (!o.given("--start-speed") && o.robot.empty()) {
    throw roam_host::InputError("--start-speed: required with --axis (task units/s: choose it above the encoder noise, "
                                "about a tenth of a deliberate motion's speed)");
  }
  const double start_speed = o.given("--start-speed") ? o.start_speed : kRobotStartSpeed_m_per_s;
  if (o.rest_speed > start_speed) {
    throw roam_host::InputError("--rest-speed: must be <= --start-speed (" + std::to_string(start_speed) + ")");
  }
  if (o.cia402()) {
    for (const int n : map.nodes) {
      if (n == o.master_node) {
        throw roam_host::InputError(std::string(o.robot.empty() ? "--axis" : "--master-node") + ": node " +
                                    std::to_string(n) + " is both a drive and the master's own node ID (--master-node " +
                                    std::to_string(o.master_node) + ")");
      }
    }
  }
  check_output_destination(o.out, "--out");
  roam_host::SplitterConfig sc;
  sc.dimension = map.dimension;
  sc.start_speed = start_speed;
  sc.rest_speed = o.rest_speed;
  sc.rest_s = o.rest_s;
  sc.window_s = o.window_s;
  sc.min_duration_s = o.min_demo_s;
  sc.max_preroll_s = std::max(1.0, o.window_s);
  sc.max_demos = o.demos;
  roam_host::DemoSplitter splitter(sc);

  // From here on a signal stops the recording (and the file is written) instead of killing it.
  if (const int err = install_stop_signals()) {
    throw roam_host::InputError(std::string("roam record: cannot install the stop signal handlers "
                                            "(SIGINT, SIGTERM, SIGHUP, SIGQUIT): ") + std::strerror(err));
  }
  const int count = int(map.nodes.size());
  std::vector<CanFilter> filters;
  for (const int node : map.nodes) {
    const std::uint8_t n = std::uint8_t(node);
    if (o.cia402()) {
      for (const std::uint32_t cob : canopen::kDriveToMasterCobs) {
        filters.push_back(CanFilter{cob + n, 0x7FF, false});
      }
    } else {
      filters.push_back(CanFilter{odrive::make_id(n, odrive::kHeartbeat), 0x7FF, false});
      filters.push_back(CanFilter{odrive::make_id(n, odrive::kEncoderEstimates), 0x7FF, false});
    }
  }
  SocketCanOptions so;
  so.filters = filters.data();
  so.filter_count = int(filters.size());
  if (o.cia402()) so.sndbuf_frames = 2 * (2 * count + CanopenMaster::kMaxBurstFrames);  // NMT + SDO each, SYNC + heartbeat
  SocketCanTransport can;
  if (const int err = can.open(o.iface.c_str(), so)) {
    throw roam_host::InputError("--iface " + o.iface + ": cannot open the CAN interface: " + std::strerror(err));
  }
  std::unique_ptr<CanopenMaster> master;
  if (o.cia402()) {
    CanopenMasterConfig mc;
    mc.node_id = std::uint8_t(o.master_node);
    mc.sync_period_us = 0;  // one SYNC per cycle: the TPDOs answer it
    mc.heartbeat_period_us = std::int64_t(o.master_heartbeat_ms) * 1000;
    master = std::make_unique<CanopenMaster>(can, mc);
  }
  std::vector<Reader> readers(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    Reader& rd = readers[std::size_t(k)];
    rd.node = map.nodes[std::size_t(k)];
    if (o.cia402()) {
      Cia402FeedbackConfig c;
      c.node_id = std::uint8_t(rd.node);
      c.counts_per_turn = o.counts_per_turn;
      c.vel_units_per_turn_per_s = o.vel_units_per_turn_per_s;
      c.producer_heartbeat_ms = std::uint16_t(o.drive_heartbeat_ms);
      c.heartbeat_timeout_us = std::int64_t(o.heartbeat_timeout_ms * 1000.0);
      c.sdo_timeout_us = std::int64_t(o.sdo_timeout_ms * 1000.0);
      c.configure_timeout_us = std::int64_t(o.startup_timeout_ms * 1000.0);
      rd.cia402 = std::make_unique<Cia402FeedbackReader>(can, c);
      if (!rd.cia402->configured()) {
        throw roam_host::InputError("--counts-per-turn/--vel-units-per-turn-per-s: invalid CiA 402 units for node " +
                                    std::to_string(rd.node));
      }
    } else {
      OdriveFeedbackConfig c;
      c.node_id = std::uint8_t(rd.node);
      c.heartbeat_timeout_us = std::int64_t(o.heartbeat_timeout_ms * 1000.0);
      rd.odrive = std::make_unique<OdriveFeedbackReader>(c);
    }
  }

  std::cout << std::setprecision(6) << "roam record: " << count << (o.cia402() ? " CiA 402 drives" : " ODrive axes")
            << " on " << o.iface << " (nodes";
  for (const int n : map.nodes) std::cout << ' ' << n;
  std::cout << "), read only" << (o.cia402() ? " (SDO, NMT and SYNC; no RPDO)" : " (nothing is sent)") << "; "
            << o.rate_hz << " Hz; a demonstration starts above " << start_speed << " " << map.units << "/s and ends after "
            << o.rest_s << " s below " << splitter.config().rest_speed << " " << map.units << "/s" << std::endl;

  MonotonicClock clock;
  const std::int64_t t0 = clock.now_us();
  for (Reader& rd : readers) rd.start(t0);
  const std::int64_t period_us = std::max<std::int64_t>(1, std::llround(1e6 / o.rate_hz));
  const std::int64_t startup_us = std::int64_t(o.startup_timeout_ms * 1000.0);
  const std::int64_t feedback_timeout_us = std::int64_t(o.feedback_timeout_ms * 1000.0);
  const std::uint64_t bus_off_at_start = can.counters().bus_off_events;

  enum class Why { signal, demos, duration, fault };
  Why why = Why::signal;
  bool recording = false;
  std::int64_t record_t0 = 0;
  std::string error;  // the fault, for stderr
  std::vector<std::int64_t> last_stamp(static_cast<std::size_t>(count), INT64_MIN);
  std::vector<double> turns(static_cast<std::size_t>(count)), x(static_cast<std::size_t>(map.dimension));
  std::uint64_t samples = 0, cycles = 0;
  std::string write_error;
  std::size_t written = 0;  // demonstrations in --out
  const auto write_out = [&]() {
    roam_host::DemonstrationSet set;
    set.dimension = map.dimension;
    set.demos = splitter.demos();
    try {
      roam_host::write_demonstration_csv(o.out, set);
      written = set.demos.size();
      write_error.clear();
    } catch (const std::exception& e) {
      write_error = std::string("roam record: error: --out: ") + e.what();
      std::cerr << write_error << std::endl;
    }
  };
  const auto report = [&](roam_host::SplitEvent ev, double t_s) {
    const std::size_t n = splitter.demos().size();
    if (ev == roam_host::SplitEvent::started) {
      std::cout << "t=" << t_s << " s: demo " << n + 1 << " started" << std::endl;
    } else if (ev == roam_host::SplitEvent::ended) {
      const roam_host::Demonstration& d = splitter.demos().back();
      const int dim = map.dimension;
      std::cout << "demo " << n << ": " << d.t.back() << " s, " << d.size() << " samples, length "
                << roam_host::path_length(d, dim) << " " << map.units << ", from " << point_text(d.position.data(), dim)
                << " to " << point_text(d.position.data() + (d.size() - 1) * std::size_t(dim), dim) << std::endl;
      write_out();
    } else if (ev == roam_host::SplitEvent::dropped) {
      std::cout << "t=" << t_s << " s: ignored a motion of " << splitter.last_dropped_duration_s()
                << " s (shorter than --min-demo-s " << o.min_demo_s << ")" << std::endl;
    }
  };

  // One sample when every drive has reported a new position since the last one; t = the newest
  // reception time (kernel timestamp).
  const auto take_sample = [&](std::int64_t now) {
    if (splitter.done()) return;
    std::int64_t stamp = INT64_MIN;
    for (std::size_t k = 0; k < readers.size(); ++k) {
      const FeedbackReading r = readers[k].reading(now);
      const std::int64_t st = now - r.position_age_us;
      if (!r.ready || st <= last_stamp[k]) return;
      stamp = std::max(stamp, st);
      turns[k] = r.pos_turns;
    }
    for (std::size_t k = 0; k < readers.size(); ++k) last_stamp[k] = now - readers[k].reading(now).position_age_us;
    map.to_task(turns.data(), x.data());
    const double t_s = double(stamp - t0) * 1e-6;
    ++samples;
    report(splitter.push(t_s, x.data()), t_s);
  };

  std::int64_t next = t0;
  while (true) {
    const std::int64_t now = clock.now_us();
    ++cycles;
    CanFrame f;
    for (int n = 0; n < 4096 && can.receive(&f, 0) == RxStatus::frame; ++n) {
      for (Reader& rd : readers) {
        if (!rd.on_frame(f, now)) continue;
        if (recording) take_sample(now);  // every position in order: none skipped by a late cycle
        break;
      }
    }
    if (master) master->service(now);
    for (Reader& rd : readers) rd.poll(now);

    // ---- faults: the first one ends it ----
    for (const Reader& rd : readers) {
      const FeedbackReading r = rd.reading(now);
      if (r.faults != 0) {
        error = fault_message(rd, r, o.cia402());
        break;
      }
      if (recording && r.position_age_us > feedback_timeout_us) {
        error = "node " + std::to_string(rd.node) + ": stale feedback: the newest position is " +
                (r.position_age_us == kAgeNever ? std::string("missing")
                                                : std::to_string(r.position_age_us / 1000) + " ms old") +
                " (--feedback-timeout-ms " + std::to_string(std::llround(o.feedback_timeout_ms)) + ")";
        break;
      }
    }
    if (error.empty() && can.counters().bus_off_events != bus_off_at_start) error = "the bus went off (bus-off)";
    if (error.empty() && !recording && now - t0 > startup_us) {
      std::ostringstream m;
      m << "no feedback within --startup-timeout-ms " << std::llround(o.startup_timeout_ms) << " from node";
      for (const Reader& rd : readers) {
        if (!rd.reading(now).ready) m << ' ' << rd.node;
      }
      m << (o.cia402() ? " (no heartbeat, TPDO1 or TPDO2 after the configuration)" : " (no heartbeat or encoder estimate)");
      error = m.str();
    }
    if (!error.empty()) {
      why = Why::fault;
      break;
    }

    if (!recording) {
      bool all = true;
      for (const Reader& rd : readers) all = all && rd.reading(now).ready;
      if (all) {
        recording = true;
        record_t0 = now;
        for (std::size_t k = 0; k < readers.size(); ++k) last_stamp[k] = now - readers[k].reading(now).position_age_us;
        std::cout << "recording";
        for (const Reader& rd : readers) std::cout << "; node " << rd.node << ": " << rd.state_text(rd.reading(now));
        if (map.describe) {
          for (std::size_t k = 0; k < readers.size(); ++k) turns[k] = readers[k].reading(now).pos_turns;
          map.to_task(turns.data(), x.data());
          std::cout << "; " << map.describe(turns.data()) << "; tool at " << point_text(x.data(), map.dimension) << " m";
        }
        std::cout << std::endl;
      }
    }
    if (recording) {
      if (splitter.done()) {
        why = Why::demos;
        break;
      }
      if (o.duration_s > 0 && now - record_t0 >= std::int64_t(o.duration_s * 1e6)) {
        why = Why::duration;
        break;
      }
    }
    if (stop_flag().load()) {
      why = Why::signal;
      break;
    }
    next += period_us;
    if (next < now) next = now + period_us;  // late: skip, don't burst
    clock.sleep_until_us(next);
  }
  const std::int64_t t_end = clock.now_us();
  for (Reader& rd : readers) rd.stop(t_end);

  if (splitter.in_demo()) {
    if (why == Why::fault) {
      std::cout << "the demonstration in progress was discarded (the feedback failed during it)" << std::endl;
    } else {
      report(splitter.finish(), double(t_end - t0) * 1e-6);
    }
  }
  const std::size_t demos = splitter.demos().size();
  if (demos > 0 && written != demos) write_out();
  std::size_t total = 0;
  for (const roam_host::Demonstration& d : splitter.demos()) total += d.size();

  static const char* const kWhy[] = {"signal", "--demos reached", "--duration-s", "fault"};
  std::cout << "roam record: stopped: " << kWhy[int(why)] << " after " << double(t_end - t0) * 1e-6 << " s; "
            << demos << " demonstrations (" << total << " samples of " << samples << " recorded";
  if (splitter.dropped_count() > 0) std::cout << ", " << splitter.dropped_count() << " short motions ignored";
  std::cout << ")";
  if (demos > 0 && write_error.empty()) std::cout << " written to " << o.out;
  if (demos == 0) std::cout << "; nothing written";
  std::cout << "\n";
  for (const Reader& rd : readers) {
    const FeedbackReading r = rd.reading(t_end);
    std::cout << "node " << rd.node << ": " << rd.state_text(r) << "; position " << r.pos_turns << " turns";
    if (r.faults) std::cout << "; faults: " << fault_text(r.faults);
    std::cout << "\n";
  }
  const TransportCounters& tc = can.counters();
  std::cout << "bus " << o.iface << ": " << bus_state_name(can.state()) << "; rx " << tc.rx_frames << ", tx "
            << tc.tx_frames << ", tx dropped " << tc.tx_dropped << ", kernel rx drops " << tc.rx_overflow_drops
            << "; cycles " << cycles << "\n";
  if (master) {
    std::cout << "master node " << o.master_node << ": SYNCs " << master->counters().syncs << ", heartbeats "
              << master->counters().heartbeats << "\n";
  }
  std::cout.flush();
  if (!error.empty()) std::cerr << "roam record: error: " << error << "\n" << std::flush;
  if (!write_error.empty()) std::cerr << write_error << "\n" << std::flush;
  const int code = record_exit_code(why == Why::fault, demos, write_error.empty() && written == demos);
  if (code != 0) std::exit(code);
}

}  // namespace

void add_record_command(CLI::App& roam) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "record", "Record demonstrations while a person moves the robot by hand (the drives stay torque-free)");
  o->cmd = cmd;
  cmd->footer(
      "The drives are read, never commanded. ODrive: only listened to (heartbeat, encoder estimates); an "
      "axis must be IDLE. CiA 402: configured by SDO for TPDO1/TPDO2 on SYNC with RPDOs disabled and no "
      "master heartbeat consumer, started, sent SYNC each cycle, never a controlword; a drive must not be "
      "in Operation enabled. A drive holding torque is refused, never switched off (an arm would drop).\n"
      "Axis mode: x_k = motor turns / --turns-per-unit, one axis per node (as roam stream --axis). Robot mode "
      "(--robot): q_k = zero_offset + motor turns / turns_per_unit of each joint's drive, the tool position by "
      "forward kinematics, in m. "
      "A sample is taken each time every drive has reported a new position (t: its reception time), so the "
      "sample rate is the drives' feedback rate (ODrive: axis.config.can.encoder_rate_ms; cia402: --rate-hz). "
      "Splitting: the speed is the displacement over --speed-window-s divided by it; a demonstration "
      "starts above --start-speed, begins where the hand rested before, and ends after --rest-s below "
      "--rest-speed (default half the start speed), its rest tail trimmed; motions shorter than "
      "--min-demo-s are ignored. Each demonstration is printed as it ends and --out (demo,t,x,y[,z], what "
      "roam learn --csv reads; it derives the velocities by forward differences) is rewritten atomically. "
      "SIGINT/SIGTERM/SIGHUP/SIGQUIT: the recording stops, a demonstration in progress is kept if it is "
      "at least --min-demo-s long.\n" +
      std::string(kExitCodesHelp));
  cmd->add_option("--iface", o->iface, "CAN interface")->capture_default_str();
  cmd->add_option("--protocol", o->protocol, "Drive protocol: odrive (CAN Simple) or cia402 (CANopen)")
      ->check(CLI::IsMember({"odrive", "cia402"}))
      ->capture_default_str();
  cmd->add_option("--axis", o->axes, "Axis to node: x=NODE, y=NODE[, z=NODE], in this order");
  cmd->add_option("--turns-per-unit", o->turns_per_unit, "With --axis: motor turns per task-space unit (sign: direction)");
  cmd->add_option("--robot", o->robot,
                  "Robot description file (JSON): the drives are its joints', the tool position is the forward kinematics");
  cmd->add_option("--out", o->out, "Demonstrations CSV to write (demo,t,x,y[,z])")->required();
  cmd->add_option("--rate-hz", o->rate_hz, "Feedback cycle rate (cia402: the SYNC rate)" + range_text("--rate-hz"))
      ->capture_default_str();
  cmd->add_option("--start-speed", o->start_speed,
                  "A demonstration starts above this tool speed, task units/s (required with --axis; --robot: 0.02 m/s)" +
                      range_text("--start-speed"));
  cmd->add_option("--rest-speed", o->rest_speed,
                  "Below this tool speed the tool rests, task units/s (0: half --start-speed)" + range_text("--rest-speed"))
      ->capture_default_str();
  cmd->add_option("--rest-s", o->rest_s, "Resting this long ends a demonstration" + range_text("--rest-s"))
      ->capture_default_str();
  cmd->add_option("--speed-window-s", o->window_s, "The speed's averaging window (at least 2 cycles)" +
                                                       range_text("--speed-window-s"))
      ->capture_default_str();
  cmd->add_option("--min-demo-s", o->min_demo_s, "Shorter motions are not demonstrations" + range_text("--min-demo-s"))
      ->capture_default_str();
  cmd->add_option("--demos", o->demos, "Stop after this many demonstrations, 0 = no limit" + range_text("--demos"))
      ->capture_default_str();
  cmd->add_option("--duration-s", o->duration_s, "Stop after recording this long, 0 = no limit" + range_text("--duration-s"))
      ->capture_default_str();
  cmd->add_option("--heartbeat-timeout-ms", o->heartbeat_timeout_ms, "Heartbeat loss after" + range_text("--heartbeat-timeout-ms"))
      ->capture_default_str();
  cmd->add_option("--feedback-timeout-ms", o->feedback_timeout_ms,
                  "Positions older than this while recording are a fault" + range_text("--feedback-timeout-ms"))
      ->capture_default_str();
  cmd->add_option("--startup-timeout-ms", o->startup_timeout_ms,
                  "Every drive must answer (cia402: be configured) within" + range_text("--startup-timeout-ms"))
      ->capture_default_str();
  add_cia402_unit_options(cmd, o.get());
  cmd->add_option("--master-node", o->master_node, "cia402: the master's node ID (its heartbeat)")->capture_default_str();
  cmd->add_option("--drive-heartbeat-ms", o->drive_heartbeat_ms,
                  "cia402: drive heartbeat period written to 0x1017" + range_text("--drive-heartbeat-ms"))
      ->capture_default_str();
  cmd->add_option("--master-heartbeat-ms", o->master_heartbeat_ms, "cia402: the master's heartbeat period" +
                                                                       range_text("--master-heartbeat-ms"))
      ->capture_default_str();
  cmd->add_option("--sdo-timeout-ms", o->sdo_timeout_ms, "cia402: SDO reply timeout during configuration" +
                                                             range_text("--sdo-timeout-ms"))
      ->capture_default_str();
  cmd->callback([o] { run_record(*o); });
}

}  // namespace roam_cli
