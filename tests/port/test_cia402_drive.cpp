// The CiA 402 adapter against the simulated CiA 402 drive on the loopback bus with a manual
// clock: the configuration sequence, arming to Operation enabled, streaming to a target with
// the Streamer, heartbeat loss and boot-up latched, SDO aborts named, the drive-side
// watchdogs (consumer heartbeat of the master, RPDO event timer → quick stop), safe stop.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rig.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/clock.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/streamer.hpp"

using namespace roam::port;

namespace {

using Rig = rig::Cia402Rig;
constexpr double kUnitsPerTurn = rig::kCia402UnitsPerTurn;

std::int32_t target_of(const CanFrame& f) {
  canopen::Rpdo2 p;
  REQUIRE(canopen::decode_rpdo2(f, &p) == canopen::Decode::ok);
  return p.target_velocity;
}

bool is_nmt(const CanFrame& f, std::uint8_t cs, std::uint8_t node) {
  return f.id == 0 && f.len == 2 && f.data[0] == cs && f.data[1] == node;
}

}  // namespace

TEST_CASE("arm: NMT pre-op, the start-up writes one by one, NMT start, 0x06 0x07 0x0F, confirmed by TPDO1") {
  Rig r;
  CHECK(r.x.configured());
  CHECK(r.x.boot_ups() == 1);  // the boot-up before arm() is no fault
  const std::size_t from = r.log.size();
  REQUIRE(r.x.arm(r.now()));
  r.sniff();
  REQUIRE(r.log.size() >= from + 2);
  CHECK(is_nmt(r.log[from], canopen::kNmtPreOperational, 2));
  r.run(10, 0.0);
  CHECK(r.x.feedback(r.now()).state == DriveState::arming);
  CHECK(r.x.phase() == Cia402Drive::Phase::configuring);
  for (int t = 0; t < 1000 && r.x.feedback(r.now()).state == DriveState::arming; t += 2) r.run(2, 0.0);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  CHECK(r.x.feedback(r.now()).faults == 0);
  // Every write went out as listed, each after the ack of the previous one.
  const auto reqs = r.frames(canopen::kCobSdoRx + 2, from);
  const SdoWriteList<Cia402Drive::kMaxWrites>& w = r.x.startup_writes();
  REQUIRE(int(reqs.size()) == w.size());
  CHECK(w.size() == kCia402StartupWrites);
  for (int i = 0; i < w.size(); ++i) {
    canopen::Sdo s;
    REQUIRE(canopen::decode_sdo_request(reqs[std::size_t(i)], &s) == canopen::Decode::ok);
    CHECK(s.index == w[i].index);
    CHECK(s.sub == w[i].sub);
    CHECK(s.value == w[i].value);
  }
  CHECK(r.frames(canopen::kCobSdoTx + 2, from).size() == reqs.size());
  CHECK(r.sim[0].counters().sdo_aborts == 0);
  // NMT start only after the last ack; then the state machine walk.
  std::int64_t last_ack = -1;
  for (std::size_t i = from; i < r.log.size(); ++i) {
    if (r.log[i].id == canopen::kCobSdoTx + 2) last_ack = std::int64_t(i);
  }
  std::int64_t start_at = -1;
  for (std::size_t i = from; i < r.log.size() && start_at < 0; ++i) {
    if (is_nmt(r.log[i], canopen::kNmtStart, 2)) start_at = std::int64_t(i);
  }
  REQUIRE(start_at > last_ack);
  const auto cws = r.controlwords(2, from);
  REQUIRE(cws.size() == 3);
  CHECK(cws[0] == 0x0006);
  CHECK(cws[1] == 0x0007);
  CHECK(cws[2] == 0x000F);
  const auto rp1 = r.frames(canopen::kCobRpdo1 + 2, from);
  CHECK(rp1[0].data[2] == 3);  // mode PV in every RPDO1
  // The drive holds the configuration of the note.
  CHECK(r.sim[0].object(0x1016, 1) == 0x0001012Cu);
  CHECK(r.sim[0].object(0x1017, 0) == 100);
  CHECK(r.sim[0].object(0x6060, 0) == 3);
  CHECK(r.sim[0].object(0x6007, 0) == 3);
  CHECK(r.sim[0].object(0x1401, 5) == 100);
  CHECK(r.sim[0].object(0x1401, 1) == 0x302);
  CHECK(r.sim[0].state() == cia402::State::operation_enabled);
  CHECK(r.sim[0].nmt_state() == canopen::kNmtOperational);
  // The master produces SYNC and its heartbeat (S5) from poll().
  CHECK(r.master.counters().syncs > 10);
  CHECK(r.master.counters().heartbeats >= 1);
  CHECK(!r.frames(0x701, from).empty());
  // The drive's TPDO1 carries the worked statusword once the (zero) target is reached.
  const auto st = r.frames(canopen::kCobTpdo1 + 2, from);
  REQUIRE(!st.empty());
  r.run(20, 0.0);
  const auto st2 = r.frames(canopen::kCobTpdo1 + 2);
  CanFrame last = st2.back();
  CHECK(last.len == 3);
  CHECK(last.data[0] == 0x37);
  CHECK(last.data[1] == 0x06);
  CHECK(last.data[2] == 0x03);
  CHECK(r.x.feedback(r.now()).drive_state == 0x0637);
}

