// No heap after start-up in the port. Every allocation function of the program is replaced by
// a counting one. The buses, drives, masters, simulated drives and streamers are built first
// (start-up); then, with counting armed, each streamer arms, streams a ROAM scene (the core's
// evaluate) for seconds of manual-clock time under garbage frames, loses a drive's heartbeat,
// latches, stops the drives, is re-armed and streams again — for ODrive CAN Simple and for
// CiA 402. The count must stay at zero. The test first proves that the counters see an
// allocation. (It replaces malloc, as AddressSanitizer does: release tier only.)
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>

#include "counting_allocator.hpp"
#include "example_scenes.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/clock.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/sim/odrive_sim.hpp"
#include "roam/port/streamer.hpp"

namespace {

using namespace roam::port;

using Armed = roam_test::AllocationsArmed;

// The ROAM field of the ellipse-and-box scene, through the core's evaluate.
struct SceneField {
  roam_test::Scene2<double> scene = roam_test::ellipse_box_2d<double>();
  bool operator()(const double* x, double* v) const {
    const roam::Result<double, 2> r = roam::evaluate(scene, roam::Vector<double, 2>(x[0], x[1]));
    v[0] = r.velocity[0];
    v[1] = r.velocity[1];
    return r.ok();
  }
};

StreamerConfig<2> stream_config() {
  StreamerConfig<2> c;
  c.period_us = 2000;
  c.turns_per_unit[0] = c.turns_per_unit[1] = 0.5;
  c.offset_units[0] = -4.0;  // the scene's start region, away from its attractor
  c.max_vel_turns_per_s = 2.0;
  c.max_accel_turns_per_s2 = 20.0;
  c.goal_tolerance_units = 0.0;  // stream for the whole run
  return c;
}

// Garbage on the bus every cycle: unknown IDs (nodes 0x40..0x7F: no drive's), RTRs, and wrong
// lengths on the drives' IDs (an ODrive heartbeat is 8 bytes, a TPDO1 3).
void inject_garbage(Transport& bus, std::uint32_t cycle) {
  CanFrame f;
  f.id = 0x740u + (cycle % 0x40u);
  f.len = std::uint8_t(cycle % 9u);
  for (int i = 0; i < 8; ++i) f.data[i] = std::uint8_t(cycle * 31u + unsigned(i));
  if (cycle % 5u == 0) f.flags = kFlagRemote;
  bus.send(f);
  f.flags = 0;
  f.id = (cycle & 1u) ? 0x009u : 0x182u;
  f.len = (cycle & 1u) ? 3 : 5;
  bus.send(f);
}

template <typename Tick>
void stream_for(Streamer<2, SceneField>& s, ManualClock& clock, Transport& noise, int cycles, Tick tick) {
  for (int i = 0; i < cycles; ++i) {
    clock.advance_us(2000);
    inject_garbage(noise, std::uint32_t(i));
    tick(clock.now_us());
    s.step(clock.now_us());
  }
}

}  // namespace

TEST_CASE("the counters see an allocation (so the next tests can fail)") {
  CHECK(roam_test::allocations_seen_by_probe() == 2);
}

TEST_CASE("ODrive: arm, stream under garbage, heartbeat loss, stop, re-arm, stream: no allocation") {
  // start-up: everything built
  static LoopbackBus<2, 4096> bus;
  static OdriveSim<2> sim;
  for (int a = 0; a < 2; ++a) {
    OdriveSimConfig c;
    c.node_id = std::uint8_t(a);
    c.watchdog_timeout_us = 100'000;
    c.initial_pos_turns = 0.5;
    sim.axis(a).configure(c);
  }
  OdriveDriveConfig dc;
  dc.heartbeat_timeout_us = 250'000;
  dc.node_id = 0;
  static OdriveDrive x(bus.endpoint(0), dc);
  dc.node_id = 1;
  static OdriveDrive y(bus.endpoint(0), dc);
  VelocityDrive* drives[2] = {&x, &y};
  static SceneField field;
  static Streamer<2, SceneField> s(bus.endpoint(0), drives, field, stream_config());
  ManualClock clock(1'000'000);
  REQUIRE(s.configured());
  bool silent = false;
  auto tick = [&](std::int64_t now) {
    if (!silent) sim.poll(bus.endpoint(1), now);
  };

  long seen;
  StreamPhase after_loss;
  std::uint64_t cycles;
  {
    Armed armed;
    s.start(clock.now_us());
    stream_for(s, clock, bus.endpoint(1), 1500, tick);  // 3 s
    silent = true;                                      // the drives go quiet
    stream_for(s, clock, bus.endpoint(1), 200, tick);
    after_loss = s.phase();
    silent = false;
    stream_for(s, clock, bus.endpoint(1), 100, tick);   // drives back, streamer latched
    s.rearm(clock.now_us());
    stream_for(s, clock, bus.endpoint(1), 1500, tick);
    cycles = s.counters().cycles;
    seen = armed.count();
  }
  CHECK(after_loss == StreamPhase::faulted);
  CHECK(s.phase() == StreamPhase::running);
  CHECK(cycles >= 3000);
  CHECK(s.counters().unknown_frames > 0);  // the garbage reached the streamer
  CHECK(seen == 0);
}

TEST_CASE("CiA 402: configure, arm, stream under garbage, heartbeat loss, stop, re-arm, stream: no allocation") {
  static LoopbackBus<2, 4096> bus;
  static Cia402Sim sim[2];
  for (int a = 0; a < 2; ++a) {
    Cia402SimConfig c;
    c.node_id = std::uint8_t(2 + a);
    c.initial_pos_turns = 0.5;
    sim[a].configure(c);
  }
  static CanopenMaster master(bus.endpoint(0), CanopenMasterConfig{});
  Cia402DriveConfig dc;
  dc.heartbeat_timeout_us = 250'000;
  dc.node_id = 2;
  static Cia402Drive x(bus.endpoint(0), master, dc);
  dc.node_id = 3;
  static Cia402Drive y(bus.endpoint(0), master, dc);
  VelocityDrive* drives[2] = {&x, &y};
  static SceneField field;
  static Streamer<2, SceneField> s(bus.endpoint(0), drives, field, stream_config());
  ManualClock clock(1'000'000);
  REQUIRE(s.configured());
  bool silent = false;
  auto tick = [&](std::int64_t now) {
    if (silent) return;
    Transport& ep = bus.endpoint(1);
    CanFrame f;
    while (ep.receive(&f, 0) == RxStatus::frame) {
      sim[0].on_frame(f, now, ep);
      sim[1].on_frame(f, now, ep);
    }
    sim[0].step(now, ep);
    sim[1].step(now, ep);
  };

  long seen;
  StreamPhase before_loss, after_loss;
  std::uint64_t cycles;
  {
    Armed armed;
    tick(clock.now_us());  // boot-up messages
    s.start(clock.now_us());
    stream_for(s, clock, bus.endpoint(1), 1500, tick);
    before_loss = s.phase();
    silent = true;
    stream_for(s, clock, bus.endpoint(1), 200, tick);
    after_loss = s.phase();
    silent = false;
    stream_for(s, clock, bus.endpoint(1), 100, tick);
    s.rearm(clock.now_us());
    stream_for(s, clock, bus.endpoint(1), 1500, tick);
    cycles = s.counters().cycles;
    seen = armed.count();
  }
  CHECK(before_loss == StreamPhase::running);
  INFO("faults: ", s.faults());
  CHECK(after_loss == StreamPhase::faulted);
  CHECK(cycles >= 3000);
  CHECK(s.counters().unknown_frames > 0);
  CHECK(seen == 0);
}
