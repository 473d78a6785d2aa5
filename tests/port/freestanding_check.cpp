// The portable port headers build with exceptions and RTTI off and no OS headers, as on a
// microcontroller (compiled with -fno-exceptions -fno-rtti): encode a command, run a
// simulated axis and a streamer over the loopback bus, arm a simulated CiA 402 drive.
#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/clock.hpp"
#include "roam/port/cycle_stats.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/sdo_client.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/sim/odrive_sim.hpp"
#include "roam/port/streamer.hpp"
#include "roam/port/transport.hpp"
#include "roam/port/velocity_limiter.hpp"

namespace {
struct Field {
  bool operator()(const double* x, double* v) const {
    v[0] = -x[0];
    return true;
  }
};
}  // namespace

int main() {
  using namespace roam::port;
  static LoopbackBus<2, 64> bus;
  OdriveSim<1> sim;
  OdriveSimConfig sc;
  sc.initial_pos_turns = 1.0;
  sc.watchdog_timeout_us = 200'000;  // the adapter proves it at arm (its default: 200 ms)
  sim.axis(0).configure(sc);
  OdriveDrive drive(bus.endpoint(0), OdriveDriveConfig{});
  VelocityDrive* drives[1] = {&drive};
  StreamerConfig<1> cfg;
  cfg.turns_per_unit[0] = 1.0;
  cfg.goal_tolerance_units = 0.01;
  Field field;
  Streamer<1, Field> s(bus.endpoint(0), drives, field, cfg);
  ManualClock clock;
  s.start(clock.now_us());
  for (int i = 0; i < 20000 && s.phase() != StreamPhase::stopped; ++i) {
    clock.advance_us(2000);
    sim.poll(bus.endpoint(1), clock.now_us());
    s.step(clock.now_us());
  }
  if (s.reason() != StopReason::goal_reached) return 1;
  // A CiA 402 drive armed against its simulation (SDO client, master, state machine).
  static LoopbackBus<2, 256> co_bus;
  Cia402Sim co_sim;
  co_sim.configure(Cia402SimConfig{});
  CanopenMaster master(co_bus.endpoint(0), CanopenMasterConfig{});
  Cia402Drive co(co_bus.endpoint(0), master, Cia402DriveConfig{});
  co_sim.poll(co_bus.endpoint(1), clock.now_us());  // boots: its boot-up message precedes arm()
  co.arm(clock.now_us());
  for (int i = 0; i < 1000 && co.feedback(clock.now_us()).state == DriveState::arming; ++i) {
    clock.advance_us(2000);
    co_sim.poll(co_bus.endpoint(1), clock.now_us());
    CanFrame f;
    while (co_bus.endpoint(0).receive(&f, 0) == RxStatus::frame) co.on_frame(f, clock.now_us());
    co.poll(clock.now_us());
    co.command(0.0, clock.now_us());
  }
  return co.feedback(clock.now_us()).state == DriveState::armed ? 0 : 2;
}