TEST_CASE("velocity in turns/s → RPDO2 drive units; TPDO2 → position and velocity in turns") {
  Rig r;
  REQUIRE(r.arm_x());
  const double p0 = r.x.feedback(r.now()).pos_turns;
  const std::size_t from = r.log.size();
  r.run(1000, 1.5);
  const auto t = r.frames(canopen::kCobRpdo2 + 2, from);
  REQUIRE(!t.empty());
  CHECK(target_of(t.back()) == 6144);  // 1.5 turn/s × 4096 units per turn/s
  const DriveFeedback fb = r.x.feedback(r.now());
  CHECK(fb.vel_turns_per_s == doctest::Approx(1.5).epsilon(0.01));
  CHECK(fb.pos_turns - p0 == doctest::Approx(1.5).epsilon(0.05));
  CHECK(fb.position_age_us <= 4'000);
  CHECK(fb.heartbeat_age_us <= 100'000);
  CHECK(r.x.counters().feedback_frames > 400);
}

TEST_CASE("streamer with two CiA 402 drives reaches the attractor; stop is zero, disable, shutdown") {
  Rig r(1.5, -1.0);  // task units = 2 × turns
  struct Field {
    bool operator()(const double* x, double* v) const {
      for (int k = 0; k < 2; ++k) v[k] = -x[k];
      return true;
    }
  } field;
  StreamerConfig<2> c;
  c.period_us = 2000;
  c.turns_per_unit[0] = c.turns_per_unit[1] = 0.5;
  c.max_vel_turns_per_s = 2.0;
  c.max_accel_turns_per_s2 = 20.0;
  c.goal_tolerance_units = 0.05;
  VelocityDrive* drives[2] = {&r.x, &r.y};
  Streamer<2, Field> s(r.bus.endpoint(0), drives, field, c);
  REQUIRE(s.configured());
  REQUIRE(s.start(r.now()));
  for (int i = 0; i < 10000 && s.phase() != StreamPhase::stopped && s.phase() != StreamPhase::faulted; ++i) {
    r.tick_sim(2000);
    s.step(r.now());
    r.sniff();
  }
  REQUIRE(s.phase() == StreamPhase::stopped);
  CHECK(s.reason() == StopReason::goal_reached);
  CHECK(s.faults() == 0);
  CHECK(s.counters().unknown_frames == 0);
  CHECK(s.counters().stale_feedback == 0);
  double x[2];
  s.position(r.now(), x);
  CHECK(std::hypot(x[0], x[1]) <= 0.06);
  CHECK(std::fabs(r.sim[0].pos_turns()) <= 0.05);
  for (std::uint8_t node : {std::uint8_t(2), std::uint8_t(3)}) {
    // Every target within ±2 turn/s (8192 units).
    for (const CanFrame& f : r.frames(canopen::kCobRpdo2 + node)) CHECK(std::abs(target_of(f)) <= 8192);
    const auto cws = r.controlwords(node);
    REQUIRE(cws.size() >= 5);
    CHECK(cws[cws.size() - 2] == cia402::kCwDisableOperation);
    CHECK(cws.back() == cia402::kCwShutdown);
    CHECK(target_of(r.frames(canopen::kCobRpdo2 + node).back()) == 0);
    CHECK(is_nmt(r.log.back(), canopen::kNmtPreOperational, 3));
  }
  r.tick_sim(1000);
  CHECK(r.sim[0].state() == cia402::State::ready_to_switch_on);
  CHECK(r.sim[1].state() == cia402::State::ready_to_switch_on);
  CHECK(r.sim[0].nmt_state() == canopen::kNmtPreOp);
  CHECK(r.x.feedback(r.now()).state == DriveState::disarmed);
}

TEST_CASE("heartbeat loss latches; safe stop is zero, quick stop, pre-op; re-arm is explicit") {
  Rig r;
  REQUIRE(r.arm_x());
  r.run(300, 1.0);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::armed);
  const std::uint64_t hb = r.x.counters().heartbeats;
  while (r.x.counters().heartbeats == hb) r.run(2, 1.0);
  const std::int64_t last_hb = r.now();
  r.sim[0].set_heartbeats(false);
  const std::size_t from = r.log.size();
  std::int64_t latched_at = 0;
  for (int i = 0; i < 500 && !latched_at; ++i) {
    r.run(2, 1.0);
    if (r.x.feedback(r.now()).state == DriveState::fault) latched_at = r.now();
  }
  REQUIRE(latched_at != 0);
  CHECK(latched_at - last_hb > 250'000 - 2'000);
  CHECK(latched_at - last_hb <= 250'000 + 4'000);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultHeartbeatLost);
  CHECK(r.x.counters().heartbeat_misses == 1);
  CHECK(target_of(r.frames(canopen::kCobRpdo2 + 2, from).back()) == 0);
  CHECK(r.controlwords(2, from).back() == cia402::kCwQuickStop);
  CHECK(is_nmt(r.log.back(), canopen::kNmtPreOperational, 2));
  r.run(300, 1.0);
  CHECK(r.sim[0].state() == cia402::State::switch_on_disabled);  // quick stop ramp, then SOD
  CHECK(std::fabs(r.sim[0].vel_turns_per_s()) < 1e-9);
  // Heartbeats back: still latched, nothing commanded.
  r.sim[0].set_heartbeats(true);
  const std::size_t later = r.log.size();
  r.run(300, 1.0);
  CHECK(r.x.feedback(r.now()).state == DriveState::fault);
  CHECK_FALSE(r.x.command(1.0, r.now()));
  r.sniff();
  CHECK(r.frames(canopen::kCobRpdo2 + 2, later).empty());
  REQUIRE(r.arm_x());
  CHECK(r.x.feedback(r.now()).faults == 0);
}

