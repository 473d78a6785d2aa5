// The streamer on the loopback bus against two simulated axes, with a ManualClock: closed loop
// to the attractor with every command within limits, and each safety behaviour of
// docs/can.md §2 (bus-off latch and explicit re-arm, host watchdog, stale feedback,
// heartbeat loss, non-finite field, stop flag, overruns, garbage and floods on the bus).
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "rig.hpp"
#include "roam/port/linux/stop_signals.hpp"
#include "roam/port/streamer.hpp"
#include <roam/roam.hpp>

using namespace roam::port;
using rig::Rig;

namespace {

constexpr double kTurnsPerUnit = 0.5;

// f(x) = -(x - a), task units; optionally poisoned or slow.
struct LinearField {
  double attractor[2] = {0.0, 0.0};
  int calls = 0;
  int nan_after = -1;       // from this call on: NaN
  ManualClock* slow_clock = nullptr;
  int slow_call = -1;
  std::int64_t slow_us = 0;
  bool operator()(const double* x, double* v) {
    ++calls;
    if (slow_clock != nullptr && calls == slow_call) slow_clock->advance_us(slow_us);
    for (int k = 0; k < 2; ++k) v[k] = -(x[k] - attractor[k]);
    if (nan_after >= 0 && calls > nan_after) v[1] = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
};

// A field that decides its own goal and faults (as an arm's does): the linear field, the goal
// within `goal_radius` of the attractor, and `fault` from call `fault_after` on.
struct VerdictField {
  LinearField linear;
  double goal_radius = 0.0;
  int fault_after = -1;
  std::uint32_t fault = kDriveFaultLinkCollision;
  FieldVerdict operator()(const double* x, double* v) {
    FieldVerdict out;
    linear(x, v);
    if (std::hypot(x[0], x[1]) <= goal_radius) out.goal = true;
    if (fault_after >= 0 && linear.calls > fault_after) out.fault = fault;
    return out;
  }
};

StreamerConfig<2> config() {
  StreamerConfig<2> c;
  c.period_us = 2000;
  c.turns_per_unit[0] = c.turns_per_unit[1] = kTurnsPerUnit;
  c.max_vel_turns_per_s = 2.0;
  c.max_accel_turns_per_s2 = 20.0;
  c.goal_tolerance_units = 0.05;
  return c;
}

template <typename Field>
struct Bench {
  Rig r;
  Field field;
  VelocityDrive* drives[2];
  Streamer<2, Field> s;
  std::vector<CycleRecord<2>> records;
  Bench(double x0, double y0, const StreamerConfig<2>& c = config())
      : r(x0 * kTurnsPerUnit, y0 * kTurnsPerUnit), drives{&r.x, &r.y}, s(r.bus.endpoint(0), drives, field, c) {
    s.set_cycle_hook([](void* ctx, const CycleRecord<2>& rec) {
      static_cast<Bench*>(ctx)->records.push_back(rec);
    }, this);
    r.clock.set_sleep_hook([](void* ctx, std::int64_t from, std::int64_t to) {
      Rig& rr = static_cast<Bench*>(ctx)->r;
      // the drives run while the host sleeps (1 ms steps)
      for (std::int64_t t = from + 1000; t <= to; t += 1000) {
        rr.sim.poll(rr.bus.endpoint(1), t);
      }
      rr.sim.poll(rr.bus.endpoint(1), to);
      rr.sniff();
    }, this);
  }
  void cycle() {
    r.tick_sim(2000);
    s.step(r.now());
  }
  void cycles(int n) { for (int i = 0; i < n; ++i) cycle(); }
  void run_until(StreamPhase p, int max_cycles) {
    for (int i = 0; i < max_cycles && s.phase() != p; ++i) cycle();
  }
};

// Every command sent on the bus is finite, within the velocity limit and the slew limit.
void check_commands(const Rig& r, const StreamerConfig<2>& c) {
  for (std::uint8_t node = 0; node < 2; ++node) {
    const auto v = r.frames(odrive::make_id(node, odrive::kSetInputVel));
    float prev = 0.f;
    for (const CanFrame& f : v) {
      float vel = 0, t = 0;
      REQUIRE(odrive::decode_set_input_vel(f, &vel, &t) == odrive::Decode::ok);
      REQUIRE(std::isfinite(vel));
      REQUIRE(std::fabs(double(vel)) <= c.max_vel_turns_per_s + 1e-6);
      // Zero (a safe stop) may come at any time; otherwise the slew limit over one period.
      if (vel != 0.f) {
        REQUIRE(std::fabs(double(vel - prev)) <= c.max_accel_turns_per_s2 * 2.0 * double(c.period_us) * 1e-6 + 1e-5);
      }
      prev = vel;
    }
  }
}

}  // namespace

TEST_CASE("closed loop reaches the attractor; limits hold; stop is zero then idle") {
  Bench<LinearField> b(3.0, -2.0);
  REQUIRE(b.s.configured());
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::stopped, 10000);
  REQUIRE(b.s.phase() == StreamPhase::stopped);
  CHECK(b.s.reason() == StopReason::goal_reached);
  CHECK(b.s.faults() == 0);
  double x[2];
  b.s.position(b.r.now(), x);
  CHECK(std::hypot(x[0], x[1]) <= 0.05 + 0.01);
  CHECK(b.s.counters().stale_feedback == 0);
  CHECK(b.s.counters().unknown_frames == 0);
  // Every record that says running carries the position it used (the step that finishes arming
  // still says arming: it evaluated nothing).
  int running = 0;
  for (const CycleRecord<2>& rec : b.records) {
    if (rec.phase != StreamPhase::running) continue;
    ++running;
    CHECK(rec.max_position_age_us < kAgeNever);
    CHECK(std::hypot(rec.x[0], rec.x[1]) > 0.0);
  }
  CHECK(running > 100);
  b.r.tick_sim(1000);
  for (int k = 0; k < 2; ++k) {
    CHECK(b.r.sim.axis(k).state() == odrive::kStateIdle);
    CHECK(b.r.sim.axis(k).axis_error() == 0);
    const auto cmds = b.r.host_commands(std::uint8_t(k));
    REQUIRE(cmds.size() >= 2);
    CHECK(cmds[cmds.size() - 2] == odrive::kSetInputVel);
    CHECK(cmds.back() == odrive::kSetAxisState);
    CHECK(rig::input_vel_of(b.r.frames(odrive::make_id(std::uint8_t(k), odrive::kSetInputVel)).back()) == 0.f);
  }
  check_commands(b.r, config());
  // It took the time the velocity limit implies, at least: 3.6 units at ≤ 4 units/s.
  CHECK(b.s.counters().cycles > 450);
}

