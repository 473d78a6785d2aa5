// The ODrive adapter against the simulated axis on the loopback bus: arm sequence, heartbeat
// monitoring and latching, the drive-side watchdog, explicit re-arm, safe stop.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rig.hpp"

using namespace roam::port;
using rig::Rig;

namespace {
// Runs drive x (and the sim) at 2 ms ticks for `ms`, commanding `vel` while armed.
void run(Rig& r, int ms, double vel, bool command = true) {
  for (int t = 0; t < ms; t += 2) {
    r.tick_sim(2000);
    r.host_poll();
    if (command && (r.x.feedback(r.now()).state == DriveState::armed ||
                    r.x.feedback(r.now()).state == DriveState::arming)) {
      r.x.command(vel, r.now());
    }
  }
}
}  // namespace

TEST_CASE("arm sequence: the frames in order, armed only when the heartbeat confirms") {
  Rig r;
  r.tick_sim(1000);
  r.host_poll();
  const std::size_t from = r.log.size();
  REQUIRE(r.x.arm(r.now()));
  r.sniff();
  const std::vector<std::uint8_t> cmds = r.host_commands(0, from);
  REQUIRE(cmds.size() == 4);
  CHECK(cmds[0] == odrive::kClearErrors);
  CHECK(cmds[1] == odrive::kSetControllerMode);
  CHECK(cmds[2] == odrive::kSetInputVel);
  CHECK(cmds[3] == odrive::kSetAxisState);
  const auto mode = r.frames(odrive::make_id(0, odrive::kSetControllerMode), from);
  REQUIRE(mode.size() == 1);
  std::int32_t cm = 0, im = 0;
  REQUIRE(odrive::decode_set_controller_mode(mode[0], &cm, &im) == odrive::Decode::ok);
  CHECK(cm == odrive::kControlVelocity);
  CHECK(im == odrive::kInputPassthrough);
  std::uint32_t s = 0;
  REQUIRE(odrive::decode_set_axis_state(r.frames(odrive::make_id(0, odrive::kSetAxisState), from)[0], &s) ==
          odrive::Decode::ok);
  CHECK(s == odrive::kStateClosedLoop);
  CHECK(r.x.feedback(r.now()).state == DriveState::arming);
  // The sim is in closed loop at once, but the adapter waits for its heartbeat.
  r.tick_sim(500);
  CHECK(r.sim.axis(0).state() == odrive::kStateClosedLoop);
  bool armed_before_heartbeat = false;
  const std::uint64_t hb0 = r.x.counters().heartbeats;
  for (int i = 0; i < 100 && r.x.feedback(r.now()).state != DriveState::armed; ++i) {
    r.tick_sim(2000);
    r.host_poll();
    if (r.x.feedback(r.now()).state == DriveState::armed && r.x.counters().heartbeats == hb0) {
      armed_before_heartbeat = true;
    }
    r.x.command(0.0, r.now());
  }
  CHECK_FALSE(armed_before_heartbeat);
  CHECK(r.x.feedback(r.now()).state == DriveState::armed);
  CHECK(r.x.feedback(r.now()).faults == 0);
}

TEST_CASE("arming clears an old drive error; a drive that never confirms times out") {
  Rig r;
  r.sim.axis(0).inject_error(0x40);
  run(r, 150, 0.0, false);  // a heartbeat with the error has been seen
  CHECK(r.x.feedback(r.now()).drive_error == 0x40);
  REQUIRE(r.x.arm(r.now()));
  run(r, 250, 0.0);
  CHECK(r.x.feedback(r.now()).state == DriveState::armed);
  CHECK(r.sim.axis(0).axis_error() == 0);

  Rig silent;
  silent.sim.axis(0).set_silent(true);
  silent.tick_sim(1000);
  REQUIRE(silent.x.arm(silent.now()));
  run(silent, 240, 0.0);  // no heartbeat at all: the heartbeat timeout (250 ms) ends arming
  CHECK(silent.x.feedback(silent.now()).state == DriveState::arming);
  run(silent, 20, 0.0);
  CHECK(silent.x.feedback(silent.now()).state == DriveState::fault);
  CHECK(silent.x.feedback(silent.now()).faults == kDriveFaultHeartbeatLost);
  // Heartbeats but never closed loop (the sim refuses while an error stands): arm timeout.
  Rig stuck;
  stuck.tick_sim(1000);
  REQUIRE(stuck.x.arm(stuck.now()));
  stuck.tick_sim(1000);
  stuck.sim.axis(0).inject_error(0x40);  // after Clear_Errors: closed loop is lost again
  run(stuck, 490, 0.0);
  CHECK(stuck.x.feedback(stuck.now()).state == DriveState::arming);
  run(stuck, 20, 0.0);
  CHECK(stuck.x.feedback(stuck.now()).faults == kDriveFaultArmTimeout);
}