TEST_CASE("a boot-up message mid-run is a fault (the drive lost its configuration)") {
  Rig r;
  REQUIRE(r.arm_x());
  r.run(100, 0.5);
  r.sim[0].reboot();
  r.run(4, 0.5);
  CHECK(r.x.feedback(r.now()).state == DriveState::fault);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultUnexpectedState);
  CHECK(r.x.boot_ups() == 2);
  CHECK(r.sim[0].nmt_state() == canopen::kNmtPreOp);
  // Re-arm configures it again.
  REQUIRE(r.arm_x());
  CHECK(r.sim[0].object(0x6007, 0) == 3);
}

TEST_CASE("an SDO abort during configuration names the object and the code; no NMT start") {
  Rig r;
  r.sim[0].inject_sdo_abort(0x6007, 0, canopen::kSdoAbortValueRange);
  const std::size_t from = r.log.size();
  REQUIRE(r.x.arm(r.now()));
  r.run(200, 0.0);
  const DriveFeedback fb = r.x.feedback(r.now());
  CHECK(fb.state == DriveState::fault);
  CHECK(fb.faults == kDriveFaultDriveError);
  CHECK(fb.drive_error == 0x06090030u);
  const SdoResult& res = r.x.config_result();
  CHECK(res.status == SdoStatus::aborted);
  CHECK(res.index == 0x6007);
  CHECK(res.sub == 0);
  CHECK(res.code == 0x06090030u);
  CHECK(res.step == kCia402StartupWrites - 1);
  CHECK(std::string(canopen::sdo_abort_name(res.code)) == "invalid value for parameter");
  for (std::size_t i = from; i < r.log.size(); ++i) CHECK_FALSE(is_nmt(r.log[i], canopen::kNmtStart, 2));
  CHECK(r.sim[0].nmt_state() == canopen::kNmtPreOp);

  // A drive that never answers: the first write times out, named.
  Rig s;
  s.sim[0].set_silent(true);
  REQUIRE(s.x.arm(s.now()));
  s.run(200, 0.0);
  CHECK(s.x.feedback(s.now()).faults == kDriveFaultDriveError);
  CHECK(s.x.config_result().status == SdoStatus::timed_out);
  CHECK(s.x.config_result().index == 0x1400);
  CHECK(s.x.config_result().sub == 1);
  CHECK(s.x.config_result().code == canopen::kSdoAbortTimeout);
}