TEST_CASE("with a core scene and an obstacle in the way the path never enters it") {
  roam::Scene<double, 2, 2> scene;
  scene.dynamics.attractor << 0.0, 0.0;
  roam::Obstacle<double, 2> ellipse;
  ellipse.center << 1.5, 0.0;
  ellipse.semi_axes << 0.4, 0.6;
  scene.obstacles.push_back(ellipse);
  struct SceneField {
    const roam::Scene<double, 2, 2>* scene = nullptr;
    bool operator()(const double* x, double* v) const {
      const roam::Result<double, 2> r = roam::evaluate(*scene, roam::Vector<double, 2>(x[0], x[1]));
      v[0] = r.velocity[0];
      v[1] = r.velocity[1];
      return r.ok();
    }
  };
  Bench<SceneField> b(3.0, 0.05);
  b.field.scene = &scene;
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::stopped, 20000);
  CHECK(b.s.reason() == StopReason::goal_reached);
  double min_gamma = 1e9;
  for (const CycleRecord<2>& rec : b.records) {
    if (rec.phase != StreamPhase::running) continue;
    min_gamma = std::min(min_gamma, roam::gamma_at(ellipse, roam::Vector<double, 2>(rec.x[0], rec.x[1])));
  }
  CHECK(min_gamma > 1.0);
  check_commands(b.r, config());
}

