// The feedback readers of kinesthetic teaching (roam/port/feedback_reader.hpp) against the
// simulated drives on the loopback bus with a manual clock: what they send (ODrive: nothing;
// CiA 402: NMT and the feedback start-up writes, never an RPDO), the positions a hand gives the
// unpowered simulated motors (move_by_hand), and the latched faults: a drive holding torque,
// heartbeat loss, reboot, a refused write, another master stopping the drive.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rig.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/feedback_reader.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/sdo_client.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/sim/drain.hpp"
#include "roam/port/sim/odrive_sim.hpp"

using namespace roam::port;

namespace {

// Host (endpoint 0: the readers), drives (1), sniffer (2; also "another controller").
struct OdriveBench : rig::Bench {
  OdriveSim<2> sim;
  OdriveFeedbackReader x{OdriveFeedbackConfig{0, 250'000}};
  OdriveFeedbackReader y{OdriveFeedbackConfig{1, 250'000}};
  OdriveBench() {
    for (int i = 0; i < 2; ++i) {
      OdriveSimConfig c = rig::sim_config(std::uint8_t(i), i == 0 ? 0.25 : -0.5);
      c.watchdog_timeout_us = 0;  // another controller may hold closed loop without feeding it
      sim.axis(i).configure(c);
    }
  }
  void cycle(int ms) {  // 1 ms ticks: the drives, then the host's drain and poll
    for (int i = 0; i < ms; ++i) {
      clock.advance_us(1000);
      sim.poll(bus.endpoint(1), now());
      CanFrame f;
      while (bus.endpoint(0).receive(&f, 0) == RxStatus::frame) {
        x.on_frame(f, now());
        y.on_frame(f, now());
      }
      x.poll(now());
      y.poll(now());
      sniff();
    }
  }
  std::size_t host_frames() { return bus.endpoint(0).counters().tx_frames; }
};

struct Cia402Bench : rig::Bench {
  CanopenMaster master{bus.endpoint(0), CanopenMasterConfig{}};
  Cia402Sim sim[2];
  Cia402FeedbackReader x{bus.endpoint(0), config(2)};
  Cia402FeedbackReader y{bus.endpoint(0), config(3)};
  static Cia402FeedbackConfig config(std::uint8_t node) {
    Cia402FeedbackConfig c;
    c.node_id = node;
    c.counts_per_turn = rig::kCia402UnitsPerTurn;
    c.vel_units_per_turn_per_s = rig::kCia402UnitsPerTurn;
    return c;
  }
  Cia402Bench() {
    sim[0].configure(rig::cia402_sim_config(2, 0.5));
    sim[1].configure(rig::cia402_sim_config(3, -1.0));
    cycle(1, false);  // the boot-up messages
  }
  // 2 ms cycles: drives, host drain, SYNC + master heartbeat, poll
  void cycle(int ms, bool service = true) {
    for (int i = 0; i < ms; i += 2) {
      clock.advance_us(2000);
      sim::poll_nodes(bus.endpoint(1), sim, 2, now());
      CanFrame f;
      while (bus.endpoint(0).receive(&f, 0) == RxStatus::frame) {
        x.on_frame(f, now());
        y.on_frame(f, now());
      }
      if (service) master.service(now());
      x.poll(now());
      y.poll(now());
      sniff();
    }
  }
  bool listening(int max_ms = 1000) {
    for (int t = 0; t < max_ms && !(x.reading(now()).ready && y.reading(now()).ready); t += 2) cycle(2);
    return x.reading(now()).ready && y.reading(now()).ready;
  }
  /// Another controller writes an object of drive `node` by SDO (from the sniffer's endpoint).
  void sdo_write(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    CanFrame f;
    REQUIRE(canopen::encode_sdo_download(node, index, sub, value, size, &f));
    REQUIRE(bus.endpoint(2).send(f) == TxStatus::ok);
    cycle(2);
  }
};

bool is_nmt(const CanFrame& f, std::uint8_t cs, std::uint8_t node) {
  return f.id == 0 && f.len == 2 && f.data[0] == cs && f.data[1] == node;
}

}  // namespace

TEST_CASE("ODrive reader: sends nothing, reports the positions a hand gives the idle axes") {
  OdriveBench b;
  b.x.start(b.now());
  b.y.start(b.now());
  CHECK_FALSE(b.x.reading(b.now()).ready);
  b.cycle(150);  // a heartbeat (100 ms) and estimates (10 ms)
  FeedbackReading rx = b.x.reading(b.now());
  REQUIRE(rx.ready);
  CHECK(rx.pos_turns == doctest::Approx(0.25));
  CHECK(b.y.reading(b.now()).pos_turns == doctest::Approx(-0.5));
  CHECK(rx.drive_state == odrive::kStateIdle);
  CHECK(rx.faults == kFeedbackFaultNone);
  CHECK(rx.position_age_us <= 10'000);
  // a hand moves axis 0 at 1 turn/s for 1 s
  for (int ms = 1; ms <= 1000; ++ms) {
    REQUIRE(b.sim.axis(0).move_by_hand(0.25 + ms * 1e-3, 1.0, b.now() + 1000));
    b.cycle(1);
  }
  rx = b.x.reading(b.now());
  CHECK(rx.pos_turns == doctest::Approx(1.25).epsilon(0.011));  // an estimate is at most 10 ms old
  CHECK(rx.vel_turns_per_s == doctest::Approx(1.0));
  CHECK(b.sim.axis(0).state() == odrive::kStateIdle);
  CHECK(b.host_frames() == 0);  // not a frame from the host, ever
  CHECK(b.x.reading(b.now()).faults == kFeedbackFaultNone);
}

TEST_CASE("ODrive reader: an axis in closed loop (another controller) is refused: powered, and the hand cannot move it") {
  OdriveBench b;
  b.x.start(b.now());
  b.y.start(b.now());
  b.cycle(150);
  REQUIRE(b.x.reading(b.now()).faults == kFeedbackFaultNone);
  CanFrame f;
  REQUIRE(odrive::encode_set_axis_state(0, odrive::kStateClosedLoop, &f));
  REQUIRE(b.bus.endpoint(2).send(f) == TxStatus::ok);
  b.cycle(150);
  CHECK(b.sim.axis(0).state() == odrive::kStateClosedLoop);
  const FeedbackReading r = b.x.reading(b.now());
  CHECK((r.faults & kFeedbackFaultPowered) != 0);
  CHECK(r.drive_state == odrive::kStateClosedLoop);
  CHECK(b.y.reading(b.now()).faults == kFeedbackFaultNone);
  CHECK_FALSE(b.sim.axis(0).move_by_hand(3.0, 0.0, b.now() + 1000));
  b.cycle(20);
  CHECK(b.x.reading(b.now()).pos_turns == doctest::Approx(0.25).epsilon(1e-6));
  CHECK(b.host_frames() == 0);
  char names[64];
  CHECK(std::string(feedback_fault_names(r.faults, names, int(sizeof names))) == "powered");
  // latched until the next start()
  REQUIRE(odrive::encode_set_axis_state(0, odrive::kStateIdle, &f));
  REQUIRE(b.bus.endpoint(2).send(f) == TxStatus::ok);
  b.cycle(150);
  CHECK((b.x.reading(b.now()).faults & kFeedbackFaultPowered) != 0);
  b.x.start(b.now());
  b.cycle(150);
  CHECK(b.x.reading(b.now()).faults == kFeedbackFaultNone);
}

TEST_CASE("ODrive reader: heartbeat loss latches after the timeout, not before; an old heartbeat is not heard") {
  OdriveBench b;
  b.x.start(b.now());
  b.y.start(b.now());
  b.cycle(150);
  b.sim.axis(1).set_heartbeats(false);
  b.cycle(200);  // the last heartbeat at ≤ 100 ms: 250 ms not yet over
  CHECK(b.y.reading(b.now()).faults == kFeedbackFaultNone);
  b.cycle(200);
  CHECK(b.y.reading(b.now()).faults == kFeedbackFaultHeartbeatLost);
  CHECK(b.x.reading(b.now()).faults == kFeedbackFaultNone);

  // a heartbeat stamped (kernel time) before start() is not "heard since start"
  OdriveFeedbackReader r{OdriveFeedbackConfig{5, 250'000}};
  r.start(1'000'000);
  odrive::Heartbeat hb;
  hb.axis_state = odrive::kStateClosedLoop;
  CanFrame f;
  REQUIRE(odrive::encode_heartbeat(5, hb, &f));
  f.timestamp_us = 999'000;
  r.on_frame(f, 1'001'000);
  CHECK(r.reading(1'001'000).faults == kFeedbackFaultNone);  // closed loop, but before we listened
  r.poll(1'300'000);
  CHECK(r.reading(1'300'000).faults == kFeedbackFaultHeartbeatLost);  // none since start
}

TEST_CASE("CiA 402 reader: the statusword read, NMT pre-op, the feedback writes, NMT start; never an RPDO; the drive stays disabled") {
  Cia402Bench b;
  const std::size_t from = b.log.size();
  b.x.start(b.now());
  b.y.start(b.now());
  b.sniff();
  REQUIRE(b.log.size() >= from + 2);
  canopen::Sdo probe;
  REQUIRE(canopen::decode_sdo_request(b.log[from], &probe) == canopen::Decode::ok);  // first: read 0x6041
  CHECK(b.log[from].id == canopen::kCobSdoRx + 2);
  CHECK(probe.kind == canopen::SdoKind::upload);
  CHECK(probe.index == 0x6041);
  CHECK(b.x.phase() == Cia402FeedbackReader::Phase::probing);
  b.cycle(2);  // the reply: then NMT pre-operational
  CHECK(b.x.phase() == Cia402FeedbackReader::Phase::configuring);
  const std::int64_t preop = b.index_of(canopen::kCobNmt, from);
  REQUIRE(preop > std::int64_t(from));
  CHECK(is_nmt(b.log[std::size_t(preop)], canopen::kNmtPreOperational, 2));
  REQUIRE(b.listening());
  // every write as listed, each after the previous ack; NMT start after the last ack
  auto reqs = b.frames(canopen::kCobSdoRx + 2, from);
  reqs.erase(reqs.begin());  // the statusword read
  const auto& w = b.x.startup_writes();
  REQUIRE(w.size() == kCia402FeedbackStartupWrites);
  REQUIRE(int(reqs.size()) == w.size());
  for (int i = 0; i < w.size(); ++i) {
    canopen::Sdo s;
    REQUIRE(canopen::decode_sdo_request(reqs[std::size_t(i)], &s) == canopen::Decode::ok);
    CHECK(s.index == w[i].index);
    CHECK(s.sub == w[i].sub);
    CHECK(s.value == w[i].value);
  }
  CHECK(b.sim[0].counters().sdo_aborts == 0);
  std::int64_t last_ack = -1, start_at = -1;
  for (std::size_t i = from; i < b.log.size(); ++i) {
    if (b.log[i].id == canopen::kCobSdoTx + 2) last_ack = std::int64_t(i);
    if (start_at < 0 && is_nmt(b.log[i], canopen::kNmtStart, 2)) start_at = std::int64_t(i);
  }
  CHECK(start_at > last_ack);
  // what the drive now holds: RPDOs off, TPDOs on SYNC, no consumer, its heartbeat
  CHECK((b.sim[0].object(0x1400, 1) & 0x80000000u) != 0);
  CHECK((b.sim[0].object(0x1401, 1) & 0x80000000u) != 0);
  CHECK(b.sim[0].object(0x1800, 1) == canopen::kCobTpdo1 + 2);
  CHECK(b.sim[0].object(0x1801, 1) == canopen::kCobTpdo2 + 2);
  CHECK(b.sim[0].object(0x1016, 1) == 0);
  CHECK(b.sim[0].object(0x1017, 0) == 100);
  CHECK(b.sim[0].nmt_state() == canopen::kNmtOperational);
  FeedbackReading r = b.x.reading(b.now());
  CHECK(r.pos_turns == doctest::Approx(0.5));
  CHECK(b.y.reading(b.now()).pos_turns == doctest::Approx(-1.0));
  CHECK(cia402::decode_state(std::uint16_t(r.drive_state)) == cia402::State::switch_on_disabled);
  // a hand moves drive 2 for 2 s; TPDO2 reports it every SYNC
  for (int ms = 2; ms <= 2000; ms += 2) {
    REQUIRE(b.sim[0].move_by_hand(0.5 - ms * 5e-4, -0.5, b.now() + 2000));
    b.cycle(2);
  }
  r = b.x.reading(b.now());
  CHECK(r.pos_turns == doctest::Approx(-0.5).epsilon(0.01));
  CHECK(r.vel_turns_per_s == doctest::Approx(-0.5).epsilon(0.01));
  CHECK(r.position_age_us <= 4000);
  CHECK(r.faults == kFeedbackFaultNone);
  CHECK(b.sim[0].state() == cia402::State::switch_on_disabled);
  CHECK(b.frames(canopen::kCobRpdo1 + 2).empty());
  CHECK(b.frames(canopen::kCobRpdo2 + 2).empty());
  CHECK(b.frames(canopen::kCobRpdo1 + 3).empty());
  CHECK(b.frames(canopen::kCobRpdo2 + 3).empty());
  CHECK(b.frames(canopen::kCobSync).size() > 900);
  // stop: NMT pre-operational, TPDOs end
  const std::size_t at_stop = b.log.size();
  b.x.stop(b.now());
  b.sniff();
  REQUIRE(b.log.size() > at_stop);
  CHECK(is_nmt(b.log[at_stop], canopen::kNmtPreOperational, 2));
  CHECK(b.x.phase() == Cia402FeedbackReader::Phase::stopped);
  b.cycle(10);
  CHECK(b.sim[0].nmt_state() == canopen::kNmtPreOp);
}

TEST_CASE("CiA 402 reader: a drive switched to Operation enabled (by another master) is refused: powered") {
  Cia402Bench b;
  b.x.start(b.now());
  b.y.start(b.now());
  REQUIRE(b.listening());
  for (const std::uint16_t cw : {cia402::kCwShutdown, cia402::kCwSwitchOn, cia402::kCwEnableOperation}) {
    b.sdo_write(2, 0x6040, 0, cw, 2);
  }
  REQUIRE(b.sim[0].state() == cia402::State::operation_enabled);
  b.cycle(10);
  const FeedbackReading r = b.x.reading(b.now());
  CHECK((r.faults & kFeedbackFaultPowered) != 0);
  CHECK(cia402::decode_state(std::uint16_t(r.drive_state)) == cia402::State::operation_enabled);
  CHECK(b.y.reading(b.now()).faults == kFeedbackFaultNone);
  CHECK_FALSE(b.sim[0].move_by_hand(3.0, 0.0, b.now() + 2000));
  // stop(): no NMT to the powered drive (leaving operational would trigger its 0x6007 reaction)
  const std::size_t at_stop = b.log.size();
  b.x.stop(b.now());
  b.y.stop(b.now());
  b.sniff();
  REQUIRE(b.log.size() == at_stop + 1);
  CHECK(is_nmt(b.log[at_stop], canopen::kNmtPreOperational, 3));
  b.cycle(10);
  CHECK(b.sim[0].state() == cia402::State::operation_enabled);
  CHECK(b.sim[0].nmt_state() == canopen::kNmtOperational);
  // Switched on (0x07: voltage, no torque) is not refused
  Cia402Bench c;
  c.x.start(c.now());
  c.y.start(c.now());
  REQUIRE(c.listening());
  c.sdo_write(2, 0x6040, 0, cia402::kCwShutdown, 2);
  c.sdo_write(2, 0x6040, 0, cia402::kCwSwitchOn, 2);
  REQUIRE(c.sim[0].state() == cia402::State::switched_on);
  c.cycle(10);
  CHECK(c.x.reading(c.now()).faults == kFeedbackFaultNone);
  CHECK(c.sim[0].move_by_hand(0.75, 0.0, c.now() + 2000));
  c.cycle(10);
  CHECK(c.x.reading(c.now()).pos_turns == doctest::Approx(0.75).epsilon(1e-3));
}

TEST_CASE("CiA 402 reader: a drive found holding torque at start is refused before any NMT command or write") {
  Cia402Bench b;
  for (const std::uint16_t cw : {cia402::kCwShutdown, cia402::kCwSwitchOn, cia402::kCwEnableOperation}) {
    b.sdo_write(2, 0x6040, 0, cw, 2);
  }
  CanFrame f;
  REQUIRE(canopen::encode_nmt(canopen::kNmtStart, 2, &f));  // another master runs it
  REQUIRE(b.bus.endpoint(2).send(f) == TxStatus::ok);
  b.cycle(4);
  REQUIRE(b.sim[0].state() == cia402::State::operation_enabled);
  const std::size_t from = b.log.size();
  b.x.start(b.now());
  b.y.start(b.now());
  b.cycle(100);
  const FeedbackReading r = b.x.reading(b.now());
  CHECK(r.faults == kFeedbackFaultPowered);
  CHECK_FALSE(r.ready);
  CHECK(cia402::decode_state(std::uint16_t(r.drive_state)) == cia402::State::operation_enabled);
  CHECK(b.x.config_result().status == SdoStatus::done);  // the read succeeded
  CHECK(b.frames(canopen::kCobSdoRx + 2, from).size() == 1);  // only the read
  for (const CanFrame& g : b.frames(canopen::kCobNmt, from)) CHECK(g.data[1] != 2);
  b.x.stop(b.now());
  b.cycle(10);
  for (const CanFrame& g : b.frames(canopen::kCobNmt, from)) CHECK(g.data[1] != 2);
  CHECK(b.sim[0].state() == cia402::State::operation_enabled);  // left exactly as it was
  CHECK(b.sim[0].nmt_state() == canopen::kNmtOperational);
  CHECK(b.y.reading(b.now()).ready);
}

TEST_CASE("CiA 402 reader: heartbeat loss, reboot and NMT stop by another master latch; a refused write names its object") {
  SUBCASE("heartbeat loss") {
    Cia402Bench b;
    b.x.start(b.now());
    b.y.start(b.now());
    REQUIRE(b.listening());
    b.sim[1].set_heartbeats(false);
    b.cycle(150);
    CHECK(b.y.reading(b.now()).faults == kFeedbackFaultNone);
    b.cycle(250);
    CHECK(b.y.reading(b.now()).faults == kFeedbackFaultHeartbeatLost);
    CHECK(b.x.reading(b.now()).faults == kFeedbackFaultNone);
  }
  SUBCASE("reboot") {
    Cia402Bench b;
    b.x.start(b.now());
    b.y.start(b.now());
    REQUIRE(b.listening());
    b.sim[0].reboot();
    b.cycle(10);
    CHECK((b.x.reading(b.now()).faults & kFeedbackFaultRebooted) != 0);
  }
  SUBCASE("another master stops the drive (no more TPDOs)") {
    Cia402Bench b;
    b.x.start(b.now());
    b.y.start(b.now());
    REQUIRE(b.listening());
    b.cycle(200);
    CanFrame f;
    REQUIRE(canopen::encode_nmt(canopen::kNmtStop, 3, &f));
    REQUIRE(b.bus.endpoint(2).send(f) == TxStatus::ok);
    b.cycle(250);
    CHECK((b.y.reading(b.now()).faults & kFeedbackFaultNotOperational) != 0);
  }
  SUBCASE("a refused start-up write") {
    Cia402Bench b;
    b.sim[1].inject_sdo_abort(0x1A01, 1, canopen::kSdoAbortPdoLength);
    b.x.start(b.now());
    b.y.start(b.now());
    b.cycle(200);
    CHECK(b.y.reading(b.now()).faults == kFeedbackFaultConfig);
    CHECK_FALSE(b.y.reading(b.now()).ready);
    CHECK(b.y.config_result().status == SdoStatus::aborted);
    CHECK(b.y.config_result().index == 0x1A01);
    CHECK(b.y.config_result().sub == 1);
    CHECK(b.y.config_result().code == canopen::kSdoAbortPdoLength);
    CHECK(b.x.reading(b.now()).ready);
  }
  SUBCASE("a silent drive: the statusword read times out") {
    Cia402Bench b;
    b.sim[0].set_silent(true);
    b.x.start(b.now());
    b.y.start(b.now());
    b.cycle(300);
    CHECK(b.x.reading(b.now()).faults == kFeedbackFaultConfig);
    CHECK(b.x.config_result().status == SdoStatus::timed_out);
    CHECK(b.x.config_result().index == 0x6041);
  }
  SUBCASE("an invalid configuration sends nothing") {
    rig::Bench bench;
    Cia402FeedbackConfig c = Cia402Bench::config(2);
    c.counts_per_turn = 1e-310;  // 2^31 / it overflows
    Cia402FeedbackReader r(bench.bus.endpoint(0), c);
    CHECK_FALSE(r.configured());
    r.start(bench.now());
    CHECK(r.reading(bench.now()).faults == kFeedbackFaultConfig);
    CHECK(bench.bus.endpoint(0).counters().tx_frames == 0);
  }
}

TEST_CASE("simulated drives: end stops keep a joint within its limits, whoever drives it") {
  OdriveSimAxis a;
  a.configure(rig::sim_config(0, 0.0));
  CHECK_FALSE(a.limit_position(-1.0, 1.0, 1000));
  CHECK(a.move_by_hand(1.5, 2.0, 2000));  // pushed past the stop
  CHECK(a.limit_position(-1.0, 1.0, 2000));
  CHECK(a.pos_turns() == 1.0);
  CHECK(a.vel_turns_per_s() == 0.0);  // the velocity into the stop is gone
  CHECK(a.move_by_hand(0.5, -1.0, 3000));
  CHECK_FALSE(a.limit_position(-1.0, 1.0, 3000));
  CHECK(a.vel_turns_per_s() == -1.0);  // away from it: kept
  Cia402Sim d;
  d.configure(rig::cia402_sim_config(2, 0.0));
  CHECK(d.move_by_hand(-3.0, -0.5, 1000));
  CHECK(d.limit_position(-2.0, 2.0, 1000));
  CHECK(d.pos_turns() == -2.0);
  CHECK(d.vel_turns_per_s() == 0.0);
}

TEST_CASE("simulated drives: a hand moves only an unpowered motor") {
  OdriveSimAxis a;
  a.configure(rig::sim_config(0, 0.0));
  CHECK(a.move_by_hand(1.5, 0.2, 1000));
  CHECK(a.pos_turns() == 1.5);
  CHECK(a.vel_turns_per_s() == 0.2);
  CHECK_FALSE(a.move_by_hand(std::nan(""), 0.0, 2000));
  CHECK(a.pos_turns() == doctest::Approx(1.5).epsilon(1e-3));
  Cia402Sim d;
  d.configure(rig::cia402_sim_config(2, 0.0));
  CHECK(d.move_by_hand(-2.0, 0.0, 1000));
  CHECK(d.pos_turns() == -2.0);
  CHECK_FALSE(d.move_by_hand(0.0, std::numeric_limits<double>::infinity(), 2000));
}
