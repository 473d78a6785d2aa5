// roam stream — closes the loop over CAN: streams velocity commands from a learned model (with
// optional obstacles) or a scene to ODrive axes (or, --protocol cia402, CiA 402 drives through
// Cia402Drive and the CanopenMaster's SYNC + heartbeat) until the attractor is reached (or
// --duration-s), then stops the drives (zero, then idle) and prints a summary: why it stopped,
// final error, cycles, overruns, cycle-time statistics, faults and bus counters.
//
// The loop is roam::port::Streamer (roam/port/streamer.hpp) on SocketCAN; the field is the one
// `roam field` / `roam rollout` evaluate (model_field.hpp). Exit codes (kExitCodesHelp, decided
// in stream_exit_code()): 0 stopped normally (goal, duration, SIGINT/SIGTERM/SIGHUP/SIGQUIT) and
// the drives confirmed idle; 3 a latched fault, or the drives not confirmed idle after the stop;
// 2 bad input or set-up (nothing armed), or the --log could not be written at the end.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <unistd.h>

#include "arm_field.hpp"
#include "cia402_options.hpp"
#include "cli_options.hpp"
#include "commands.hpp"
#include "roam_schema/model_field.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/linux/monotonic_clock.hpp"
#include "roam/port/linux/realtime.hpp"
#include "roam/port/linux/socketcan_transport.hpp"
#include "roam/port/linux/stop_signals.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/streamer.hpp"
#include "roam_schema/csv_io.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/robot_io.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_cli {

