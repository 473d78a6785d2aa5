// rig.hpp — the test benches of the port's unit tests: a loopback bus with the host (endpoint
// 0), simulated drives (endpoint 1) and a sniffer that records every frame (endpoint 2); time
// is a ManualClock: fast, deterministic, no sleeping. Rig: two ODrive axes (nodes 0, 1);
// Cia402Rig: two CiA 402 drives (nodes 2, 3) with their CanopenMaster. The drive and simulator
// settings are shared with the fail-safe property test (test_failsafe.cpp).
#ifndef ROAM_TESTS_PORT_RIG_HPP_INCLUDED
#define ROAM_TESTS_PORT_RIG_HPP_INCLUDED

#include <cstdint>
#include <vector>

#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/clock.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/sim/drain.hpp"
#include "roam/port/sim/odrive_sim.hpp"

namespace rig {

using namespace roam::port;

/// Without the watchdog proof: the tests of other behaviours arm at once (the proof's own
/// tests, test_no_heap and the fail-safe runs use proving_drive_config).
inline OdriveDriveConfig drive_config(std::uint8_t node) {
  OdriveDriveConfig c;
  c.node_id = node;
  c.heartbeat_timeout_us = 250'000;
  c.arm_timeout_us = 500'000;
  c.prove_watchdog = false;
  return c;
}
/// With the watchdog proof, for sim_config's watchdog (100 ms).
inline OdriveDriveConfig proving_drive_config(std::uint8_t node) {
  OdriveDriveConfig c = drive_config(node);
  c.prove_watchdog = true;
  c.watchdog_timeout_us = 100'000;
  return c;
}

inline OdriveSimConfig sim_config(std::uint8_t node, double pos_turns) {
  OdriveSimConfig c;
  c.node_id = node;
  c.vel_time_constant_s = 0.01;
  c.accel_limit_turns_per_s2 = 100.0;
  c.vel_limit_turns_per_s = 20.0;
  c.watchdog_timeout_us = 100'000;
  c.initial_pos_turns = pos_turns;
  return c;
}

/// What both rigs share: the bus, the clock, the sniffer's log.
struct Bench {
  static constexpr int kDepth = 4096;
  LoopbackBus<3, kDepth> bus;
  ManualClock clock{1'000'000};
  std::vector<CanFrame> log;  // everything on the bus, in order

  std::int64_t now() const { return clock.now_us(); }
  void sniff() {
    CanFrame f;
    while (bus.endpoint(2).receive(&f, 0) == RxStatus::frame) log.push_back(f);
  }
  /// Hands the host endpoint's frames to both drives.
  void drain_host(VelocityDrive& a, VelocityDrive& b) {
    CanFrame f;
    while (bus.endpoint(0).receive(&f, 0) == RxStatus::frame) {
      a.on_frame(f, now());
      b.on_frame(f, now());
    }
  }
  /// Frames with this ID in the log from index `from` on.
  std::vector<CanFrame> frames(std::uint32_t id, std::size_t from = 0) const {
    std::vector<CanFrame> out;
    for (std::size_t i = from; i < log.size(); ++i) {
      if (log[i].id == id) out.push_back(log[i]);
    }
    return out;
  }
  /// The log index of the first frame with this ID from `from` on, or -1.
  std::int64_t index_of(std::uint32_t id, std::size_t from = 0) const {
    for (std::size_t i = from; i < log.size(); ++i) {
      if (log[i].id == id) return std::int64_t(i);
    }
    return -1;
  }
};

struct Rig : Bench {
  OdriveSim<2> sim;
  OdriveDrive x{bus.endpoint(0), drive_config(0)};
  OdriveDrive y{bus.endpoint(0), drive_config(1)};