TEST_CASE("bus-off: acted on at the event, latched, explicit re-arm after recovery") {
  Bench<LinearField> b(3.0, 3.0);
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::running, 1000);
  b.cycles(50);
  REQUIRE(b.s.phase() == StreamPhase::running);
  b.r.bus.set_bus_off(0);
  b.r.bus.recover(0);  // already recovered when the loop looks: the event still counts
  b.cycle();
  CHECK(b.s.phase() == StreamPhase::faulted);
  CHECK((b.s.faults() & kDriveFaultBusOff) != 0);
  // Latched: no motion commands for a long time, the drives idle.
  b.r.tick_sim(1000);  // the safe stop of the latch reaches the bus (and the log)
  const std::size_t from = b.r.log.size();
  b.cycles(500);
  CHECK(b.s.phase() == StreamPhase::faulted);
  CHECK(b.r.frames(odrive::make_id(0, odrive::kSetInputVel), from).empty());
  CHECK(b.r.sim.axis(0).state() == odrive::kStateIdle);
  CHECK_FALSE(b.s.start(b.r.now()));  // start() does not clear a latch
  REQUIRE(b.s.rearm(b.r.now()));
  b.run_until(StreamPhase::stopped, 20000);
  CHECK(b.s.reason() == StopReason::goal_reached);
  CHECK(b.s.faults() == 0);
}

TEST_CASE("bus-off while it lasts: re-arming fails again") {
  Bench<LinearField> b(3.0, 3.0);
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::running, 1000);
  b.r.bus.set_bus_off(0);
  b.cycle();
  REQUIRE(b.s.phase() == StreamPhase::faulted);
  b.s.rearm(b.r.now());
  b.cycles(5);
  CHECK(b.s.phase() == StreamPhase::faulted);
  CHECK((b.s.faults() & kDriveFaultBusOff) != 0);
}

TEST_CASE("host watchdog: a stalled loop latches setpoint-timeout instead of sending late") {
  Bench<LinearField> b(3.0, 3.0);
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::running, 1000);
  b.cycles(20);
  b.r.tick_sim(1000);
  const std::size_t from = b.r.log.size();
  for (int i = 0; i < 150; ++i) b.r.tick_sim(1000);  // the host was stuck for 150 ms (> 100 ms)
  b.s.step(b.r.now());
  CHECK(b.s.phase() == StreamPhase::faulted);
  CHECK((b.s.faults() & kDriveFaultSetpointTimeout) != 0);
  b.r.sniff();
  for (const CanFrame& f : b.r.frames(odrive::make_id(0, odrive::kSetInputVel), from)) {
    CHECK(rig::input_vel_of(f) == 0.f);
  }
  // Meanwhile the drive-side watchdog (100 ms) had already idled the axes.
  CHECK(b.r.sim.axis(0).counters().watchdog_expiries == 1);
}

TEST_CASE("stale feedback is refused: zero target, then a latched fault") {
  Bench<LinearField> b(3.0, 3.0);
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::running, 1000);
  b.cycles(100);
  const double vel_before = b.records.back().cmd_turns_per_s[0];
  REQUIRE(std::fabs(vel_before) > 0.5);
  b.r.sim.axis(0).set_estimates(false);
  b.cycles(40);  // 80 ms: stale after 50 ms
  CHECK(b.s.counters().stale_feedback > 0);
  CHECK(b.s.phase() == StreamPhase::running);
  CHECK(std::fabs(b.records.back().cmd_turns_per_s[0]) < std::fabs(vel_before));  // ramping to 0
  b.cycles(150);
  CHECK(b.s.phase() == StreamPhase::faulted);
  CHECK((b.s.faults() & kDriveFaultStaleFeedback) != 0);
  check_commands(b.r, config());
}

TEST_CASE("heartbeat loss of one drive stops both within 3 heartbeat periods") {
  Bench<LinearField> b(3.0, 3.0);
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::running, 1000);
  b.cycles(100);
  b.r.sim.axis(1).set_heartbeats(false);
  const std::int64_t t0 = b.r.now();
  b.run_until(StreamPhase::faulted, 1000);
  REQUIRE(b.s.phase() == StreamPhase::faulted);
  CHECK(b.r.now() - t0 <= 300'000);
  CHECK(b.s.faults() == kDriveFaultHeartbeatLost);
  b.r.tick_sim(1000);
  CHECK(b.r.sim.axis(0).state() == odrive::kStateIdle);
  CHECK(b.r.sim.axis(1).state() == odrive::kStateIdle);
  CHECK(b.r.y.counters().heartbeat_misses == 1);
}