TEST_CASE("the velocity follows the commands; encoder estimates give position and age") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  run(r, 200, 0.0);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  const double p0 = r.x.feedback(r.now()).pos_turns;
  run(r, 1000, 2.0);
  const DriveFeedback fb = r.x.feedback(r.now());
  CHECK(fb.vel_turns_per_s == doctest::Approx(2.0).epsilon(0.01));
  CHECK(fb.pos_turns - p0 == doctest::Approx(2.0).epsilon(0.05));  // lag + accel limit
  CHECK(fb.position_age_us <= 10'000);
  CHECK(fb.heartbeat_age_us <= 100'000);
}

TEST_CASE("heartbeat loss latches within the timeout; safe stop; no commands until re-armed") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  run(r, 300, 1.0);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  // Align to just after a heartbeat, then stop them.
  const std::uint64_t hb = r.x.counters().heartbeats;
  while (r.x.counters().heartbeats == hb) run(r, 2, 1.0);
  const std::int64_t last_hb = r.now();
  r.sim.axis(0).set_heartbeats(false);
  const std::size_t from = r.log.size();
  std::int64_t latched_at = 0;
  for (int i = 0; i < 500 && !latched_at; ++i) {
    run(r, 2, 1.0);
    if (r.x.feedback(r.now()).state == DriveState::fault) latched_at = r.now();
  }
  REQUIRE(latched_at != 0);
  CHECK(latched_at - last_hb > 250'000 - 2'000);
  CHECK(latched_at - last_hb <= 250'000 + 4'000);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultHeartbeatLost);
  CHECK(r.x.counters().heartbeat_misses == 1);
  // Safe stop: the last two commands are Set_Input_Vel(0) then Set_Axis_State(IDLE).
  const std::vector<std::uint8_t> cmds = r.host_commands(0, from);
  REQUIRE(cmds.size() >= 2);
  CHECK(cmds[cmds.size() - 2] == odrive::kSetInputVel);
  CHECK(cmds.back() == odrive::kSetAxisState);
  const auto vels = r.frames(odrive::make_id(0, odrive::kSetInputVel), from);
  CHECK(rig::input_vel_of(vels.back()) == 0.f);
  r.tick_sim(1000);
  CHECK(r.sim.axis(0).state() == odrive::kStateIdle);
  // Heartbeats come back: still latched, and command() sends nothing.
  r.sim.axis(0).set_heartbeats(true);
  const std::size_t later = r.log.size();
  run(r, 500, 1.0);
  CHECK(r.x.feedback(r.now()).state == DriveState::fault);
  CHECK_FALSE(r.x.command(1.0, r.now()));
  r.sniff();
  CHECK(r.host_commands(0, later).empty());
  // Explicit re-arm.
  REQUIRE(r.x.arm(r.now()));
  run(r, 250, 0.5);
  CHECK(r.x.feedback(r.now()).state == DriveState::armed);
  CHECK(r.x.feedback(r.now()).faults == 0);
}

