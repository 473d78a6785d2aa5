// The ODrive adapter against the simulated axis on the loopback bus: arm sequence, heartbeat
// monitoring and latching, the drive-side watchdog, explicit re-arm, safe stop.
#include <doctest/doctest.h>

#include <cmath>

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