  Rig(double x0_turns = 0.0, double y0_turns = 0.0) {
    sim.axis(0).configure(sim_config(0, x0_turns));
    sim.axis(1).configure(sim_config(1, y0_turns));
  }
  /// Advances time and lets the simulated drives run; records the bus.
  void tick_sim(std::int64_t dt_us) {
    clock.advance_us(dt_us);
    sim.poll(bus.endpoint(1), now());
    sniff();
  }
  /// Feeds the host endpoint's frames to the drives and polls them (the drive-only tests).
  void host_poll() {
    drain_host(x, y);
    x.poll(now());
    y.poll(now());
    sniff();
  }
  /// The last host command to `node` in the log (cmd ∈ Set_Input_Vel, Set_Axis_State...).
  std::vector<std::uint8_t> host_commands(std::uint8_t node, std::size_t from = 0) const {
    std::vector<std::uint8_t> out;
    for (std::size_t i = from; i < log.size(); ++i) {
      const std::uint8_t cmd = odrive::command_of(log[i].id);
      if (odrive::node_of(log[i].id) == node && cmd != odrive::kHeartbeat &&
          cmd != odrive::kEncoderEstimates) {
        out.push_back(cmd);
      }
    }
    return out;
  }
};

inline float input_vel_of(const CanFrame& f) {
  float v = 0, t = 0;
  odrive::decode_set_input_vel(f, &v, &t);
  return v;
}

// ---- CiA 402 ---------------------------------------------------------------------------------
inline constexpr double kCia402UnitsPerTurn = 4096.0;  ///< position and (default) velocity units

/// `vel_units`: velocity units per turn/s (the position stays at 4096 counts per turn).
inline Cia402DriveConfig cia402_drive_config(std::uint8_t node, double vel_units = kCia402UnitsPerTurn) {
  Cia402DriveConfig c;
  c.node_id = node;
  c.counts_per_turn = kCia402UnitsPerTurn;
  c.vel_units_per_turn_per_s = vel_units;
  c.heartbeat_timeout_us = 250'000;
  return c;
}

/// The default dynamics (100 turns/s² profile, 200 turns/s² quick stop) in `vel_units`.
inline Cia402SimConfig cia402_sim_config(std::uint8_t node, double pos_turns,
                                         double vel_units = kCia402UnitsPerTurn) {
  Cia402SimConfig c;
  c.node_id = node;
  c.counts_per_turn = kCia402UnitsPerTurn;
  c.vel_units_per_turn_per_s = vel_units;
  c.profile_accel_units = std::uint32_t(vel_units * 100.0);
  c.quick_stop_decel_units = std::uint32_t(vel_units * 200.0);
  c.initial_pos_turns = pos_turns;
  return c;
}

// Host (endpoint 0), two simulated drives (1), a sniffer (2).
struct Cia402Rig : Bench {
  CanopenMaster master{bus.endpoint(0), CanopenMasterConfig{}};
  Cia402Sim sim[2];
  Cia402Drive x{bus.endpoint(0), master, cia402_drive_config(2)};
  Cia402Drive y{bus.endpoint(0), master, cia402_drive_config(3)};

  Cia402Rig(double x0 = 0.0, double y0 = 0.0) {
    sim[0].configure(cia402_sim_config(2, x0));
    sim[1].configure(cia402_sim_config(3, y0));
    tick_sim(1000);  // the boot-up messages
    drain_host();
  }
  /// Drive x (node 2) with its own configuration and simulator (e.g. other units).
  Cia402Rig(const Cia402DriveConfig& xc, const Cia402SimConfig& xs) : x{bus.endpoint(0), master, xc} {
    sim[0].configure(xs);
    sim[1].configure(cia402_sim_config(3, 0.0));
    tick_sim(1000);
    drain_host();
  }
  void sim_poll(std::int64_t t) { sim::poll_nodes(bus.endpoint(1), sim, 2, t); }
  void tick_sim(std::int64_t dt_us) {
    clock.advance_us(dt_us);
    sim_poll(now());
    sniff();
  }
  void drain_host() { Bench::drain_host(x, y); }
  /// Drive x only: 2 ms ticks for `ms`; `poll` = the master's cycle (SYNC, heartbeat,
  /// timeouts), `command` = RPDO2 while arming/armed.
  void run(int ms, double vel, bool command = true, bool poll = true) {
    for (int t = 0; t < ms; t += 2) {
      tick_sim(2000);
      drain_host();
      if (poll) x.poll(now());
      const DriveState s = x.feedback(now()).state;
      if (command && (s == DriveState::armed || s == DriveState::arming)) x.command(vel, now());
      sniff();
    }
  }
  bool arm_x(int max_ms = 1000) {
    if (!x.arm(now())) return false;
    for (int t = 0; t < max_ms && x.feedback(now()).state == DriveState::arming; t += 2) run(2, 0.0);
    return x.feedback(now()).state == DriveState::armed;
  }
  /// Controlwords sent to `node` from log index `from` on.
  std::vector<std::uint16_t> controlwords(std::uint8_t node, std::size_t from = 0) const {
    std::vector<std::uint16_t> out;
    for (const CanFrame& f : frames(canopen::kCobRpdo1 + node, from)) {
      canopen::Rpdo1 p;
      if (canopen::decode_rpdo1(f, &p) == canopen::Decode::ok) out.push_back(p.controlword);
    }
    return out;
  }
};

}  // namespace rig

#endif  // ROAM_TESTS_PORT_RIG_HPP_INCLUDED