TEST_CASE("master silent: the drive's consumer heartbeat fires EMCY 0x8130 and quick-stops") {
  Rig r;
  Cia402SimConfig slow = rig::cia402_sim_config(2, 0.0);
  slow.quick_stop_decel_units = std::uint32_t(2 * kUnitsPerTurn);  // 2 turn/s²: the ramp is visible
  r.sim[0].configure(slow);
  r.tick_sim(1000);
  r.drain_host();
  REQUIRE(r.arm_x());
  r.run(200, 1.0);
  REQUIRE(r.sim[0].vel_turns_per_s() == doctest::Approx(1.0).epsilon(0.01));
  const std::uint64_t hb = r.master.counters().heartbeats;
  while (r.master.counters().heartbeats == hb) r.run(2, 1.0);  // just after a master heartbeat
  // The host keeps sending setpoints but its master cycle (SYNC + heartbeat) is dead.
  r.run(290, 1.0, true, false);
  CHECK(r.sim[0].state() == cia402::State::operation_enabled);
  CHECK(r.sim[0].counters().consumer_timeouts == 0);
  r.run(20, 1.0, true, false);
  CHECK(r.sim[0].counters().consumer_timeouts == 1);
  CHECK(r.sim[0].last_emcy() == canopen::kEmcyHeartbeat);
  CHECK(r.sim[0].state() == cia402::State::quick_stop_active);
  CHECK(!r.frames(canopen::kCobEmcy + 2).empty());
  r.run(200, 1.0, true, false);
  CHECK(r.sim[0].state() == cia402::State::quick_stop_active);
  CHECK(r.sim[0].vel_turns_per_s() == doctest::Approx(1.0 - 2.0 * 0.22).epsilon(0.05));
  r.run(400, 1.0, true, false);
  CHECK(r.sim[0].state() == cia402::State::switch_on_disabled);
  CHECK(std::fabs(r.sim[0].vel_turns_per_s()) < 1e-9);
  // The adapter saw the EMCY: latched with the code.
  CHECK(r.x.feedback(r.now()).state == DriveState::fault);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultDriveError);
  CHECK(r.x.feedback(r.now()).drive_error == canopen::kEmcyHeartbeat);
}

TEST_CASE("host stops commanding: the RPDO event timer fires EMCY 0x8250 and quick-stops") {
  Rig r;
  REQUIRE(r.arm_x());
  r.run(200, 1.0);
  r.run(96, 1.0, false, true);  // cycle alive (SYNC, heartbeat), no fresh setpoints
  CHECK(r.sim[0].state() == cia402::State::operation_enabled);
  r.run(10, 1.0, false, true);
  CHECK(r.sim[0].counters().rpdo_timeouts == 1);
  CHECK(r.sim[0].last_emcy() == canopen::kEmcyRpdoTimeout);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultDriveError);
  CHECK(r.x.feedback(r.now()).drive_error == canopen::kEmcyRpdoTimeout);
}

TEST_CASE("a drive fault with EMCY latches with its code; re-arm resets it with the 0x80 edge") {
  Rig r;
  REQUIRE(r.arm_x());
  r.run(100, 1.0);
  r.sim[0].inject_fault(0x2310, r.bus.endpoint(1));
  r.run(4, 1.0);
  CHECK(r.x.feedback(r.now()).faults == kDriveFaultDriveError);
  CHECK(r.x.feedback(r.now()).drive_error == 0x2310);
  CHECK(r.x.emcy_count() == 1);
  const std::size_t from = r.log.size();
  REQUIRE(r.arm_x());
  const auto cws = r.controlwords(2, from);
  REQUIRE(cws.size() >= 4);
  CHECK(cws[0] == cia402::kCwFaultReset);
  CHECK(cws[cws.size() - 3] == 0x0006);
  CHECK(cws.back() == 0x000F);
}

TEST_CASE("NaN, Inf and out-of-range commands never reach the wire: zero and a latched fault") {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), 1e9}) {
    Rig r;
    REQUIRE(r.arm_x());
    r.run(50, 1.0);
    const std::size_t from = r.log.size();
    CHECK_FALSE(r.x.command(bad, r.now()));
    r.sniff();
    CHECK(r.x.feedback(r.now()).faults == kDriveFaultNonFinite);
    const auto t = r.frames(canopen::kCobRpdo2 + 2, from);
    REQUIRE(t.size() == 1);
    CHECK(target_of(t[0]) == 0);
    CHECK(r.controlwords(2, from).back() == cia402::kCwQuickStop);
  }
}