namespace {

constexpr int kExitFault = 3;
constexpr int kExitBadInput = 2;
constexpr double kMaxLogSeconds = 600.0;  // the log keeps at most the first 10 min
constexpr std::int64_t kSettleUs = 1'000'000;  // after the stop: the least wait for its confirmation
constexpr double kRobotDefaultTolerance_m = 0.01;  // --robot without --tolerance: 1 cm

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 stopped (goal, --duration-s, SIGINT/SIGTERM/SIGHUP/SIGQUIT) and every drive "
    "confirmed idle by its heartbeat (cia402: pre-operational and the 0x1016 consumer cleared; "
    "a drive never started needs no confirmation); 2 bad input or set-up error (options, files, "
    "the CAN interface, the --log destination, the signal handlers): nothing was armed; or, after "
    "a clean stop, the --log could not be written; 3 a latched fault (including a refused "
    "configuration), or the drives NOT confirmed idle after the stop (a fault wins over a log "
    "write failure, which is still reported).\n";

// The exit code of a stream that ran, in one place: a fault or an unconfirmed stop is 3, and
// neither is ever masked by a log write failure (2).
int stream_exit_code(roam::port::StopReason why, bool idle_confirmed, bool log_written) {
  if (why == roam::port::StopReason::fault || !idle_confirmed) return kExitFault;
  if (!log_written) return kExitBadInput;
  return 0;
}

struct StreamOptions : roam_cli::Cia402Units {  // cia402: --counts-per-turn, --vel-units-per-turn-per-s
  std::string iface = "vcan0";
  std::string protocol = "odrive";
  std::vector<std::string> axes;
  std::string robot;  // --robot: one drive per joint, the field at the tool point
  std::string model, obstacles, scene, method, log;
  double rate_hz = 500.0;
  double turns_per_unit = 0.0;
  double duration_s = 0.0;
  double max_vel = 2.0;
  double max_accel = 20.0;
  double tolerance = 1.0;
  double heartbeat_timeout_ms = 250.0;
  double stale_ms = 50.0;
  double feedback_timeout_ms = 250.0;
  double setpoint_timeout_ms = 100.0;
  int tx_failure_limit = 64;  // refused sends in a row that latch tx-failure
  double arm_timeout_ms = 1000.0;
  double current_limit_a = 0.0;
  double drive_watchdog_ms = 200.0;     // odrive: the drives' axis.config.watchdog_timeout
  bool no_drive_watchdog_check = false; // odrive: skip the watchdog proof at arm time
  int rt_priority = 0;
  bool mlock = false;
  bool allow_no_drive_side_timeout = false;  // cia402: both drive-side timeouts 0 accepted
  // cia402
  std::string mode = "pv";
  int master_node = 1;
  int drive_heartbeat_ms = 100;
  int master_heartbeat_ms = 100;
  int master_heartbeat_timeout_ms = 300;
  int rpdo_timeout_ms = 100;
  double sdo_timeout_ms = 100.0;
  double link_lookahead_s = 0.1;  // --robot: links checked this far ahead along the command
  const CLI::App* cmd = nullptr;  // which options were given explicitly
  bool given(const char* opt) const { return cmd != nullptr && cmd->count(opt) > 0; }
  bool cia402() const { return protocol == "cia402"; }
};

// One drive: its name (x/y/z, or the robot's joint), node, and position scaling:
// coordinate = offset_units + motor turns / turns_per_unit.
struct Axis {
  std::string name;
  int node;
  double turns_per_unit;
  double offset_units;
};

// The documented ranges of the number options (docs/can.md §1.1, --help): every timeout and
// rate has an upper bound, so no int64(ms · 1000) overflows and no check is off by being huge.
constexpr OptionBound kBounds[] = {
    {"--rate-hz", 0, 10000, "Hz", true},
    {"--duration-s", 0, 604800, "s", false},
    {"--max-vel-turns-per-s", 0, 10000, "turns/s", true},
    {"--max-accel-turns-per-s2", 0, 1e6, "turns/s^2", true},
    {"--tolerance", 0, 1e6, "task units", false},
    {"--heartbeat-timeout-ms", 0, 10000, "ms", true},
    {"--stale-ms", 0, 10000, "ms", true},
    {"--feedback-timeout-ms", 0, 10000, "ms", true},
    {"--setpoint-timeout-ms", 0, 10000, "ms", true},
    {"--arm-timeout-ms", 0, 60000, "ms", true},
    {"--sdo-timeout-ms", 0, 10000, "ms", true},
    {"--drive-heartbeat-ms", 1, 5000, "ms", false},
    {"--master-heartbeat-ms", 1, 5000, "ms", false},
    {"--master-heartbeat-timeout-ms", 0, 10000, "ms", false},
    {"--rpdo-timeout-ms", 0, 10000, "ms", false},
    {"--current-limit-a", 0, 1000, "A", true},
    {"--drive-watchdog-ms", 1, 10000, "ms", false},
    {"--tx-failure-limit", 1, 1000000, "refused sends", false},
    {"--link-lookahead-s", 0, 10, "s", false},
};

void check_bound(double v, const char* option) { roam_cli::check_bound(kBounds, std::size(kBounds), v, option); }
// " (LO..HI UNIT)" for an option's --help text.
std::string range_text(const char* option) { return roam_cli::range_text(kBounds, std::size(kBounds), option); }

// --log: checked before anything is armed (a missing directory or a read-only one must not be
// found only at the end, where its error would hide the run's exit code): a file can be
// created next to the destination, as the final atomic write does, and the destination is no
// directory.
void check_log_destination(const std::string& log) {
  if (log.empty()) return;
  namespace fs = std::filesystem;
  const fs::path dest(log);
  std::error_code ec;
  if (fs::is_directory(dest, ec)) throw roam_host::InputError("--log " + log + ": is a directory");
  if (dest.filename().empty()) throw roam_host::InputError("--log " + log + ": not a file name");
  const fs::path dir = dest.parent_path().empty() ? fs::path(".") : dest.parent_path();
  if (!fs::is_directory(dir, ec)) {
    throw roam_host::InputError("--log " + log + ": directory " + dir.string() + " does not exist");
  }
  const fs::path probe = dir / ("." + dest.filename().string() + ".probe." + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) {
    throw roam_host::InputError("--log " + log + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
  }
  std::fclose(f);
  fs::remove(probe, ec);
}

std::vector<Axis> parse_axes(const std::vector<std::string>& specs, int dimension, const StreamOptions& o) {
  const long min_node = o.cia402() ? 1 : 0;
  const long max_node = o.cia402() ? 127 : roam::port::odrive::kMaxNodeId;
  static const char kNames[] = {'x', 'y', 'z'};
  if (int(specs.size()) != dimension) {
    throw roam_host::InputError("--axis: the field is " + std::to_string(dimension) + "D, so give " +
                                std::to_string(dimension) + " axes (x=NODE, y=NODE" +
                                (dimension == 3 ? ", z=NODE" : "") + "), got " + std::to_string(specs.size()));
  }
  std::vector<Axis> axes;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::string& s = specs[i];
    char* end = nullptr;
    const long node = s.size() > 2 ? std::strtol(s.c_str() + 2, &end, 10) : -1;
    if (s.size() < 3 || s[0] != kNames[i] || s[1] != '=' || *end != '\0' || node < min_node ||
        node > max_node) {
      throw roam_host::InputError(std::string("--axis: expected ") + kNames[i] + "=NODE with NODE " +
                                  std::to_string(min_node) + ".." + std::to_string(max_node) +
                                  ", in the order x, y[, z] (got \"" + s + "\")");
    }
    if (o.cia402() && node == o.master_node) {
      throw roam_host::InputError("--axis: node " + std::to_string(node) + " is the master's own node ID (--master-node)");
    }
    for (const Axis& a : axes) {
      if (a.node == node) throw roam_host::InputError("--axis: node " + std::to_string(node) + " used twice");
    }
    axes.push_back({std::string(1, kNames[i]), int(node), o.turns_per_unit, 0.0});
  }
  return axes;
}

template <int D>
struct ModelFieldFn {
  const roam_host::ModelField<D>* field;
  bool operator()(const double* x, double* v) const {
    const roam::Result<double, D> r = (*field)(Eigen::Map<const roam::Vector<double, D>>(x));
    for (int k = 0; k < D; ++k) v[k] = r.velocity[k];
    return r.ok();
  }
};

template <int D>
struct SceneFieldFn {
  const roam_host::Scene<D>* scene;
  bool operator()(const double* x, double* v) const {
    const roam::Result<double, D> r = roam::evaluate(*scene, roam::Vector<double, D>(Eigen::Map<const roam::Vector<double, D>>(x)));
    for (int k = 0; k < D; ++k) v[k] = r.velocity[k];
    return r.ok();
  }
};

std::string fault_names(std::uint32_t faults) {
  char buf[160];
  return roam::port::drive_fault_names(faults, buf, int(sizeof buf));
}

std::string stats_line(const roam::port::CycleStats& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << "mean " << s.mean_us() << " us, p99 " << s.percentile_us(0.99)
    << " us, max " << s.max_us() << " us";
  return o.str();
}

using roam::port::canopen::nmt_state_name;


// Why a CiA 402 drive's start-up configuration failed, or "" if it did not.
std::string config_failure(const roam::port::Cia402Drive& d, const std::string& axis) {
  using roam::port::SdoStatus;
  const roam::port::SdoResult& r = d.config_result();
  if (r.status != SdoStatus::aborted && r.status != SdoStatus::timed_out && r.status != SdoStatus::tx_failed) {
    return "";
  }
  char obj[96];
  std::snprintf(obj, sizeof obj, "object 0x%04X:%02X (start-up write %d of %d", unsigned(r.index), unsigned(r.sub),
                r.step + 1, d.startup_writes().size());
  std::string value;
  if (r.step >= 0 && r.step < d.startup_writes().size()) {
    char b[48];
    std::snprintf(b, sizeof b, ", value 0x%X", unsigned(d.startup_writes()[r.step].value));
    value = b;
  }
  std::ostringstream m;
  m << "roam stream: error: axis " << axis << " (node " << int(d.node_id()) << "): configuration failed: ";
  if (r.status == SdoStatus::aborted) {
    char c[16];
    std::snprintf(c, sizeof c, "0x%08X", unsigned(r.code));
    m << "SDO abort on " << obj << value << "), abort code " << c << " (" << roam::port::canopen::sdo_abort_name(r.code) << ")";
  } else if (r.status == SdoStatus::timed_out) {
    m << "no SDO reply for " << obj << value << ") within --sdo-timeout-ms";
  } else {
    m << "could not send the SDO write of " << obj << value << ")";
  }
  return m.str();
}

// The summary line of an ODrive axis's watchdog proof ("drive watchdog: ..."), and, after a
// newline, the error message when the proof refused the axis.
std::string watchdog_proof_line(const roam::port::OdriveDrive& d, const std::string& axis) {
  using roam::port::WatchdogProof;
  const WatchdogProof p = d.watchdog_proof();
  const double ms = double(d.watchdog_proof_us()) * 1e-3;
  const double wd_ms = double(d.config().watchdog_timeout_us) * 1e-3;
  std::ostringstream m;
  m << std::fixed << std::setprecision(1) << "axis " << axis << " (node " << int(d.node_id()) << "): drive watchdog ";
  switch (p) {
    case WatchdogProof::off: m << "NOT checked (--no-drive-watchdog-check)"; return m.str();
    case WatchdogProof::proven: m << "proven: tripped and reported after " << ms << " ms without commands"; return m.str();
    case WatchdogProof::running: m << "proof not finished"; return m.str();
    case WatchdogProof::aborted: m << "proof aborted (another fault)"; return m.str();
    default: break;
  }
  m << "NOT proven (" << roam::port::watchdog_proof_name(p) << ", after " << ms << " ms)\n";
  m << "roam stream: error: axis " << axis << " (node " << int(d.node_id()) << "): ";
  if (p == WatchdogProof::no_trip) {
    m << "the drive-side watchdog did not trip: no WATCHDOG_TIMER_EXPIRED in the heartbeat " << ms
      << " ms after closed loop at zero velocity with no commands; on the ODrive set axis.config.enable_watchdog = "
         "True and axis.config.watchdog_timeout = " << wd_ms * 1e-3 << " (s, --drive-watchdog-ms " << wd_ms << ")";
  } else if (p == WatchdogProof::trip_unconfirmed) {
    m << "the drive reported WATCHDOG_TIMER_EXPIRED before any heartbeat showed CLOSED_LOOP_CONTROL, so the trip "
         "cannot be told from an old one; make axis.config.watchdog_timeout (--drive-watchdog-ms " << wd_ms
      << ") longer than the heartbeat period (axis.config.can.heartbeat_rate_ms), with axis.config.enable_watchdog = True";
  } else {
    m << "the axis never reported CLOSED_LOOP_CONTROL for the watchdog proof (calibrated? errors?); needs "
         "axis.config.enable_watchdog = True and axis.config.watchdog_timeout = " << wd_ms * 1e-3 << " (s)";
  }
  return m.str();
}

// D drives (task axes, or an arm's joints: then `arm` is set, the field works in joint space
// and decides the goal, and the report and log add the tool point).
template <int D, typename Field>
void stream(const StreamOptions& o, const std::vector<Axis>& axes, Field& field,
            const std::vector<double>& attractor, const ArmReport* arm = nullptr) {
  using namespace roam::port;
  // ---- set-up: everything allocated here, nothing in the loop ----
  // First: from here on a signal stops (before the start: nothing is armed) instead of killing
  // the process halfway. Without the handlers a signal could end it with the drives enabled.
  if (const int err = install_stop_signals()) {
    throw roam_host::InputError(std::string("roam stream: cannot install the stop signal handlers "
                                            "(SIGINT, SIGTERM, SIGHUP, SIGQUIT): ") + std::strerror(err));
  }
  CanFilter filters[canopen::kDriveToMasterCobCount * D];  // ODrive needs 2 per axis
  int nf = 0;
  for (int k = 0; k < D; ++k) {
    const std::uint8_t n = std::uint8_t(axes[std::size_t(k)].node);
    if (o.cia402()) {  // what Cia402Drive consumes
      for (const std::uint32_t cob : canopen::kDriveToMasterCobs) {
        filters[nf++].id = cob + n;
      }
    } else {
      filters[nf++].id = odrive::make_id(n, odrive::kHeartbeat);
      filters[nf++].id = odrive::make_id(n, odrive::kEncoderEstimates);
    }
  }
  SocketCanOptions so;
  so.filters = filters;
  so.filter_count = nf;
  // Room for the worst burst of one cycle (arming, a stop of every drive), twice: the previous
  // cycle's frames may still be in flight on a slow bus.
  const int burst = D * (o.cia402() ? Cia402Drive::kMaxBurstFrames : OdriveDrive::kMaxBurstFrames) +
                    (o.cia402() ? CanopenMaster::kMaxBurstFrames : 0);
  so.sndbuf_frames = 2 * burst;
  SocketCanTransport can;
  if (const int err = can.open(o.iface.c_str(), so)) {
    throw roam_host::InputError("--iface " + o.iface + ": cannot open the CAN interface: " + std::strerror(err) +
                                (err == ENOBUFS ? " (the send buffer for " + std::to_string(so.sndbuf_frames) +
                                                      " frames was not granted: raise net.core.wmem_max)"
                                                : std::string()));
  }
  std::vector<std::unique_ptr<OdriveDrive>> owned;
  std::vector<std::unique_ptr<Cia402Drive>> owned402;
  std::unique_ptr<CanopenMaster> master;
  VelocityDrive* drives[D] = {};
  if (o.cia402()) {
    CanopenMasterConfig mc;
    mc.node_id = std::uint8_t(o.master_node);
    mc.sync_period_us = 0;  // one SYNC per cycle: the TPDOs answer it
    mc.heartbeat_period_us = std::int64_t(o.master_heartbeat_ms) * 1000;
    master = std::make_unique<CanopenMaster>(can, mc);
  }
  for (int k = 0; k < D && o.cia402(); ++k) {
    Cia402DriveConfig c;
    c.node_id = std::uint8_t(axes[std::size_t(k)].node);
    c.mode = o.mode == "csv" ? cia402::kModeCyclicSyncVelocity : cia402::kModeProfileVelocity;
    c.counts_per_turn = o.counts_per_turn;
    c.vel_units_per_turn_per_s = o.vel_units_per_turn_per_s;
    c.producer_heartbeat_ms = std::uint16_t(o.drive_heartbeat_ms);
    c.heartbeat_timeout_us = std::int64_t(o.heartbeat_timeout_ms * 1000.0);
    c.master_heartbeat_timeout_ms = std::uint16_t(o.master_heartbeat_timeout_ms);
    c.rpdo_timeout_ms = std::uint16_t(o.rpdo_timeout_ms);
    c.sdo_timeout_us = std::int64_t(o.sdo_timeout_ms * 1000.0);
    c.arm_timeout_us = std::int64_t(o.arm_timeout_ms * 1000.0);
    // drive-side limits (0x607F, 0x6083/0x6084, 0x6085): the stream's own, in the drive's units
    c.max_profile_vel_turns_per_s = o.max_vel;
    c.profile_accel_turns_per_s2 = o.max_accel;
    c.quick_stop_decel_turns_per_s2 = o.max_accel;
    owned402.push_back(std::make_unique<Cia402Drive>(can, *master, c));
    if (!owned402.back()->configured()) {
      throw roam_host::InputError("--axis/--master-node/--counts-per-turn/--vel-units-per-turn-per-s: invalid CiA 402 "
                                  "drive configuration for node " + std::to_string(axes[std::size_t(k)].node));
    }
    drives[k] = owned402.back().get();
  }
  for (int k = 0; k < D && !o.cia402(); ++k) {
    OdriveDriveConfig c;
    c.node_id = std::uint8_t(axes[std::size_t(k)].node);
    c.heartbeat_timeout_us = std::int64_t(o.heartbeat_timeout_ms * 1000.0);
    c.arm_timeout_us = std::int64_t(o.arm_timeout_ms * 1000.0);
    // Set_Limits in every arm sequence: the drive's own velocity limit is ours.
    c.current_limit_a = float(o.current_limit_a);
    c.vel_limit_turns_per_s = float(o.max_vel);
    c.prove_watchdog = !o.no_drive_watchdog_check;
    c.watchdog_timeout_us = std::int64_t(std::llround(o.drive_watchdog_ms * 1000.0));
    owned.push_back(std::make_unique<OdriveDrive>(can, c));
    drives[k] = owned.back().get();
  }
  StreamerConfig<D> cfg;
  cfg.period_us = std::int64_t(std::llround(1e6 / o.rate_hz));
  for (int k = 0; k < D; ++k) {
    cfg.turns_per_unit[k] = axes[std::size_t(k)].turns_per_unit;
    cfg.offset_units[k] = axes[std::size_t(k)].offset_units;
    cfg.attractor[k] = arm != nullptr ? 0.0 : attractor[std::size_t(k)];
  }
  cfg.max_vel_turns_per_s = o.max_vel;
  cfg.max_accel_turns_per_s2 = o.max_accel;
  cfg.goal_tolerance_units = arm != nullptr ? 0.0 : o.tolerance;  // an arm's field decides its goal
  cfg.stale_feedback_us = std::int64_t(o.stale_ms * 1000.0);
  cfg.feedback_timeout_us = std::int64_t(o.feedback_timeout_ms * 1000.0);
  cfg.setpoint_timeout_us = std::int64_t(o.setpoint_timeout_ms * 1000.0);
  cfg.tx_failure_limit = std::uint32_t(o.tx_failure_limit);
  // The wait for the drives' confirmation after the stop (below): a heartbeat timeout twice
  // (cia402: plus an SDO reply, the consumer clear), at least kSettleUs.
  const std::int64_t settle_us =
      std::max(kSettleUs, 2 * (std::int64_t(o.heartbeat_timeout_ms * 1000.0) +
                               (o.cia402() ? std::int64_t(o.sdo_timeout_ms * 1000.0) : 0)));
  cfg.stop_timeout_us = settle_us;
  Streamer<D, Field> streamer(can, drives, field, cfg);
  if (!streamer.configured()) {
    throw roam_host::InputError("--max-vel-turns-per-s/--max-accel-turns-per-s2/--turns-per-unit: out of range");
  }

  struct Log {
    std::vector<CycleRecord<D>> rows;
    std::size_t dropped = 0;
    std::int64_t fault_t_us = -1;
  } log;
  const double log_s = o.duration_s > 0 ? std::fmin(o.duration_s + 2.0, kMaxLogSeconds) : kMaxLogSeconds;
  log.rows.reserve(o.log.empty() ? 0 : std::size_t(log_s * o.rate_hz) + 64);
  const bool keep = !o.log.empty();
  if (keep) {
    streamer.set_cycle_hook([](void* ctx, const CycleRecord<D>& r) {
      Log& l = *static_cast<Log*>(ctx);
      if (r.phase == StreamPhase::faulted && l.fault_t_us < 0) l.fault_t_us = r.t_us;
      if (l.rows.size() < l.rows.capacity()) l.rows.push_back(r);  // never reallocates
      else ++l.dropped;
    }, &log);
  } else {
    streamer.set_cycle_hook([](void* ctx, const CycleRecord<D>& r) {
      Log& l = *static_cast<Log*>(ctx);
      if (r.phase == StreamPhase::faulted && l.fault_t_us < 0) l.fault_t_us = r.t_us;
    }, &log);
  }

  if (!o.cia402() && o.no_drive_watchdog_check) {
    std::cerr << "roam stream: warning: --no-drive-watchdog-check: the drives' own watchdog is not proven; an "
                 "ODrive without axis.config.enable_watchdog keeps its last velocity if this program dies or the "
                 "bus fails\n" << std::flush;
  }
  const RealtimeResult rt = setup_realtime({o.rt_priority, o.mlock});
  MonotonicClock clock;
  const std::int64_t t0 = clock.now_us();

  // ---- the loop ----
  const StopReason why = streamer.run(clock, &stop_flag(), std::int64_t(o.duration_s * 1e6));
  const std::int64_t t_stop = clock.now_us();

  // ---- after: confirm the stop, then report ----
  // One wait, at most settle_us from the stop (twice a heartbeat timeout at least; cia402: plus
  // an SDO reply for the consumer clear): a live drive answers well within it, also on a loaded
  // machine, and the wait ends at the confirmation, so it costs time only when the stop is not
  // confirmed (exit 3). First the streamer's own verdict (await_stop: resends refused stop
  // frames, ends at once when the interface is down, as nothing can then reach a drive), then
  // the drives' reported states.
  const StopStatus stop_verdict = streamer.await_stop(clock);
  bool idle_confirmed = false;
  for (std::int64_t t = clock.now_us(); stop_verdict != StopStatus::not_confirmed; t = clock.now_us()) {
    streamer.step(t);
    idle_confirmed = true;
    for (int k = 0; k < D; ++k) {
      const DriveFeedback fb = drives[k]->feedback(t);
      const bool fresh = fb.heartbeat_age_us < t - t_stop;
      bool idle = false;
      if (o.cia402()) {
        // the heartbeat says pre-operational (the stop's NMT command: no PDOs, so no motion
        // command is acted on) — or the drive was never started (stopped during the
        // configuration: it stayed pre-operational); after a clean stop also the master
        // heartbeat consumer is off again (0x1016:01 = 0): no heartbeat-loss EMCY at our exit
        const Cia402Drive& d = *owned402[std::size_t(k)];
        idle = (!d.nmt_started() || (d.nmt_state() == canopen::kNmtPreOp && fresh)) &&
               (why == StopReason::fault || d.consumer_cleared());
      } else {
        idle = fb.drive_state == odrive::kStateIdle && fresh;  // the heartbeat says IDLE
      }
      idle_confirmed = idle_confirmed && idle;
    }
    if (idle_confirmed || t - t_stop >= settle_us) break;
    clock.sleep_until_us(t + 2000);
  }
  const bool stop_confirmed = stop_verdict != StopStatus::not_confirmed && idle_confirmed;

  double x[D];
  streamer.position(clock.now_us(), x);
  double tool[3] = {};
  const int task_dim = arm != nullptr ? arm->task_dimension : D;
  const double* pos = x;
  if (arm != nullptr) {
    arm->tool(x, tool);
    pos = tool;
  }
  double dist = 0.0;
  for (int k = 0; k < task_dim; ++k) dist += (pos[k] - attractor[std::size_t(k)]) * (pos[k] - attractor[std::size_t(k)]);
  dist = std::sqrt(dist);
  const StreamerCounters& sc = streamer.counters();
  std::cout << std::setprecision(6);
  std::cout << "roam stream: stopped: " << stop_reason_name(why) << " after " << double(t_stop - t0) * 1e-6
            << " s; faults: " << (streamer.faults() ? fault_names(streamer.faults()) : std::string("none"));
  if (log.fault_t_us >= 0) std::cout << " (latched at t = " << double(log.fault_t_us - t0) * 1e-6 << " s)";
  if (arm != nullptr) {
    std::cout << "\nfinal joints (";
    for (int k = 0; k < D; ++k) std::cout << (k ? ", " : "") << axes[std::size_t(k)].name << " " << x[k];
    std::cout << ")";
  }
  std::cout << (arm != nullptr ? "\nfinal tool position (" : "\nfinal position (");
  for (int k = 0; k < task_dim; ++k) std::cout << (k ? ", " : "") << pos[k];
  std::cout << "), distance to the attractor " << dist << " (tolerance " << o.tolerance << ")\n";
  if (arm != nullptr) std::cout << arm->summary() << "\n";
  std::cout << "cycles " << sc.cycles << " at " << o.rate_hz << " Hz, overruns " << sc.overruns
            << ", stale feedback " << sc.stale_feedback << ", field faults " << sc.field_faults
            << ", unknown frames " << sc.unknown_frames << ", refused commands " << sc.commands_refused << "\n";
  std::cout << "cycle period:    " << stats_line(streamer.period()) << "\n";
  std::cout << "wake-up latency: " << stats_line(streamer.latency()) << "\n";
  std::cout << "compute (step):  " << stats_line(streamer.compute()) << "\n";
  std::cout << "realtime: SCHED_FIFO " << (o.rt_priority > 0 ? (rt.sched_fifo ? "on" : std::string("failed: ") + std::strerror(rt.sched_errno)) : std::string("off"))
            << ", mlockall " << (o.mlock ? (rt.memory_locked ? "on" : std::string("failed: ") + std::strerror(rt.mlock_errno)) : std::string("off")) << "\n";
  for (int k = 0; k < D; ++k) {
    const DriveFeedback fb = drives[k]->feedback(clock.now_us());
    const DriveCounters& dc = drives[k]->counters();
    std::cout << "axis " << axes[std::size_t(k)].name << " (node " << axes[std::size_t(k)].node << "): "
              << drive_state_name(fb.state) << ", drive ";
    if (o.cia402()) {
      const Cia402Drive& d = *owned402[std::size_t(k)];
      std::cout << "last TPDO1 " << cia402::state_name(d.drive_402_state()) << " (statusword 0x" << std::hex
                << fb.drive_state << std::dec << "), NMT " << nmt_state_name(d.nmt_state()) << ", EMCYs " << d.emcy_count()
                << ", boot-ups " << d.boot_ups();
    } else {
      std::cout << odrive::axis_state_name(fb.drive_state);
    }
    std::cout << " error 0x" << std::hex << fb.drive_error << std::dec << "; heartbeats " << dc.heartbeats
              << ", misses " << dc.heartbeat_misses << ", estimates " << dc.feedback_frames << ", malformed "
              << dc.malformed_frames << ", commands " << dc.commands_sent << ", tx failures " << dc.tx_failures << "\n";
  }
  const TransportCounters& tc = can.counters();
  std::cout << "bus " << o.iface << ": " << bus_state_name(can.state()) << "; tx " << tc.tx_frames << ", tx dropped "
            << tc.tx_dropped << " (ENOBUFS/EAGAIN " << tc.tx_enobufs << "), rx " << tc.rx_frames
            << ", kernel rx drops " << tc.rx_overflow_drops << ", error frames " << tc.error_frames
            << ", bus-off events " << tc.bus_off_events << "\n";
  std::cout << "bus errors: error-passive entries " << tc.controller_passive << ", error-warning entries "
            << tc.controller_warnings << ", TX timeouts " << tc.tx_timeouts << ", controller overflows "
            << tc.controller_overflows << "; send buffer " << can.sndbuf_frames() << " frames (" << can.sndbuf_bytes()
            << " bytes, worst burst " << burst << ")\n";
  std::uint64_t resent = 0;
  for (int k = 0; k < D; ++k) resent += drives[k]->counters().stop_frames_resent;
  std::cout << "stop: " << stop_status_name(streamer.stop_status()) << " (" << streamer.stops_confirmed() << " of " << D
            << " drives confirmed), stop frames resent " << resent << ", waited " << sc.stop_cycles << " cycles\n";
  if (master) {
    std::cout << "master node " << o.master_node << ": SYNCs " << master->counters().syncs << ", heartbeats "
              << master->counters().heartbeats << ", tx failures " << master->counters().tx_failures << "\n";
  }
  std::cout << "drives idle after stop: " << (idle_confirmed ? "confirmed by heartbeat" : "NOT confirmed");
  if (o.cia402() && why != StopReason::fault) {
    bool cleared = true;
    for (const std::unique_ptr<Cia402Drive>& d : owned402) cleared = cleared && d->consumer_cleared();
    std::cout << "; heartbeat consumers 0x1016:01 " << (cleared ? "cleared" : "NOT cleared");
  }
  std::cout << "\n";
  std::string config_errors;
  for (std::size_t k = 0; k < owned.size(); ++k) {
    const std::string line = watchdog_proof_line(*owned[k], axes[k].name);
    std::cout << line.substr(0, line.find('\n')) << "\n";
    if (line.find('\n') != std::string::npos) config_errors += line.substr(line.find('\n') + 1) + "\n";
  }
  for (const std::unique_ptr<Cia402Drive>& d : owned402) {
    const std::string& name = axes[std::size_t(&d - owned402.data())].name;
    const std::string e = config_failure(*d, name);
    if (!e.empty()) config_errors += e + "\n";
  }

  std::string log_error;
  if (keep) {
    std::vector<std::string> header = {"t", "phase"};
    for (int k = 0; k < D; ++k) header.push_back(axes[std::size_t(k)].name);
    for (int k = 0; k < D; ++k) header.push_back(std::string("v") + axes[std::size_t(k)].name);
    for (int k = 0; k < D; ++k) header.push_back(std::string("cmd_") + axes[std::size_t(k)].name);
    static const char* const kToolNames[] = {"tool_x", "tool_y", "tool_z"};
    for (int k = 0; k < task_dim && arm != nullptr; ++k) header.push_back(kToolNames[k]);
    header.push_back("feedback_age_ms");
    header.push_back("faults");
    roam_host::NumberTable table;
    table.columns = int(header.size());
    for (const CycleRecord<D>& r : log.rows) {
      table.values.push_back(double(r.t_us - t0) * 1e-6);
      table.values.push_back(double(int(r.phase)));
      for (int k = 0; k < D; ++k) table.values.push_back(r.x[k]);
      for (int k = 0; k < D; ++k) table.values.push_back(r.field[k]);
      for (int k = 0; k < D; ++k) table.values.push_back(r.cmd_turns_per_s[k]);
      if (arm != nullptr) {
        double t[3];
        arm->tool(r.x, t);
        for (int k = 0; k < task_dim; ++k) table.values.push_back(t[k]);
      }
      table.values.push_back(r.max_position_age_us == kAgeNever ? -1.0 : double(r.max_position_age_us) * 1e-3);
      table.values.push_back(double(r.faults));
    }
    try {
      roam_host::write_csv(o.log, header, table);
    } catch (const std::exception& e) {  // reported; the exit code of a fault still wins
      log_error = std::string("roam stream: error: --log: ") + e.what() + "\n";
    }
    if (log.dropped) std::cout << "log: the last " << log.dropped << " cycles were not kept\n";
  }
  std::cout.flush();
  if (!config_errors.empty()) std::cerr << config_errors << std::flush;
  if (!log_error.empty()) std::cerr << log_error << std::flush;
  if (!stop_confirmed) {  // a drive may still be enabled (S12)
    std::cerr << "roam stream: error: the drives did not confirm the stop (see \"stop:\" above)\n" << std::flush;
  }
  const int code = stream_exit_code(why, stop_confirmed, log_error.empty());
  if (code != 0) std::exit(code);
}

// --robot: one drive per joint (the robot file's drives, in joint order); each cycle
// roam::arm_step turns the joint positions into joint velocities (arm_field.hpp).
void run_robot_stream(const StreamOptions& given) {
  StreamOptions o = given;
  if (!o.given("--tolerance")) o.tolerance = kRobotDefaultTolerance_m;
  const roam_host::Robot robot = roam_host::load_robot(o.robot);
  if (o.cia402()) roam_host::check_drive_nodes(robot, 1, 127, "cia402");
  else roam_host::check_drive_nodes(robot, 0, roam::port::odrive::kMaxNodeId, "odrive");
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < robot.drives.size(); ++k) {
    const roam_host::RobotDrive& d = robot.drives[k];
    if (o.cia402() && d.node == o.master_node) {
      throw roam_host::InputError(o.robot + ": drives[" + std::to_string(k) + "].node: " + std::to_string(d.node) +
                                  " is the master's own node ID (--master-node)");
    }
    axes.push_back({robot.joints[k].name, d.node, d.turns_per_unit, d.zero_offset});
  }
  std::optional<roam_host::AnyScene> scene;
  std::optional<roam_host::ModelData> model;
  int dimension = 0;
  std::vector<double> attractor;
  if (!o.model.empty()) {
    scene = load_scene_option(o.obstacles, o.method);
    model = roam_host::read_model_file(o.model);
    if (scene) roam_host::check_scene_for_model(*scene, model->dimension, o.obstacles);
    dimension = model->dimension;
    attractor = model->physical_attractor();
  } else {
    scene = load_scene_option(o.scene, o.method);
    dimension = roam_host::dimension_of(*scene);
    std::visit([&](const auto& s) {
      attractor.assign(s.dynamics.attractor.data(), s.dynamics.attractor.data() + s.dynamics.attractor.size());
    }, *scene);
  }
  if (dimension != robot.task_dimension) {
    throw roam_host::InputError((o.model.empty() ? o.scene : o.model) + ": is " + std::to_string(dimension) +
                                "D but the arm of " + o.robot + " has task dimension " +
                                std::to_string(robot.task_dimension));
  }
  roam_host::visit_chain(robot, [&](const auto& robot_chain) {
    using Chain = std::decay_t<decltype(robot_chain)>;
    constexpr int D = Chain::kTaskDim;
    constexpr int N = Chain::kJoints;
    Chain chain = robot_chain;
    // The joint speed limits within --max-vel-turns-per-s, so that the solver's uniform
    // scaling (which keeps the tool's direction) binds before the per-drive saturation.
    for (int k = 0; k < N; ++k) {
      chain.limits.qdot_max[k] = std::fmin(chain.limits.qdot_max[k], o.max_vel / std::fabs(axes[std::size_t(k)].turns_per_unit));
    }
    roam::ArmConfig<double, D> cfg;
    for (int i = 0; i < D; ++i) cfg.attractor[i] = attractor[std::size_t(i)];
    cfg.goal_tolerance = o.tolerance;
    cfg.lookahead_s = o.link_lookahead_s;
    cfg.dls.horizon_s = 2.0 / o.rate_hz;  // no joint crosses a limit within two cycles
    const roam_host::Scene<D>* s = scene ? &std::get<roam_host::Scene<D>>(*scene) : nullptr;
    roam::ObstacleView<double, D> obstacles{nullptr, 0};
    if (s != nullptr) obstacles = s->obstacles.view();  // the links: every obstacle of the file
    // The tool avoids the obstacles grown by its own link's allowance, or its link would graze
    // them (and stop the arm) wherever the tool passes close.
    std::optional<roam_host::Scene<D>> grown;
    if (s != nullptr) {
      grown = *s;
      const double grow_m = tool_link_allowance_m(chain) + kToolSlack_m;
      for (int i = 0; i < grown->obstacles.size(); ++i) {
        if (!grown->obstacles[i].boundary) grown->obstacles[i].margin += grow_m;
      }
      s = &*grown;
    }
    typename ArmField<Chain>::Task task;
    std::optional<roam_host::ModelField<D>> mf;
    if (model) {
      mf.emplace(*model, s);
      task = [&mf](const roam::Vector<double, D>& x) { return (*mf)(x); };
    } else {
      task = [s](const roam::Vector<double, D>& x) { return roam::evaluate(*s, x); };
    }
    ArmField<Chain> arm(chain, cfg, obstacles, task);
    JointField field = arm.erased();
    const ArmReport report = arm.report(attractor);
    stream<N>(o, axes, field, attractor, &report);
  });
}