TEST_CASE("drive-side watchdog: no fresh setpoints → WATCHDOG_TIMER_EXPIRED and IDLE, seen as a fault") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  run(r, 300, 1.0);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  run(r, 90, 1.0, false);  // the host stops commanding (hung)
  CHECK(r.sim.axis(0).state() == odrive::kStateClosedLoop);
  run(r, 20, 1.0, false);
  CHECK(r.sim.axis(0).state() == odrive::kStateIdle);
  CHECK(r.sim.axis(0).axis_error() == odrive::kAxisErrorWatchdogTimerExpired);
  CHECK(r.sim.axis(0).counters().watchdog_expiries == 1);
  run(r, 120, 1.0, false);  // the next heartbeat reports it
  CHECK(r.x.feedback(r.now()).state == DriveState::fault);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultDriveError);
  CHECK(r.x.feedback(r.now()).drive_error == odrive::kAxisErrorWatchdogTimerExpired);
}

TEST_CASE("a drive that drops out of closed loop by itself, or reports an error, is a fault") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  run(r, 300, 1.0);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  r.sim.axis(0).inject_error(0x200);
  run(r, 120, 1.0);
  CHECK(r.x.feedback(r.now()).state == DriveState::fault);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultDriveError);

  Rig s;
  REQUIRE(s.x.arm(s.now()));
  run(s, 300, 1.0);
  CanFrame idle;
  odrive::encode_set_axis_state(0, odrive::kStateIdle, &idle);
  s.bus.inject(idle, 0);  // someone else idles the axis
  run(s, 120, 1.0);
  CHECK(s.x.feedback(s.now()).faults == kDriveFaultUnexpectedState);
}

TEST_CASE("malformed frames for the node are counted and change nothing") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  run(r, 300, 0.5);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  const double pos = r.x.feedback(r.now()).pos_turns;
  CanFrame bad;
  bad.id = odrive::make_id(0, odrive::kHeartbeat);
  bad.len = 5;  // short heartbeat
  r.x.on_frame(bad, r.now());
  bad.id = odrive::make_id(0, odrive::kEncoderEstimates);
  bad.len = 8;
  bad.data[3] = 0x7F; bad.data[2] = 0xC0;  // NaN position
  r.x.on_frame(bad, r.now());
  bad.flags = kFlagRemote;
  bad.len = 0;
  r.x.on_frame(bad, r.now());
  bad.flags = kFlagFd;
  bad.len = 64;
  r.x.on_frame(bad, r.now());
  CHECK(r.x.counters().malformed_frames == 4);
  CHECK(r.x.feedback(r.now()).state == DriveState::armed);
  CHECK(r.x.feedback(r.now()).pos_turns == pos);
  bad.flags = kFlagExtended;
  bad.len = 8;
  CHECK_FALSE(r.x.on_frame(bad, r.now()));  // not a CAN Simple frame at all
  CHECK_FALSE(r.x.command(std::nan(""), r.now()));
  CHECK_FALSE(r.x.command(1e39, r.now()));
}

TEST_CASE("disarm: zero, then idle") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  run(r, 400, 1.5);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  r.sniff();
  const std::size_t from = r.log.size();
  r.x.disarm(r.now());
  r.sniff();
  const std::vector<std::uint8_t> cmds = r.host_commands(0, from);
  REQUIRE(cmds.size() == 2);
  CHECK(cmds[0] == odrive::kSetInputVel);
  CHECK(cmds[1] == odrive::kSetAxisState);
  CHECK(rig::input_vel_of(r.frames(odrive::make_id(0, odrive::kSetInputVel), from)[0]) == 0.f);
  r.tick_sim(1000);
  CHECK(r.sim.axis(0).state() == odrive::kStateIdle);
  CHECK(r.x.feedback(r.now()).state == DriveState::disarmed);
  CHECK_FALSE(r.x.command(1.0, r.now()));
}