TEST_CASE("malformed frames for the node are counted; frames of other nodes are not claimed") {
  Rig r;
  REQUIRE(r.arm_x());
  r.run(20, 0.5);
  CanFrame bad;
  bad.id = canopen::kCobTpdo2 + 2;
  bad.len = 7;
  CHECK(r.x.on_frame(bad, r.now()));
  bad.id = canopen::kCobHeartbeat + 2;
  bad.len = 2;
  CHECK(r.x.on_frame(bad, r.now()));
  bad.id = canopen::kCobTpdo1 + 2;
  bad.len = 3;
  bad.flags = kFlagRemote;
  CHECK(r.x.on_frame(bad, r.now()));
  CHECK(r.x.counters().malformed_frames == 3);
  CHECK(r.x.feedback(r.now()).state == DriveState::armed);
  bad.flags = 0;
  bad.id = canopen::kCobTpdo1 + 4;
  CHECK_FALSE(r.x.on_frame(bad, r.now()));
  bad.id = canopen::kCobSync;
  bad.len = 0;
  CHECK_FALSE(r.x.on_frame(bad, r.now()));
}

TEST_CASE("master: one SYNC per cycle however many drives poll; heartbeat at its period") {
  LoopbackBus<2, 256> bus;
  CanopenMasterConfig mc;
  mc.heartbeat_period_us = 100'000;
  CanopenMaster m(bus.endpoint(0), mc);
  for (std::int64_t t = 0; t < 1'000'000; t += 2000) {
    m.service(t);
    m.service(t);  // a second drive in the same cycle
  }
  CHECK(m.counters().syncs == 500);
  CHECK(m.counters().heartbeats == 10);
  CanFrame f;
  REQUIRE(bus.endpoint(1).receive(&f, 0) == RxStatus::frame);
  CHECK(f.id == 0x080);
  CHECK(f.len == 0);
  REQUIRE(bus.endpoint(1).receive(&f, 0) == RxStatus::frame);
  CHECK(f.id == 0x701);
  CHECK(f.len == 1);
  CHECK(f.data[0] == canopen::kNmtOperational);
}

TEST_CASE("master: a fixed SYNC period is kept without bursts after a stall") {
  LoopbackBus<2, 512> bus;
  CanopenMasterConfig mc;
  mc.sync_period_us = 10'000;
  CanopenMaster m(bus.endpoint(0), mc);
  for (std::int64_t t = 0; t < 1'000'000; t += 2000) m.service(t);
  CHECK(m.counters().syncs == 100);
  m.service(1'500'000);  // half a second late: one SYNC, not fifty
  CHECK(m.counters().syncs == 101);
}

TEST_CASE("CSV mode (9): configured, armed, and the velocity follows") {
  Rig r;
  Cia402DriveConfig c = rig::cia402_drive_config(2);
  c.mode = cia402::kModeCyclicSyncVelocity;
  Cia402Drive csv(r.bus.endpoint(0), r.master, c);
  REQUIRE(csv.arm(r.now()));
  for (int t = 0; t < 1500 && csv.feedback(r.now()).state != DriveState::armed; t += 2) {
    r.tick_sim(2000);
    CanFrame f;
    while (r.bus.endpoint(0).receive(&f, 0) == RxStatus::frame) csv.on_frame(f, r.now());
    csv.poll(r.now());
    csv.command(0.0, r.now());
  }
  REQUIRE(csv.feedback(r.now()).state == DriveState::armed);
  CHECK(r.sim[0].mode() == 9);
  CHECK(r.sim[0].object(0x6060, 0) == 9);
  for (int t = 0; t < 500; t += 2) {
    r.tick_sim(2000);
    CanFrame f;
    while (r.bus.endpoint(0).receive(&f, 0) == RxStatus::frame) csv.on_frame(f, r.now());
    csv.poll(r.now());
    csv.command(-0.75, r.now());
  }
  CHECK(csv.feedback(r.now()).vel_turns_per_s == doctest::Approx(-0.75).epsilon(0.01));
}

TEST_CASE("without the PDO configuration the simulated drive sends no TPDOs: arming times out") {
  Rig r;
  Cia402DriveConfig c = rig::cia402_drive_config(2);
  c.map_pdos = false;
  c.arm_timeout_us = 500'000;
  Cia402Drive d(r.bus.endpoint(0), r.master, c);
  CHECK(d.startup_writes().size() == 4);  // only 0x1016, 0x1017, 0x6060, 0x6007
  REQUIRE(d.arm(r.now()));
  for (int t = 0; t < 600; t += 2) {
    r.tick_sim(2000);
    CanFrame f;
    while (r.bus.endpoint(0).receive(&f, 0) == RxStatus::frame) d.on_frame(f, r.now());
    d.poll(r.now());
    d.command(0.0, r.now());
  }
  CHECK(d.feedback(r.now()).faults == kDriveFaultArmTimeout);
  CHECK(r.sim[0].counters().tpdos_sent == 0);
  CHECK(r.sim[0].counters().rpdos_ignored > 0);
}