void run_stream(const StreamOptions& o) {
  if (o.protocol != "odrive" && o.protocol != "cia402") {
    throw roam_host::InputError("--protocol: \"odrive\" or \"cia402\" (got \"" + o.protocol + "\")");
  }
  if (o.cia402()) {
    for (const char* opt : {"--current-limit-a", "--drive-watchdog-ms", "--no-drive-watchdog-check"}) {
      if (o.cmd != nullptr && o.cmd->count(opt) > 0) {
        throw roam_host::InputError(std::string(opt) + ": only with --protocol odrive");
      }
    }
    roam_cli::check_cia402_units(o);
    check_bound(o.sdo_timeout_ms, "--sdo-timeout-ms");
    if (o.mode != "pv" && o.mode != "csv") throw roam_host::InputError("--mode: pv or csv (got \"" + o.mode + "\")");
    if (o.master_node < 1 || o.master_node > 127) throw roam_host::InputError("--master-node: 1..127");
    check_bound(o.drive_heartbeat_ms, "--drive-heartbeat-ms");
    check_bound(o.master_heartbeat_ms, "--master-heartbeat-ms");
    check_bound(o.master_heartbeat_timeout_ms, "--master-heartbeat-timeout-ms");
    check_bound(o.rpdo_timeout_ms, "--rpdo-timeout-ms");
    // Both drive-side timeouts off: if this program dies the drives keep the last velocity.
    if (o.master_heartbeat_timeout_ms == 0 && o.rpdo_timeout_ms == 0) {
      if (!o.allow_no_drive_side_timeout) {
        throw roam_host::InputError(
            "--master-heartbeat-timeout-ms 0 with --rpdo-timeout-ms 0: the drives would have no drive-side "
            "timeout (if roam stream dies or hangs they keep the last velocity); set one of them, or give "
            "--allow-no-drive-side-timeout to accept that");
      }
      std::cerr << "roam stream: warning: --allow-no-drive-side-timeout: the drives have no drive-side timeout "
                   "(master heartbeat consumer and RPDO timer off): if this program dies or hangs they keep "
                   "the last velocity\n" << std::flush;
    }
    // The drive-side limits must fit the drive's units (0x607F UNSIGNED32, 0x60FF INTEGER32).
    if (o.max_vel * o.vel_units_per_turn_per_s > 2147483647.0 || o.max_accel * o.vel_units_per_turn_per_s > 4294967295.0) {
      throw roam_host::InputError("--max-vel-turns-per-s/--max-accel-turns-per-s2: times --vel-units-per-turn-per-s "
                                  "beyond the drive's 32-bit velocity/acceleration objects");
    }
    if (o.master_heartbeat_timeout_ms > 0 && o.master_heartbeat_timeout_ms <= o.master_heartbeat_ms) {
      throw roam_host::InputError("--master-heartbeat-timeout-ms: must exceed --master-heartbeat-ms (or be 0: off)");
    }
    if (o.heartbeat_timeout_ms <= double(o.drive_heartbeat_ms)) {
      throw roam_host::InputError("--heartbeat-timeout-ms: must exceed --drive-heartbeat-ms");
    }
  } else {
    if (!(std::isfinite(o.current_limit_a) && o.current_limit_a > 0.0 && o.current_limit_a <= 1000.0)) {
      throw roam_host::InputError(
          "--current-limit-a: required with --protocol odrive, 0 < A <= 1000: every arm sends Set_Limits, which "
          "carries the velocity limit (--max-vel-turns-per-s) and the current limit together; give the motor's "
          "current limit (axis.motor.config.current_lim)");
    }
    check_bound(o.drive_watchdog_ms, "--drive-watchdog-ms");
    for (const char* opt : {"--counts-per-turn", "--vel-units-per-turn-per-s", "--mode", "--master-node",
                            "--drive-heartbeat-ms", "--master-heartbeat-ms", "--master-heartbeat-timeout-ms",
                            "--rpdo-timeout-ms", "--sdo-timeout-ms", "--allow-no-drive-side-timeout"}) {
      if (o.cmd != nullptr && o.cmd->count(opt) > 0) {
        throw roam_host::InputError(std::string(opt) + ": only with --protocol cia402");
      }
    }
  }
  if (o.model.empty() == o.scene.empty()) {
    throw roam_host::InputError("roam stream: give --model (with optional --obstacles) or --scene");
  }
  if (o.robot.empty() == o.axes.empty()) {
    throw roam_host::InputError("roam stream: give --axis (one drive per task axis) or --robot (one drive per joint)");
  }
  if (!o.robot.empty() && o.given("--turns-per-unit")) {
    throw roam_host::InputError("--turns-per-unit: not with --robot (the robot file gives each joint's drive scaling)");
  }
  if (o.robot.empty() && o.given("--link-lookahead-s")) {
    throw roam_host::InputError("--link-lookahead-s: only with --robot");
  }
  if (!o.obstacles.empty() && o.model.empty()) {
    throw roam_host::InputError("--obstacles: needs --model (a --scene brings its own obstacles)");
  }
  check_bound(o.rate_hz, "--rate-hz");
  if (o.robot.empty() && !(std::isfinite(o.turns_per_unit) && o.turns_per_unit != 0.0 && std::fabs(o.turns_per_unit) <= 1e6)) {
    throw roam_host::InputError("--turns-per-unit: required, a finite non-zero number, |value| <= 1e6 (motor turns per task unit)");
  }
  check_bound(o.duration_s, "--duration-s");
  check_bound(o.max_vel, "--max-vel-turns-per-s");
  check_bound(o.max_accel, "--max-accel-turns-per-s2");
  check_bound(o.tolerance, "--tolerance");
  check_bound(o.heartbeat_timeout_ms, "--heartbeat-timeout-ms");
  check_bound(o.stale_ms, "--stale-ms");
  check_bound(o.feedback_timeout_ms, "--feedback-timeout-ms");
  check_bound(o.setpoint_timeout_ms, "--setpoint-timeout-ms");
  check_bound(o.tx_failure_limit, "--tx-failure-limit");
  check_bound(o.arm_timeout_ms, "--arm-timeout-ms");
  if (o.rt_priority < 0 || o.rt_priority > 99) throw roam_host::InputError("--realtime-priority: 0..99");
  check_bound(o.link_lookahead_s, "--link-lookahead-s");
  check_log_destination(o.log);

  if (!o.robot.empty()) {
    run_robot_stream(o);
    return;
  }
  if (!o.model.empty()) {
    const std::optional<roam_host::AnyScene> obstacles = load_scene_option(o.obstacles, o.method);
    const roam_host::ModelData model = roam_host::read_model_file(o.model);
    if (obstacles) roam_host::check_scene_for_model(*obstacles, model.dimension, o.obstacles);
    const std::vector<Axis> axes = parse_axes(o.axes, model.dimension, o);
    const std::vector<double> attractor = model.physical_attractor();
    const auto run = [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      const roam_host::Scene<D>* obs = obstacles ? &std::get<roam_host::Scene<D>>(*obstacles) : nullptr;
      const roam_host::ModelField<D> mf(model, obs);
      ModelFieldFn<D> fn{&mf};
      stream<D>(o, axes, fn, attractor);
    };
    if (model.dimension == 2) run(std::integral_constant<int, 2>{});
    else run(std::integral_constant<int, 3>{});
  } else {
    const std::optional<roam_host::AnyScene> scene = load_scene_option(o.scene, o.method);
    const int dimension = roam_host::dimension_of(*scene);
    const std::vector<Axis> axes = parse_axes(o.axes, dimension, o);
    std::visit([&](const auto& s) {
      constexpr int D = std::decay_t<decltype(s.dynamics.attractor)>::RowsAtCompileTime;
      const std::vector<double> attractor(s.dynamics.attractor.data(), s.dynamics.attractor.data() + D);
      SceneFieldFn<D> fn{&s};
      stream<D>(o, axes, fn, attractor);
    }, *scene);
  }
}

}  // namespace