TEST_CASE("a NaN from the field: zero, fault, nothing non-finite on the wire") {
  Bench<LinearField> b(3.0, 3.0);
  b.field.nan_after = 100;
  REQUIRE(b.s.start(b.r.now()));
  b.run_until(StreamPhase::faulted, 2000);
  CHECK(b.s.phase() == StreamPhase::faulted);
  CHECK((b.s.faults() & kDriveFaultNonFinite) != 0);
  CHECK(b.s.counters().field_faults == 1);
  check_commands(b.r, config());
}

TEST_CASE("a FieldVerdict: its goal stops at the goal, its fault latches that fault") {
  StreamerConfig<2> c = config();
  c.goal_tolerance_units = 0.0;  // the streamer's own goal off: the field decides
  {
    Bench<VerdictField> b(3.0, -2.0, c);
    b.field.goal_radius = 0.2;
    REQUIRE(b.s.start(b.r.now()));
    b.run_until(StreamPhase::stopped, 10000);
    REQUIRE(b.s.phase() == StreamPhase::stopped);
    CHECK(b.s.reason() == StopReason::goal_reached);
    double x[2];
    b.s.position(b.r.now(), x);
    CHECK(std::hypot(x[0], x[1]) <= 0.2 + 0.02);
    CHECK(std::hypot(x[0], x[1]) > 0.1);  // stopped at the field's goal, not closer
  }
  {
    Bench<VerdictField> b(3.0, -2.0, c);
    b.field.fault_after = 100;
    REQUIRE(b.s.start(b.r.now()));
    b.run_until(StreamPhase::faulted, 2000);
    REQUIRE(b.s.phase() == StreamPhase::faulted);
    CHECK(b.s.faults() == kDriveFaultLinkCollision);
    CHECK(b.s.counters().field_faults == 1);
    CHECK(b.field.linear.calls == 101);  // nothing evaluated after the fault
    char buf[64];
    CHECK(std::string(drive_fault_names(b.s.faults(), buf, int(sizeof buf))) == "link-collision");
    b.cycles(100);
    check_commands(b.r, c);
    CHECK(b.r.sim.axis(0).state() == odrive::kStateIdle);
    CHECK(b.r.sim.axis(1).state() == odrive::kStateIdle);
  }
}