// drive.hpp's contract, as the CiA 402 adapter keeps it too (test_cia402_drive.cpp).
TEST_CASE("contract: while arming every command goes out as zero; disarmed or faulted nothing") {
  Rig r;
  r.tick_sim(1000);
  r.host_poll();
  CHECK_FALSE(r.x.command(1.5, r.now()));  // disarmed
  r.sniff();
  std::size_t from = r.log.size();
  REQUIRE(r.x.arm(r.now()));
  REQUIRE(r.x.feedback(r.now()).state == DriveState::arming);
  r.sniff();
  from = r.log.size();
  CHECK(r.x.command(1.5, r.now()));
  r.sniff();
  const auto v = r.frames(odrive::make_id(0, odrive::kSetInputVel), from);
  REQUIRE(v.size() == 1);
  CHECK(rig::input_vel_of(v[0]) == 0.f);
  CHECK(r.x.counters().commands_sent == 1);
  r.x.latch_fault(kDriveFaultBusOff, r.now());
  r.sniff();
  from = r.log.size();
  CHECK_FALSE(r.x.command(1.5, r.now()));  // faulted
  r.sniff();
  CHECK(r.host_commands(0, from).empty());
}

TEST_CASE("contract: a non-finite or unrepresentable command latches non-finite and sends the safe stop") {
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e39}) {
    for (bool armed : {true, false}) {
      CAPTURE(bad);
      CAPTURE(armed);
      Rig r;
      REQUIRE(r.x.arm(r.now()));
      if (armed) run(r, 400, 1.0);
      REQUIRE(r.x.feedback(r.now()).state == (armed ? DriveState::armed : DriveState::arming));
      r.sniff();
      const std::size_t from = r.log.size();
      const std::uint64_t sent = r.x.counters().commands_sent;
      CHECK_FALSE(r.x.command(bad, r.now()));
      r.sniff();
      CHECK(r.x.feedback(r.now()).state == DriveState::fault);
      CHECK(r.x.feedback(r.now()).faults == kDriveFaultNonFinite);
      CHECK(r.x.counters().faults_latched == 1);
      CHECK(r.x.counters().commands_sent == sent);
      // Only the safe stop: zero, then IDLE.
      const std::vector<std::uint8_t> cmds = r.host_commands(0, from);
      REQUIRE(cmds.size() == 2);
      CHECK(cmds[0] == odrive::kSetInputVel);
      CHECK(cmds[1] == odrive::kSetAxisState);
      CHECK(rig::input_vel_of(r.frames(odrive::make_id(0, odrive::kSetInputVel), from)[0]) == 0.f);
      std::uint32_t s = 0;
      REQUIRE(odrive::decode_set_axis_state(r.frames(odrive::make_id(0, odrive::kSetAxisState), from)[0], &s) ==
              odrive::Decode::ok);
      CHECK(s == odrive::kStateIdle);
      // Latched: re-armed only explicitly.
      CHECK_FALSE(r.x.command(1.0, r.now()));
      REQUIRE(r.x.arm(r.now()));
      CHECK(r.x.feedback(r.now()).faults == 0);
    }
  }
}

// ---- the drive-side watchdog proof (docs/can.md S1; issue 14 item 1) ------------------------
namespace {
// One adapter with the proof (or without: `c`) next to the rig's (unused) x and y.
struct ProofBench : Rig {
  OdriveDrive p;
  explicit ProofBench(const OdriveDriveConfig& c, std::int64_t sim_watchdog_us) : p(bus.endpoint(0), c) {
    OdriveSimConfig sc = rig::sim_config(0, 0.0);
    sc.watchdog_timeout_us = sim_watchdog_us;  // 0: off, as a real ODrive ships
    sim.axis(0).configure(sc);
    tick_sim(1000);
    drain_p();
  }
  void drain_p() {
    CanFrame f;
    while (bus.endpoint(0).receive(&f, 0) == RxStatus::frame) p.on_frame(f, now());
  }
  /// 2 ms: the sim, the adapter's frames and poll, then command(vel) while arming or armed
  /// (the streamer's cycle). Returns what command() returned.
  bool cycle(double vel) {
    tick_sim(2000);
    drain_p();
    p.poll(now());
    const DriveState s = p.feedback(now()).state;
    const bool sent = (s == DriveState::armed || s == DriveState::arming) && p.command(vel, now());
    sniff();
    return sent;
  }
  /// Every Set_Input_Vel to node 0 from log index `from` on, decoded (a frame that does not
  /// decode is a NaN, so that no check passes on it).
  std::vector<float> setpoints(std::size_t from) const {
    std::vector<float> out;
    for (const CanFrame& f : frames(odrive::make_id(0, odrive::kSetInputVel), from)) {
      float v = 0.f, t = 0.f;
      out.push_back(odrive::decode_set_input_vel(f, &v, &t) == odrive::Decode::ok && t == 0.f ? v : std::nanf(""));
    }
    return out;
  }
};

OdriveDriveConfig proving(float vel_limit = 0.f, float current_limit = 0.f) {
  OdriveDriveConfig c = rig::proving_drive_config(0);
  c.vel_limit_turns_per_s = vel_limit;
  c.current_limit_a = current_limit;
  return c;
}
}  // namespace