TEST_CASE("a drive powering up during the first start-up write is no fault: the writes start over") {
  Rig r;
  REQUIRE(r.x.arm(r.now()));
  r.sim[0].reboot();  // boots (boot-up message out) while the first request is on the bus
  r.sim[0].step(r.now(), r.bus.endpoint(1));
  for (int t = 0; t < 1000 && r.x.feedback(r.now()).state == DriveState::arming; t += 2) r.run(2, 0.0);
  CHECK(r.x.feedback(r.now()).state == DriveState::armed);
  CHECK(r.x.boot_ups() == 2);
  CHECK(r.x.sdo().counters().stale_replies == 1);  // the ack of the first, first request
}

// drive.hpp's contract, as the ODrive adapter keeps it too (test_odrive_drive.cpp).
TEST_CASE("contract: while arming, zero once the node is started; nothing while configuring") {
  Rig r;
  CHECK_FALSE(r.x.command(1.5, r.now()));  // disarmed
  REQUIRE(r.x.arm(r.now()));
  REQUIRE(r.x.phase() == Cia402Drive::Phase::configuring);
  r.sniff();
  std::size_t from = r.log.size();
  CHECK_FALSE(r.x.command(1.5, r.now()));  // the SDO writes run: no RPDO
  r.sniff();
  CHECK(r.frames(canopen::kCobRpdo2 + 2, from).empty());
  for (int t = 0; t < 1000 && r.x.phase() == Cia402Drive::Phase::configuring; t += 2) r.run(2, 0.0, false);
  REQUIRE(r.x.phase() == Cia402Drive::Phase::enabling);
  REQUIRE(r.x.feedback(r.now()).state == DriveState::arming);
  r.sniff();
  from = r.log.size();
  const std::uint64_t sent = r.x.counters().commands_sent;
  CHECK(r.x.command(1.5, r.now()));
  r.sniff();
  const auto t = r.frames(canopen::kCobRpdo2 + 2, from);
  REQUIRE(t.size() == 1);
  CHECK(target_of(t[0]) == 0);
  CHECK(r.x.counters().commands_sent == sent + 1);
}

TEST_CASE("contract: a non-finite command while arming latches non-finite and sends the safe stop") {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e9}) {
    CAPTURE(bad);
    Rig r;
    REQUIRE(r.x.arm(r.now()));
    for (int t = 0; t < 1000 && r.x.phase() == Cia402Drive::Phase::configuring; t += 2) r.run(2, 0.0, false);
    REQUIRE(r.x.phase() == Cia402Drive::Phase::enabling);
    r.sniff();
    const std::size_t from = r.log.size();
    CHECK_FALSE(r.x.command(bad, r.now()));
    r.sniff();
    CHECK(r.x.feedback(r.now()).state == DriveState::fault);
    CHECK(r.x.feedback(r.now()).faults == kDriveFaultNonFinite);
    // The safe stop only: zero, quick stop, NMT pre-operational.
    const auto t = r.frames(canopen::kCobRpdo2 + 2, from);
    REQUIRE(t.size() == 1);
    CHECK(target_of(t[0]) == 0);
    const auto cws = r.controlwords(2, from);
    REQUIRE(cws.size() == 1);
    CHECK(cws[0] == cia402::kCwQuickStop);
    REQUIRE(r.index_of(canopen::kCobNmt, from) >= 0);
    CHECK(is_nmt(r.log[std::size_t(r.index_of(canopen::kCobNmt, from))], canopen::kNmtPreOperational, 2));
  }
}

