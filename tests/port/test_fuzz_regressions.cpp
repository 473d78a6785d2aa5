// Regression cases of the port's fuzz findings (tests/fuzz: odrive_frames, canopen_frames,
// sdo_client) and of what their review found, each as a deterministic unit test.
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "rig.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/sdo_client.hpp"

using namespace roam::port;

namespace {
CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> bytes, std::uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.len = std::uint8_t(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}
}  // namespace

TEST_CASE("fuzz canopen_frames: an NMT frame with an unknown command specifier is bad_value") {
  std::uint8_t cs = 0xEE, node = 0xEE;
  for (std::uint8_t bad : {std::uint8_t(0x00), std::uint8_t(0x05), std::uint8_t(0xFF)}) {
    CHECK(canopen::decode_nmt(frame(0x000, {bad, 0x02}), &cs, &node) == canopen::Decode::bad_value);
    CanFrame f;
    CHECK_FALSE(canopen::encode_nmt(bad, 2, &f));  // the encoder agrees
  }
  CHECK(cs == 0xEE);  // nothing written on a refusal
  CHECK(canopen::decode_nmt(frame(0x000, {canopen::kNmtStart, 0x02}), &cs, &node) == canopen::Decode::ok);
  CHECK(cs == canopen::kNmtStart);
}

TEST_CASE("fuzz canopen_frames: the master's schedule saturates at the end of the clock's range") {
  LoopbackBus<2, 64> bus;
  CanopenMasterConfig c;
  c.heartbeat_period_us = INT64_MAX / 2;  // huge, but valid
  c.sync_period_us = 1000;
  CanopenMaster m(bus.endpoint(0), c);
  // UBSan (sanitize tier) turns the former signed overflow of due + period into a failure.
  m.service(INT64_MAX - 10);
  m.service(INT64_MAX - 5);
  CHECK(m.counters().heartbeats == 1);  // the next one is due at the end of time (saturated)
  m.service(INT64_MAX);
  CHECK(m.counters().heartbeats == 2);
  CHECK(m.counters().syncs >= 1);
}

TEST_CASE("fuzz canopen_frames: a scale that turns an I32 reading into Inf is refused") {
  LoopbackBus<2, 64> bus;
  CanopenMaster m(bus.endpoint(0), CanopenMasterConfig{});
  for (double tiny : {1e-300, 4.9e-324, -1e-310}) {
    Cia402DriveConfig c;
    c.node_id = 2;
    c.counts_per_turn = tiny;
    CHECK_FALSE(Cia402Drive(bus.endpoint(0), m, c).configured());
    c.counts_per_turn = 4096.0;
    c.vel_units_per_turn_per_s = tiny;
    CHECK_FALSE(Cia402Drive(bus.endpoint(0), m, c).configured());
  }
  Cia402DriveConfig ok;
  ok.node_id = 2;
  CHECK(Cia402Drive(bus.endpoint(0), m, ok).configured());
}

TEST_CASE("fuzz odrive_frames: a heartbeat received before arm() does not confirm arming") {
  rig::Rig r;
  r.tick_sim(1000);
  r.host_poll();
  r.clock.advance_us(10'000);
  const std::int64_t t_arm = r.now();
  REQUIRE(r.x.arm(t_arm));
  // A CLOSED_LOOP heartbeat stamped (by the kernel) before arm(), read in a later drain.
  odrive::Heartbeat hb;
  hb.axis_state = odrive::kStateClosedLoop;
  CanFrame f;
  REQUIRE(odrive::encode_heartbeat(0, hb, &f));
  f.timestamp_us = t_arm - 1000;
  r.x.on_frame(f, t_arm + 500);
  CHECK(r.x.feedback(t_arm + 500).state == DriveState::arming);
  // The same heartbeat sent after arm() confirms.
  f.timestamp_us = t_arm + 600;
  r.x.on_frame(f, t_arm + 700);
  CHECK(r.x.feedback(t_arm + 700).state == DriveState::armed);
}

TEST_CASE("review: a classic frame with the FD-only bit-rate-switch flag is not a CAN Simple or CANopen frame") {
  odrive::Heartbeat hb;
  CanFrame f;
  REQUIRE(odrive::encode_heartbeat(0, hb, &f));
  CHECK(odrive::decode_heartbeat(f, &hb) == odrive::Decode::ok);
  f.flags = kFlagBitRateSwitch;
  CHECK_FALSE(is_valid(f));
  CHECK(odrive::decode_heartbeat(f, &hb) == odrive::Decode::bad_frame);
  std::uint8_t cs = 0, node = 0;
  CHECK(canopen::decode_nmt(frame(0x000, {canopen::kNmtStart, 2}, kFlagBitRateSwitch), &cs, &node) ==
        canopen::Decode::bad_frame);
}

TEST_CASE("review: the SDO client counts a time-out abort it could not send") {
  LoopbackBus<2, 64> bus;
  SdoClient<4> sdo(bus.endpoint(0), 100'000);
  SdoWriteList<4> list;
  REQUIRE(list.add(0x6060, 0, 3, 1));
  REQUIRE(sdo.start(2, list, 0));
  CHECK(sdo.counters().tx_failures == 0);
  bus.endpoint(0).set_tx_blocked(true);
  sdo.poll(200'000);  // no reply: time-out, and the abort cannot go out
  CHECK(sdo.result().status == SdoStatus::timed_out);
  CHECK(sdo.counters().tx_failures == 1);
}
