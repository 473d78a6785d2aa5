// host_controller — roam's streamer through the library API: a 2-axis ODrive pair follows a
// ROAM field (an ellipse between the start and the attractor) at 500 Hz, stops at the
// attractor, and prints the cycle-time statistics.
//
//   host_controller --iface vcan0        # real SocketCAN (run `roam drive-sim --node 0 --node 1` too)
//   host_controller --loopback           # no CAN at all: simulated axes in-process, real clock
//   host_controller --loopback --virtual-time   # ... and simulated time: deterministic, as fast
//                                                 # as the machine allows (what the install test runs)
//   options: --rate-hz 500  --rt 50 (SCHED_FIFO priority)  --mlock
//
// What it shows: the transport and clock are interfaces (SocketCanTransport or a LoopbackBus
// endpoint; MonotonicClock), the drives are protocol adapters behind VelocityDrive, the field
// is any callable; Streamer::run paces the loop and stops the drives on every exit path.
#include <roam/roam.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "roam/port/linux/monotonic_clock.hpp"
#include "roam/port/linux/realtime.hpp"
#include "roam/port/linux/socketcan_transport.hpp"
#include "roam/port/linux/stop_signals.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/sim/odrive_sim.hpp"
#include "roam/port/streamer.hpp"

namespace {

using namespace roam::port;

// The field: the core's ROAM around one ellipse, linear dynamics toward (4, 1).
struct SceneField {
  roam::Scene<double, 2, 1> scene;
  SceneField() {
    scene.dynamics.attractor << 4.0, 1.0;
    roam::Obstacle<double, 2> e;
    e.center << 1.0, 0.5;
    e.semi_axes << 0.6, 1.0;
    scene.obstacles.push_back(e);
  }
  bool operator()(const double* x, double* v) const {
    const roam::Result<double, 2> r = roam::evaluate(scene, roam::Vector<double, 2>(x[0], x[1]));
    v[0] = r.velocity[0];
    v[1] = r.velocity[1];
    return r.ok();
  }
};

// --loopback: the simulated drives run whenever the streamer sleeps.
struct SimulatingClock final : Clock {
  MonotonicClock real;
  OdriveSim<2>* sim = nullptr;
  Transport* drive_side = nullptr;
  std::int64_t now_us() const override { return real.now_us(); }
  bool sleep_until_us(std::int64_t t) override {
    sim->poll(*drive_side, real.now_us());
    return real.sleep_until_us(t);
  }
};

// --loopback --virtual-time: time moves only when the streamer sleeps, so a loaded machine cannot
// stall the loop past its own watchdogs; the simulated drives run in each sleep.
struct VirtualTime {
  ManualClock clock;
  OdriveSim<2>* sim = nullptr;
  Transport* drive_side = nullptr;
  static void run_sim(void* self, std::int64_t /*from_us*/, std::int64_t to_us) {
    auto* v = static_cast<VirtualTime*>(self);
    v->sim->poll(*v->drive_side, to_us);
  }
};

void print_stats(const char* name, const CycleStats& s) {
  std::printf("  %-16s mean %7.1f us   p99 %6lld us   max %6lld us\n", name, s.mean_us(),
              static_cast<long long>(s.percentile_us(0.99)), static_cast<long long>(s.max_us()));
}

}  // namespace