TEST_CASE("drive-side limits: 0x607F, 0x6083/0x6084, 0x6085 from the limits and units; the drive honours them") {
  Cia402DriveConfig c = rig::cia402_drive_config(2, 1000.0);  // 1000 velocity units per turn/s
  c.max_profile_vel_turns_per_s = 1.25;
  c.profile_accel_turns_per_s2 = 8.0;
  c.quick_stop_decel_turns_per_s2 = 16.0;
  Rig r(c, rig::cia402_sim_config(2, 0.0, 1000.0));
  REQUIRE(r.x.configured());
  const SdoWriteList<Cia402Drive::kMaxWrites>& w = r.x.startup_writes();
  CHECK(w.size() == kCia402StartupWrites + kCia402LimitWrites);
  const struct { std::uint16_t index; std::uint32_t value; } expected[] = {
      {0x607F, 1250}, {0x6083, 8000}, {0x6084, 8000}, {0x6085, 16000}};
  for (const auto& e : expected) {
    int found = 0;
    for (int i = 0; i < w.size(); ++i) {
      if (w[i].index == e.index && w[i].sub == 0) {
        ++found;
        CHECK(w[i].value == e.value);
        CHECK(w[i].size == 4);
      }
    }
    CHECK(found == 1);
  }
  REQUIRE(r.arm_x());
  for (const auto& e : expected) CHECK(r.sim[0].object(e.index, 0) == e.value);
  // Commanded above 0x607F (our own max_vel_units allows it): the drive clamps to 1.25 turns/s,
  // and ramps at 0x6083 (8 turns/s²: 0.8 turn/s after 100 ms at most).
  r.run(100, 2.0);
  CHECK(r.sim[0].vel_turns_per_s() <= 8.0 * 0.1 + 0.02);
  r.run(900, 2.0);
  CHECK(r.sim[0].vel_turns_per_s() == doctest::Approx(1.25).epsilon(0.01));
  // The fault safe stop (quick stop): the ramp is 0x6085 = 16 turns/s², 1.25 → 0 in 78 ms.
  r.x.latch_fault(kDriveFaultHeartbeatLost, r.now());
  r.tick_sim(1000);  // the drive reads the quick stop
  r.tick_sim(40'000);
  CHECK(r.sim[0].vel_turns_per_s() == doctest::Approx(1.25 - 16.0 * 0.04).epsilon(0.05));
  r.tick_sim(50'000);
  CHECK(r.sim[0].vel_turns_per_s() == 0.0);
}

TEST_CASE("drive-side limits: 0 writes nothing; values beyond UNSIGNED32 are an invalid configuration") {
  Cia402DriveConfig c = rig::cia402_drive_config(2);
  CHECK(Rig(c, rig::cia402_sim_config(2, 0.0)).x.startup_writes().size() == kCia402StartupWrites);
  c.max_profile_vel_turns_per_s = 2e6;  // × 4096 > 2^32
  CHECK_FALSE(Rig(c, rig::cia402_sim_config(2, 0.0)).x.configured());
  c.max_profile_vel_turns_per_s = 1.0;
  c.quick_stop_decel_turns_per_s2 = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(Rig(c, rig::cia402_sim_config(2, 0.0)).x.configured());
  c.quick_stop_decel_turns_per_s2 = -1.0;
  CHECK_FALSE(Rig(c, rig::cia402_sim_config(2, 0.0)).x.configured());
}

TEST_CASE("a clean stop clears the drive's master heartbeat consumer (0x1016:01 = 0) once it is pre-operational") {
  Rig r;
  REQUIRE(r.arm_x());
  r.run(100, 0.5);
  CHECK(r.sim[0].object(0x1016, 1) == 0x0001012Cu);
  const std::size_t from = r.log.size();
  r.x.disarm(r.now());
  r.sniff();
  CHECK_FALSE(r.x.consumer_cleared());
  r.run(400, 0.0, false);  // the master keeps its heartbeat while the host still polls
  CHECK(r.x.consumer_cleared());
  CHECK(r.sim[0].object(0x1016, 1) == 0);
  CHECK(r.sim[0].nmt_state() == canopen::kNmtPreOp);
  CHECK(r.sim[0].state() == cia402::State::ready_to_switch_on);
  // On the wire: the write of 0x1016:01 = 0 after the shutdown (0x06) and the NMT pre-op.
  std::int64_t preop = -1, clear = -1;
  for (std::size_t i = from; i < r.log.size(); ++i) {
    if (preop < 0 && is_nmt(r.log[i], canopen::kNmtPreOperational, 2)) preop = std::int64_t(i);
    canopen::Sdo s;
    if (r.log[i].id == canopen::kCobSdoRx + 2 && canopen::decode_sdo_request(r.log[i], &s) == canopen::Decode::ok &&
        s.index == 0x1016 && s.sub == 1 && s.value == 0) {
      clear = std::int64_t(i);
    }
  }
  REQUIRE(preop >= 0);
  CHECK(clear > preop);
  // The master goes away (the process ends): no heartbeat-loss EMCY, no pending error.
  const std::size_t gone = r.log.size();
  for (int t = 0; t < 1000; t += 2) r.tick_sim(2000);
  CHECK(r.sim[0].counters().consumer_timeouts == 0);
  CHECK(r.frames(canopen::kCobEmcy + 2, gone).empty());
  CHECK(r.sim[0].object(0x1001, 0) == 0);
}

TEST_CASE("a stop during the SDO configuration clears the consumer too; no NMT start") {
  Rig r;
  const std::size_t from = r.log.size();
  REQUIRE(r.x.arm(r.now()));
  for (int t = 0; t < 1000 && r.sim[0].object(0x1016, 1) == 0; t += 2) r.run(2, 0.0);
  REQUIRE(r.sim[0].object(0x1016, 1) != 0);
  REQUIRE(r.x.phase() == Cia402Drive::Phase::configuring);
  r.x.disarm(r.now());
  r.run(100, 0.0, false);
  CHECK(r.x.consumer_cleared());
  CHECK(r.sim[0].object(0x1016, 1) == 0);
  CHECK(r.sim[0].nmt_state() == canopen::kNmtPreOp);
  for (std::size_t i = from; i < r.log.size(); ++i) CHECK_FALSE(is_nmt(r.log[i], canopen::kNmtStart, 2));
  for (int t = 0; t < 1000; t += 2) r.tick_sim(2000);
  CHECK(r.sim[0].counters().consumer_timeouts == 0);
}

TEST_CASE("a stop requested before start() arms nothing: no NMT, no SDO on the bus") {
  Rig r;
  struct Zero {
    bool operator()(const double*, double* v) const { v[0] = v[1] = 0.0; return true; }
  } field;
  StreamerConfig<2> c;
  c.turns_per_unit[0] = c.turns_per_unit[1] = 1.0;
  VelocityDrive* drives[2] = {&r.x, &r.y};
  Streamer<2, Zero> s(r.bus.endpoint(0), drives, field, c);
  const std::size_t from = r.log.size();
  std::atomic<bool> stop{true};
  CHECK(s.run(r.clock, &stop, 0) == StopReason::stop_requested);
  r.tick_sim(10'000);
  for (std::size_t i = from; i < r.log.size(); ++i) {
    CHECK(r.log[i].id != canopen::kCobNmt);
    CHECK(r.log[i].id != canopen::kCobSdoRx + 2);
    CHECK(r.log[i].id != canopen::kCobRpdo1 + 2);
  }
  CHECK(r.sim[0].nmt_state() == canopen::kNmtPreOp);
}

TEST_CASE("simulated slow drive: SDO replies come set_sdo_reply_delay_us late; later than the SDO timeout fails") {
  // What `roam drive-sim --sdo-delay-ms` uses to hold a stream in its SDO configuration
  // (hil_cia402_stop_signals).
  Cia402DriveConfig c = rig::cia402_drive_config(2);
  c.sdo_timeout_us = 100'000;
  c.arm_timeout_us = 60'000'000;
  {
    Rig r(c, rig::cia402_sim_config(2, 0.0));
    r.sim[0].set_sdo_reply_delay_us(40'000);
    REQUIRE(r.x.arm(r.now()));
    r.run(30, 0.0);
    CHECK(r.x.sdo().counters().acks == 0);  // the first reply is not out yet
    CHECK(r.sim[0].counters().sdo_requests == 1);
    r.run(20, 0.0);
    CHECK(r.x.sdo().counters().acks == 1);
    const int writes = int(r.x.startup_writes().size());
    REQUIRE(writes > 10);
    r.run(40 * (writes - 3), 0.0);  // not done: still configuring, NMT start not sent
    CHECK(r.x.phase() == Cia402Drive::Phase::configuring);
    CHECK_FALSE(r.x.nmt_started());
    for (int t = 0; t < 3000 && r.x.feedback(r.now()).state == DriveState::arming; t += 2) r.run(2, 0.0);
    CHECK(r.x.feedback(r.now()).state == DriveState::armed);
    CHECK(r.x.nmt_started());
  }
  {
    Rig r(c, rig::cia402_sim_config(2, 0.0));
    r.sim[0].set_sdo_reply_delay_us(150'000);
    REQUIRE(r.x.arm(r.now()));
    r.run(300, 0.0);
    CHECK(r.x.feedback(r.now()).state == DriveState::fault);
    CHECK(r.x.config_result().status == SdoStatus::timed_out);
    CHECK_FALSE(r.x.nmt_started());
  }
}