TEST_CASE("watchdog proof: an ODrive without its watchdog refuses the arm; no setpoint while probing, never non-zero") {
  ProofBench b(proving(), 0);  // the drive's watchdog off
  const std::size_t from = b.log.size();
  REQUIRE(b.p.arm(b.now()));
  const std::int64_t t_arm = b.now();
  CHECK(b.p.watchdog_proof() == WatchdogProof::running);
  b.sniff();
  const std::size_t after_arm = b.log.size();
  bool any_sent = false;
  for (int i = 0; i < 500 && b.p.feedback(b.now()).state == DriveState::arming; ++i) {
    any_sent = b.cycle(1.0) || any_sent;  // the streamer asks for motion: nothing goes out
  }
  CHECK_FALSE(any_sent);
  CHECK(b.p.counters().commands_sent == 0);
  const DriveFeedback fb = b.p.feedback(b.now());
  CHECK(fb.state == DriveState::fault);
  CHECK(fb.faults == kDriveFaultWatchdogUnproven);
  CHECK(b.p.watchdog_proof() == WatchdogProof::no_trip);
  // Refused after the watchdog time (100 ms) + the margin (the heartbeat timeout, 250 ms).
  CHECK(b.p.watchdog_proof_us() > 350'000);
  CHECK(b.p.watchdog_proof_us() <= 350'000 + 2'000);
  CHECK(b.now() - t_arm <= 350'000 + 2'000);
  // On the wire, decoded: the arm sequence's zero, then nothing to the axis until the safe
  // stop (zero, then IDLE); every setpoint zero.
  const std::vector<std::uint8_t> cmds = b.host_commands(0, after_arm);
  REQUIRE(cmds.size() == 2);
  CHECK(cmds[0] == odrive::kSetInputVel);
  CHECK(cmds[1] == odrive::kSetAxisState);
  for (float v : b.setpoints(from)) CHECK(v == 0.f);
  CHECK(b.setpoints(from).size() == 2);
  std::uint32_t s = 0;
  REQUIRE(odrive::decode_set_axis_state(b.frames(odrive::make_id(0, odrive::kSetAxisState), after_arm)[0], &s) ==
          odrive::Decode::ok);
  CHECK(s == odrive::kStateIdle);
  b.tick_sim(1000);
  CHECK(b.sim.axis(0).state() == odrive::kStateIdle);
  CHECK(b.sim.axis(0).vel_turns_per_s() == 0.0);
  char names[64];
  CHECK(std::string(drive_fault_names(fb.faults, names, int(sizeof names))) == "watchdog-unproven");
  // Latched: commands send nothing; a re-arm proves again (and is refused again).
  CHECK_FALSE(b.p.command(1.0, b.now()));
  REQUIRE(b.p.arm(b.now()));
  CHECK(b.p.watchdog_proof() == WatchdogProof::running);
  for (int i = 0; i < 500 && b.p.feedback(b.now()).state == DriveState::arming; ++i) CHECK_FALSE(b.cycle(1.0));
  CHECK(b.p.feedback(b.now()).faults == kDriveFaultWatchdogUnproven);
  for (float v : b.setpoints(from)) CHECK(v == 0.f);
}

TEST_CASE("watchdog proof: with the watchdog on, the trip is seen, Clear_Errors re-arms, streaming follows") {
  ProofBench b(proving(), 100'000);
  const std::size_t from = b.log.size();
  REQUIRE(b.p.arm(b.now()));
  const std::int64_t t_arm = b.now();
  b.sniff();
  const std::size_t after_arm = b.log.size();
  REQUIRE(b.host_commands(0, from).size() == 4);  // Clear_Errors, mode, zero, closed loop
  std::int64_t armed_at = 0;
  std::size_t armed_log = 0;  // the log before the cycle that armed (and sent the first 1.0)
  for (int i = 0; i < 500 && !armed_at; ++i) {
    const std::size_t before = b.log.size();
    const bool sent = b.cycle(1.0);
    if (b.p.watchdog_proof() == WatchdogProof::running) CHECK_FALSE(sent);
    if (b.p.feedback(b.now()).state == DriveState::armed) {
      armed_at = b.now();
      armed_log = before;
    }
  }
  REQUIRE(armed_at != 0);
  CHECK(b.p.watchdog_proof() == WatchdogProof::proven);
  CHECK(b.sim.axis(0).counters().watchdog_expiries == 1);
  // The proof: at least the watchdog time, at most that + a heartbeat period (+ a tick).
  CHECK(b.p.watchdog_proof_us() > 100'000);
  CHECK(b.p.watchdog_proof_us() <= 200'000 + 2'000);
  CHECK(armed_at - t_arm <= b.p.watchdog_proof_us() + 100'000 + 2'000);  // + a heartbeat
  // The wire after arm(): nothing to the axis until its heartbeat reported the trip; then the
  // arm sequence again, Clear_Errors first; then zeros until armed.
  const std::int64_t trip = [&] {
    for (std::size_t i = after_arm; i < b.log.size(); ++i) {
      odrive::Heartbeat hb;
      if (b.log[i].id == odrive::make_id(0, odrive::kHeartbeat) && odrive::decode_heartbeat(b.log[i], &hb) == odrive::Decode::ok &&
          hb.axis_error == odrive::kAxisErrorWatchdogTimerExpired && hb.axis_state == odrive::kStateIdle) {
        return std::int64_t(i);
      }
    }
    return std::int64_t(-1);
  }();
  REQUIRE(trip > 0);
  CHECK(b.host_commands(0, after_arm).size() > 4);
  CHECK(b.host_commands(0, after_arm).size() == b.host_commands(0, std::size_t(trip)).size());  // none before
  const std::vector<std::uint8_t> rearm = b.host_commands(0, std::size_t(trip));
  REQUIRE(rearm.size() >= 4);
  CHECK(rearm[0] == odrive::kClearErrors);
  CHECK(rearm[1] == odrive::kSetControllerMode);
  CHECK(rearm[2] == odrive::kSetInputVel);
  CHECK(rearm[3] == odrive::kSetAxisState);
  const std::vector<float> before_armed = b.setpoints(from);
  const std::size_t n_before = before_armed.size() - b.setpoints(armed_log).size();
  CHECK(n_before >= 2);
  for (std::size_t i = 0; i < n_before; ++i) CHECK(before_armed[i] == 0.f);  // zeros only until armed
  // Streaming: the commands go out and the axis follows.
  for (int i = 0; i < 500; ++i) CHECK(b.cycle(1.0));
  CHECK(b.p.feedback(b.now()).state == DriveState::armed);
  CHECK(b.p.feedback(b.now()).faults == 0);
  CHECK(b.sim.axis(0).vel_turns_per_s() == doctest::Approx(1.0).epsilon(0.01));
}

TEST_CASE("watchdog proof: an old WATCHDOG_TIMER_EXPIRED heartbeat proves nothing; nor does a trip before closed loop") {
  // A heartbeat sent before the drive saw Clear_Errors (an expiry of a previous run) arrives
  // after arm(): it must not count; the drive's watchdog is off now.
  ProofBench b(proving(), 0);
  REQUIRE(b.p.arm(b.now()));
  odrive::Heartbeat old;
  old.axis_error = odrive::kAxisErrorWatchdogTimerExpired;
  old.axis_state = odrive::kStateIdle;
  CanFrame f;
  REQUIRE(odrive::encode_heartbeat(0, old, &f));
  f.timestamp_us = b.now();
  b.bus.inject(f, 1);
  for (int i = 0; i < 500 && b.p.feedback(b.now()).state == DriveState::arming; ++i) CHECK_FALSE(b.cycle(1.0));
  CHECK(b.p.feedback(b.now()).faults == kDriveFaultWatchdogUnproven);
  CHECK(b.p.watchdog_proof() == WatchdogProof::no_trip);

  // A watchdog shorter than the heartbeat period: the trip comes before any heartbeat said
  // closed loop; it cannot be told from an old one: refused, as trip_unconfirmed.
  OdriveDriveConfig c = proving();
  c.watchdog_timeout_us = 50'000;
  ProofBench s(c, 50'000);
  const std::uint64_t hb = s.sim.axis(0).counters().heartbeats_sent;
  while (s.sim.axis(0).counters().heartbeats_sent == hb) s.cycle(0.0);  // just after a heartbeat
  REQUIRE(s.p.arm(s.now()));
  for (int i = 0; i < 500 && s.p.feedback(s.now()).state == DriveState::arming; ++i) CHECK_FALSE(s.cycle(1.0));
  CHECK(s.sim.axis(0).counters().watchdog_expiries == 1);
  CHECK(s.p.feedback(s.now()).faults == kDriveFaultWatchdogUnproven);
  CHECK(s.p.watchdog_proof() == WatchdogProof::trip_unconfirmed);
}

TEST_CASE("watchdog proof off (--no-drive-watchdog-check): armed at once, the watchdog assumed") {
  OdriveDriveConfig c = proving();
  c.prove_watchdog = false;
  ProofBench b(c, 0);
  REQUIRE(b.p.arm(b.now()));
  CHECK(b.p.watchdog_proof() == WatchdogProof::off);
  CHECK(b.cycle(1.0));  // zeros go out at once
  for (int i = 0; i < 100 && b.p.feedback(b.now()).state != DriveState::armed; ++i) b.cycle(1.0);
  CHECK(b.p.feedback(b.now()).state == DriveState::armed);
  CHECK(b.p.watchdog_proof_us() == 0);
  CHECK(b.sim.axis(0).counters().watchdog_expiries == 0);
}

TEST_CASE("Set_Limits with the configured velocity limit in every arm sequence") {
  for (bool prove : {true, false}) {
    CAPTURE(prove);
    OdriveDriveConfig c = proving(1.25f, 4.5f);
    c.prove_watchdog = prove;
    ProofBench b(c, 100'000);
    std::size_t from = b.log.size();
    for (int arm = 0; arm < 3; ++arm) {
      REQUIRE(b.p.arm(b.now()));
      for (int i = 0; i < 500 && b.p.feedback(b.now()).state == DriveState::arming; ++i) b.cycle(0.5);
      REQUIRE(b.p.feedback(b.now()).state == DriveState::armed);
      const auto limits = b.frames(odrive::make_id(0, odrive::kSetLimits), from);
      REQUIRE(limits.size() == (prove ? 2u : 1u));  // the proof's closed loop is limited too
      for (const CanFrame& l : limits) {
        float v = 0.f, a = 0.f;
        REQUIRE(odrive::decode_set_limits(l, &v, &a) == odrive::Decode::ok);
        CHECK(v == 1.25f);
        CHECK(a == 4.5f);
      }
      CHECK(b.sim.axis(0).vel_limit() == doctest::Approx(1.25));
      b.p.disarm(b.now());
      b.sniff();
      from = b.log.size();
    }
  }
}