int main(int argc, char** argv) {
  const char* iface = "vcan0";
  bool loopback = false, virtual_time = false, lock = false;
  double rate_hz = 500.0;
  int rt = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--iface") && i + 1 < argc) iface = argv[++i];
    else if (!std::strcmp(argv[i], "--loopback")) loopback = true;
    else if (!std::strcmp(argv[i], "--virtual-time")) virtual_time = true;
    else if (!std::strcmp(argv[i], "--rate-hz") && i + 1 < argc) rate_hz = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--rt") && i + 1 < argc) rt = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--mlock")) lock = true;
    else { std::fprintf(stderr, "usage: host_controller [--iface IF | --loopback [--virtual-time]] [--rate-hz R] [--rt PRIO] [--mlock]\n"); return 2; }
  }
  if (!(rate_hz > 0.0 && rate_hz <= 10000.0)) return 2;
  if (virtual_time && !loopback) {
    std::fprintf(stderr, "host_controller: --virtual-time needs --loopback (real drives run on real time)\n");
    return 2;
  }

  static LoopbackBus<2, 1024> bus;   // static: fixed capacity, not on the stack
  static OdriveSim<2> sim;
  static SocketCanTransport can;
  Transport* transport = &bus.endpoint(0);
  if (!loopback) {
    const CanFilter filters[] = {{0x001, 0x7FF, false}, {0x009, 0x7FF, false},
                                 {0x021, 0x7FF, false}, {0x029, 0x7FF, false}};
    SocketCanOptions opt;
    opt.filters = filters;
    opt.filter_count = 4;
    if (const int err = can.open(iface, opt)) {
      std::fprintf(stderr, "host_controller: %s: %s\n", iface, std::strerror(err));
      return 1;
    }
    transport = &can;
  } else {
    for (int k = 0; k < 2; ++k) {
      OdriveSimConfig c;
      c.node_id = std::uint8_t(k);
      c.watchdog_timeout_us = 200'000;
      c.initial_pos_turns = k == 0 ? -1.0 : 0.0;  // start (-2, 0) at 0.5 turn per unit
      sim.axis(k).configure(c);
    }
  }

  OdriveDriveConfig cx, cy;
  cx.node_id = 0;
  cy.node_id = 1;
  OdriveDrive x(*transport, cx), y(*transport, cy);
  VelocityDrive* drives[2] = {&x, &y};
  StreamerConfig<2> cfg;
  cfg.period_us = static_cast<std::int64_t>(1e6 / rate_hz);
  cfg.turns_per_unit[0] = cfg.turns_per_unit[1] = 0.5;
  cfg.attractor[0] = 4.0;
  cfg.attractor[1] = 1.0;
  cfg.max_vel_turns_per_s = 2.0;
  cfg.max_accel_turns_per_s2 = 20.0;
  cfg.goal_tolerance_units = 0.05;
  SceneField field;
  Streamer<2, SceneField> streamer(*transport, drives, field, cfg);

  // Without the handlers a signal would end the process with the drives enabled: no loop then.
  if (const int err = install_stop_signals()) {
    std::fprintf(stderr, "host_controller: cannot install the stop signal handlers: %s\n", std::strerror(err));
    return 2;
  }
  const RealtimeResult r = setup_realtime({rt, lock});
  SimulatingClock sclock;
  sclock.sim = &sim;
  sclock.drive_side = &bus.endpoint(1);
  MonotonicClock mclock;
  static VirtualTime vtime;
  vtime.sim = &sim;
  vtime.drive_side = &bus.endpoint(1);
  vtime.clock.set_sleep_hook(&VirtualTime::run_sim, &vtime);
  Clock& clock = virtual_time ? static_cast<Clock&>(vtime.clock)
                 : loopback   ? static_cast<Clock&>(sclock)
                              : static_cast<Clock&>(mclock);

  const StopReason why = streamer.run(clock, &stop_flag(), 30'000'000);
  char faults[128];
  std::printf("stopped: %s, faults: %s\n", stop_reason_name(why),
              streamer.faults() ? drive_fault_names(streamer.faults(), faults, sizeof faults) : "none");
  double pos[2];
  streamer.position(clock.now_us(), pos);
  std::printf("position (%.4f, %.4f); %llu cycles at %.0f Hz, %llu overruns; SCHED_FIFO %s, mlockall %s\n",
              pos[0], pos[1], static_cast<unsigned long long>(streamer.counters().cycles), rate_hz,
              static_cast<unsigned long long>(streamer.counters().overruns), r.sched_fifo ? "on" : "off",
              r.memory_locked ? "on" : "off");
  print_stats("period", streamer.period());
  print_stats("wake-up latency", streamer.latency());
  print_stats("compute", streamer.compute());
  return why == StopReason::fault ? 3 : 0;
}