TEST_CASE("run(): paced by the clock, overruns skipped, stop flag → zero then idle") {
  Bench<LinearField> b(30.0, 30.0);  // far: it does not reach the goal in the test
  b.field.slow_clock = &b.r.clock;
  b.field.slow_call = 50;
  b.field.slow_us = 7'000;  // one cycle takes 7 ms: 3 deadlines missed... or 4
  std::atomic<bool> stop{false};
  struct Ctx { Bench<LinearField>* b; std::atomic<bool>* stop; } ctx{&b, &stop};
  b.s.set_cycle_hook([](void* c, const CycleRecord<2>& rec) {
    auto* x = static_cast<Ctx*>(c);
    x->b->records.push_back(rec);
    if (x->b->s.counters().cycles == 400) x->stop->store(true);
  }, &ctx);
  const std::int64_t t0 = b.r.now();
  const StopReason why = b.s.run(b.r.clock, &stop, 0);
  CHECK(why == StopReason::stop_requested);
  CHECK(b.s.counters().overruns == 3);
  // 401 cycles of 2 ms, plus the 3 skipped periods (and the 7 ms cycle's own period)
  CHECK(b.r.now() - t0 == (400 + 3) * 2000);
  CHECK(b.s.compute().max_us() == 7000);
  CHECK(b.s.latency().max_us() == 0);
  b.r.tick_sim(1000);
  CHECK(b.r.sim.axis(0).state() == odrive::kStateIdle);
  CHECK(rig::input_vel_of(b.r.frames(odrive::make_id(0, odrive::kSetInputVel)).back()) == 0.f);
  // the duration limit
  Bench<LinearField> d(30.0, 30.0);
  CHECK(d.s.run(d.r.clock, nullptr, 500'000) == StopReason::duration);
  CHECK(d.s.counters().cycles == 251);
}

TEST_CASE("garbage, unknown IDs and a flood do not disturb the loop") {
  Bench<LinearField> b(3.0, -3.0);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> id(0, 0x7FF), len(0, 15), byte(0, 255), kind(0, 9);
  REQUIRE(b.s.start(b.r.now()));
  std::uint64_t injected = 0;
  for (int i = 0; i < 20000 && b.s.phase() != StreamPhase::stopped; ++i) {
    for (int n = 0; n < 20; ++n) {  // 10 000 frames/s of junk
      CanFrame f;
      f.id = std::uint32_t(id(rng));
      f.len = std::uint8_t(len(rng));
      for (int j = 0; j < 8; ++j) f.data[j] = std::uint8_t(byte(rng));
      const int k = kind(rng);
      if (k == 0) f.flags = kFlagRemote;
      if (k == 1) f.flags = kFlagExtended;
      if (k == 2) { f.flags = kFlagFd; f.len = 64; }
      if (f.len > 8 && !(f.flags & kFlagFd)) f.len = 8 + std::uint8_t(f.len % 2);  // 8 or 9 (invalid)
      // Well-formed traffic of our own nodes is indistinguishable from the real thing (a
      // random Estop would stop the drive, rightly): junk heartbeats and estimates of nodes
      // 0 and 1 get a wrong length, and junk commands to them go to node 2 + instead.
      const std::uint8_t cmd = odrive::command_of(f.id);
      if (odrive::node_of(f.id) <= 1 && !(f.flags & kFlagExtended)) {
        if (cmd == odrive::kHeartbeat || cmd == odrive::kEncoderEstimates) {
          if (f.len == 8) f.len = 3;
        } else {
          f.id |= 0x40;
        }
      }
      b.r.bus.inject(f, 2);  // to host and sim (not to the sniffer)
      ++injected;
    }
    b.cycle();
  }
  CHECK(b.s.phase() == StreamPhase::stopped);
  CHECK(b.s.reason() == StopReason::goal_reached);
  CHECK(b.s.faults() == 0);
  CHECK(b.s.counters().unknown_frames > injected / 2);
  CHECK(b.r.x.counters().malformed_frames + b.r.y.counters().malformed_frames > 0);
  check_commands(b.r, config());
}

TEST_CASE("an unconfigured streamer never arms") {
  StreamerConfig<2> c = config();
  c.turns_per_unit[1] = 0.0;
  Bench<LinearField> b(1.0, 1.0, c);
  CHECK_FALSE(b.s.configured());
  CHECK_FALSE(b.s.start(b.r.now()));
  CHECK(b.s.run(b.r.clock, nullptr, 100'000) == StopReason::fault);
  b.r.sniff();
  CHECK(b.r.frames(odrive::make_id(0, odrive::kSetAxisState)).size() <= 1);  // only the IDLE
  c = config();
  c.max_vel_turns_per_s = std::nan("");
  Bench<LinearField> n(1.0, 1.0, c);
  CHECK_FALSE(n.s.configured());
}

TEST_CASE("a stop requested before start() arms nothing (the flag set before run())") {
  Bench<LinearField> b(30.0, 30.0);
  std::atomic<bool> stop{true};  // e.g. SIGTERM during the set-up
  const std::size_t from = b.r.log.size();
  CHECK(b.s.run(b.r.clock, &stop, 0) == StopReason::stop_requested);
  CHECK(b.s.phase() == StreamPhase::stopped);
  CHECK(b.s.faults() == 0);
  b.r.tick_sim(10'000);
  for (std::uint8_t node = 0; node < 2; ++node) {
    CHECK(b.r.frames(odrive::make_id(node, odrive::kClearErrors), from).empty());
    for (const CanFrame& f : b.r.frames(odrive::make_id(node, odrive::kSetAxisState), from)) {
      std::uint32_t state = 0;
      REQUIRE(odrive::decode_set_axis_state(f, &state) == odrive::Decode::ok);
      CHECK(state != odrive::kStateClosedLoop);
    }
    CHECK(b.r.sim.axis(node).state() == odrive::kStateIdle);
  }
  CHECK(b.r.x.feedback(b.r.now()).state == DriveState::disarmed);
  CHECK(b.s.counters().cycles == 0);
}

TEST_CASE("stop signals: SIGINT, SIGTERM, SIGHUP and SIGQUIT each set the stop flag") {
  REQUIRE(install_stop_signals() == 0);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    stop_flag().store(false);
    CHECK(std::raise(sig) == 0);  // before SIGHUP/SIGQUIT were handled: the process ended here
    CHECK(stop_flag().load());
    CHECK(stop_signal() == sig);
  }
  stop_flag().store(false);
}