void add_stream_command(CLI::App& roam) {
  auto o = std::make_shared<StreamOptions>();
  CLI::App* cmd = roam.add_subcommand(
      "stream", "Stream velocity commands over CAN (ODrive CAN Simple or CiA 402) from a model or scene to the attractor");
  cmd->footer(
      "Each cycle: the latest encoder estimates -> position (turns / --turns-per-unit) -> "
      "field -> saturation (--max-vel-turns-per-s) and slew (--max-accel-turns-per-s2) -> "
      "Set_Input_Vel. Arms the drives first (Clear_Errors, velocity mode, Set_Limits with "
      "--max-vel-turns-per-s and --current-limit-a, closed loop, confirmed by heartbeat), after "
      "proving each drive's own watchdog: closed loop at zero, no commands for --drive-watchdog-ms "
      "+ the heartbeat timeout, until the heartbeat says WATCHDOG_TIMER_EXPIRED and IDLE (else "
      "exit 3: set axis.config.enable_watchdog and axis.config.watchdog_timeout); stops (zero, then IDLE) within --tolerance of the attractor, "
      "after --duration-s, on SIGINT/SIGTERM/SIGHUP/SIGQUIT, or on a latched fault: heartbeat loss, drive "
      "error, stale feedback, bus-off, a stalled loop, a non-finite value, sends refused too "
      "long (exit code 3; also when the drives do not confirm the stop). "
      "Enable the ODrive watchdog: it is what stops the motors if this program dies.\n"
      "--protocol cia402: --axis x=NODE with CANopen node IDs 1..127; arming = NMT pre-op, "
      "SDO start-up writes (PDO maps, 0x1016 consumer of the master heartbeat, 0x1017, 0x6060 "
      "mode, 0x6007 = quick stop, RPDO2 timer), NMT start, 0x06/0x07/0x0F until TPDO1 says "
      "Operation enabled; each cycle SYNC + RPDO2 target velocity; the master heartbeat comes "
      "from the loop. Stop: target 0, 0x07, 0x06, NMT pre-op; on a fault: target 0, quick "
      "stop 0x02, NMT pre-op; after a clean stop 0x1016:01 = 0 (no heartbeat-loss EMCY once "
      "this program ends). The start-up writes also set the drive-side limits: 0x607F = "
      "--max-vel-turns-per-s, 0x6083/0x6084/0x6085 = --max-accel-turns-per-s2, times "
      "--vel-units-per-turn-per-s. --master-heartbeat-timeout-ms 0 with --rpdo-timeout-ms 0 "
      "is refused unless --allow-no-drive-side-timeout. A refused configuration (SDO abort) "
      "names the object and the abort code (exit 3).\n"
      "--robot ROBOT.json (instead of --axis/--turns-per-unit): one drive per joint, as the robot "
      "file maps them; each cycle the joint positions -> forward kinematics -> the field at the tool "
      "point -> damped least squares within the joint limits (speeds scaled uniformly: the tool's "
      "direction is kept) -> joint velocity commands; the tool avoids the obstacles, the links are "
      "checked against them and a link that would enter one within --link-lookahead-s stops the arm "
      "(latched link-collision, exit 3); --tolerance is then in metres (default 0.01).\n" +
      std::string(kExitCodesHelp));
  cmd->add_option("--iface", o->iface, "CAN interface")->capture_default_str();
  o->cmd = cmd;
  cmd->add_option("--protocol", o->protocol, "Drive protocol: odrive (CAN Simple) or cia402 (CANopen)")
      ->check(CLI::IsMember({"odrive", "cia402"}))
      ->capture_default_str();
  cmd->add_option("--axis", o->axes, "Axis to node: x=NODE, y=NODE[, z=NODE], in this order (or --robot)");
  cmd->add_option("--robot", o->robot,
                  "Robot description file (JSON): one drive per joint, the field at the tool point (or --axis)");
  cmd->add_option("--link-lookahead-s", o->link_lookahead_s,
                  "--robot: stop (link-collision) if a link would enter an obstacle within this time" +
                      range_text("--link-lookahead-s"))
      ->capture_default_str();
  cmd->add_option("--model", o->model, "Learned model file (JSON, from roam learn)");
  cmd->add_option("--obstacles", o->obstacles, "Scene file whose obstacles the model's motion avoids");
  cmd->add_option("--scene", o->scene, "Scene file: its own dynamics and obstacles");
  add_method_option(cmd, &o->method);
  cmd->add_option("--rate-hz", o->rate_hz, "Cycle rate" + range_text("--rate-hz"))->capture_default_str();
  cmd->add_option("--turns-per-unit", o->turns_per_unit, "Motor turns per task-space unit (sign: direction); required with --axis");
  cmd->add_option("--duration-s", o->duration_s, "Stop after this time, 0 = at the attractor only" + range_text("--duration-s"))->capture_default_str();
  cmd->add_option("--log", o->log, "Per-cycle CSV: t,phase,x,y[,z],vx,..,cmd_x,..,feedback_age_ms,faults");
  cmd->add_option("--max-vel-turns-per-s", o->max_vel, "Command saturation" + range_text("--max-vel-turns-per-s"))->capture_default_str();
  cmd->add_option("--max-accel-turns-per-s2", o->max_accel, "Command slew limit" + range_text("--max-accel-turns-per-s2"))->capture_default_str();
  cmd->add_option("--tolerance", o->tolerance, "Stop within this distance of the attractor (task units)" + range_text("--tolerance"))->capture_default_str();
  cmd->add_option("--heartbeat-timeout-ms", o->heartbeat_timeout_ms, "Heartbeat loss after" + range_text("--heartbeat-timeout-ms"))->capture_default_str();
  cmd->add_option("--stale-ms", o->stale_ms, "Refuse encoder estimates older than this" + range_text("--stale-ms"))->capture_default_str();
  cmd->add_option("--feedback-timeout-ms", o->feedback_timeout_ms, "Fault after stale feedback for this long" + range_text("--feedback-timeout-ms"))->capture_default_str();
  cmd->add_option("--setpoint-timeout-ms", o->setpoint_timeout_ms, "Fault when a cycle comes this late" + range_text("--setpoint-timeout-ms"))->capture_default_str();
  cmd->add_option("--tx-failure-limit", o->tx_failure_limit,
                  "Latch tx-failure after this many refused sends in a row (or --setpoint-timeout-ms without "
                  "an accepted one)" + range_text("--tx-failure-limit"))
      ->capture_default_str();
  cmd->add_option("--arm-timeout-ms", o->arm_timeout_ms, "Drives must confirm closed loop within" + range_text("--arm-timeout-ms"))->capture_default_str();
  cmd->add_option("--current-limit-a", o->current_limit_a,
                  "odrive (required): the current limit Set_Limits sends with the velocity limit on every arm" +
                      range_text("--current-limit-a"));
  cmd->add_option("--drive-watchdog-ms", o->drive_watchdog_ms,
                  "odrive: the drives' watchdog timeout (axis.config.watchdog_timeout), proven at every arm" +
                      range_text("--drive-watchdog-ms"))
      ->capture_default_str();
  cmd->add_flag("--no-drive-watchdog-check", o->no_drive_watchdog_check,
                "odrive: don't prove the drives' watchdog at arm time (a warning on every start)");
  cmd->add_option("--realtime-priority", o->rt_priority, "SCHED_FIFO priority 1..99 (0: off)")->capture_default_str();
  cmd->add_flag("--mlock", o->mlock, "mlockall before the loop");
  cmd->add_flag("--allow-no-drive-side-timeout", o->allow_no_drive_side_timeout,
                "cia402: accept --master-heartbeat-timeout-ms 0 with --rpdo-timeout-ms 0 (no drive-side "
                "timeout: a warning on every start)");
  roam_cli::add_cia402_unit_options(cmd, o.get());
  cmd->add_option("--mode", o->mode, "cia402: pv (profile velocity, 3) or csv (cyclic sync velocity, 9)")
      ->check(CLI::IsMember({"pv", "csv"}))
      ->capture_default_str();
  cmd->add_option("--master-node", o->master_node, "cia402: the master's node ID (its heartbeat)")->capture_default_str();
  cmd->add_option("--drive-heartbeat-ms", o->drive_heartbeat_ms, "cia402: drive heartbeat period written to 0x1017" + range_text("--drive-heartbeat-ms"))
      ->capture_default_str();
  cmd->add_option("--master-heartbeat-ms", o->master_heartbeat_ms, "cia402: the master's heartbeat period" + range_text("--master-heartbeat-ms"))
      ->capture_default_str();
  cmd->add_option("--master-heartbeat-timeout-ms", o->master_heartbeat_timeout_ms,
                  "cia402: drive-side master heartbeat consumer 0x1016 (0: off)" + range_text("--master-heartbeat-timeout-ms"))
      ->capture_default_str();
  cmd->add_option("--rpdo-timeout-ms", o->rpdo_timeout_ms, "cia402: RPDO2 event timer 0x1401:05 (0: off)" + range_text("--rpdo-timeout-ms"))
      ->capture_default_str();
  cmd->add_option("--sdo-timeout-ms", o->sdo_timeout_ms, "cia402: SDO reply timeout during configuration" + range_text("--sdo-timeout-ms"))
      ->capture_default_str();
  cmd->callback([o] { run_stream(*o); });
}

}  // namespace roam_cli
