// rig.hpp — the test bench of the port's unit tests: a loopback bus with the host (endpoint
// 0), simulated ODrive axes (endpoint 1) and a sniffer that records every frame (endpoint 2);
// time is a ManualClock: fast, deterministic, no sleeping.
#ifndef ROAM_TESTS_PORT_RIG_HPP_INCLUDED
#define ROAM_TESTS_PORT_RIG_HPP_INCLUDED

#include <cstdint>
#include <vector>

#include "roam/port/clock.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/sim/odrive_sim.hpp"

namespace rig {

using namespace roam::port;

inline OdriveDriveConfig drive_config(std::uint8_t node) {
  OdriveDriveConfig c;
  c.node_id = node;
  c.heartbeat_timeout_us = 250'000;
  c.arm_timeout_us = 500'000;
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

struct Rig {
  static constexpr int kDepth = 4096;
  LoopbackBus<3, kDepth> bus;
  OdriveSim<2> sim;
  OdriveDrive x{bus.endpoint(0), drive_config(0)};
  OdriveDrive y{bus.endpoint(0), drive_config(1)};
  ManualClock clock{1'000'000};
  std::vector<CanFrame> log;  // everything on the bus, in order

  Rig(double x0_turns = 0.0, double y0_turns = 0.0) {
    sim.axis(0).configure(sim_config(0, x0_turns));
    sim.axis(1).configure(sim_config(1, y0_turns));
  }
  std::int64_t now() const { return clock.now_us(); }
  /// Advances time and lets the simulated drives run; records the bus.
  void tick_sim(std::int64_t dt_us) {
    clock.advance_us(dt_us);
    sim.poll(bus.endpoint(1), now());
    sniff();
  }
  void sniff() {
    CanFrame f;
    while (bus.endpoint(2).receive(&f, 0) == RxStatus::frame) log.push_back(f);
  }
  /// Feeds the host endpoint's frames to the drives and polls them (the drive-only tests).
  void host_poll() {
    CanFrame f;
    while (bus.endpoint(0).receive(&f, 0) == RxStatus::frame) {
      x.on_frame(f, now());
      y.on_frame(f, now());
    }
    x.poll(now());
    y.poll(now());
    sniff();
  }
  /// Frames with this ID in the log from index `from` on.
  std::vector<CanFrame> frames(std::uint32_t id, std::size_t from = 0) const {
    std::vector<CanFrame> out;
    for (std::size_t i = from; i < log.size(); ++i) {
      if (log[i].id == id) out.push_back(log[i]);
    }
    return out;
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

}  // namespace rig

#endif  // ROAM_TESTS_PORT_RIG_HPP_INCLUDED
