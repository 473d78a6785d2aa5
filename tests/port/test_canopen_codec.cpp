// The CANopen codec against every worked frame of docs/can.md §1.1 (node 2, PV mode),
// byte for byte; the decoders' checks; the CiA 402 transition table; the SDO client.
#include <doctest/doctest.h>

#include <cstdint>
#include <ios>
#include <string>
#include <vector>

#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/sdo_client.hpp"

using namespace roam::port;

namespace {
// "ID#HEX" as candump -L/cansend writes it.
std::string text(const CanFrame& f) {
  static const char* kHex = "0123456789ABCDEF";
  std::string s;
  s += kHex[(f.id >> 8) & 0xF];
  s += kHex[(f.id >> 4) & 0xF];
  s += kHex[f.id & 0xF];
  s += '#';
  for (int i = 0; i < f.len; ++i) {
    s += kHex[f.data[i] >> 4];
    s += kHex[f.data[i] & 0xF];
  }
  return s;
}
CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = std::uint8_t(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}
}  // namespace

TEST_CASE("worked frames: NMT, RPDO1, RPDO2, SYNC, TPDO1, heartbeat, EMCY") {
  CanFrame f;
  REQUIRE(canopen::encode_nmt(canopen::kNmtStart, 2, &f));
  CHECK(text(f) == "000#0102");
  REQUIRE(canopen::encode_rpdo1(2, cia402::kCwShutdown, cia402::kModeProfileVelocity, &f));
  CHECK(text(f) == "202#060003");
  REQUIRE(canopen::encode_rpdo1(2, cia402::kCwSwitchOn, 3, &f));
  CHECK(text(f) == "202#070003");
  REQUIRE(canopen::encode_rpdo1(2, cia402::kCwEnableOperation, 3, &f));
  CHECK(text(f) == "202#0F0003");
  REQUIRE(canopen::encode_rpdo2(2, 0, 1000, &f));
  CHECK(text(f) == "302#00000000E8030000");
  canopen::encode_sync(&f);
  CHECK(text(f) == "080#");
  REQUIRE(canopen::encode_tpdo1(2, 0x0637, 3, &f));
  CHECK(text(f) == "182#370603");
  REQUIRE(canopen::encode_heartbeat(2, canopen::kNmtOperational, &f));
  CHECK(text(f) == "702#05");
  canopen::Emcy e;
  e.error_code = canopen::kEmcyHeartbeat;
  e.error_register = 0x11;
  REQUIRE(canopen::encode_emcy(2, e, &f));
  CHECK(text(f) == "082#3081110000000000");

  // ... and decoded back.
  std::uint8_t cs = 0, node = 0;
  REQUIRE(canopen::decode_nmt(frame(0x000, {0x01, 0x02}), &cs, &node) == canopen::Decode::ok);
  CHECK(cs == canopen::kNmtStart);
  CHECK(node == 2);
  canopen::Rpdo1 r1;
  REQUIRE(canopen::decode_rpdo1(frame(0x202, {0x0F, 0x00, 0x03}), &r1) == canopen::Decode::ok);
  CHECK(r1.node_id == 2);
  CHECK(r1.controlword == 0x000F);
  CHECK(r1.mode == 3);
  canopen::Rpdo2 r2;
  REQUIRE(canopen::decode_rpdo2(frame(0x302, {0, 0, 0, 0, 0xE8, 0x03, 0, 0}), &r2) == canopen::Decode::ok);
  CHECK(r2.target_position == 0);
  CHECK(r2.target_velocity == 1000);
  CHECK(canopen::decode_sync(frame(0x080, {})) == canopen::Decode::ok);
  CHECK(canopen::decode_sync(frame(0x080, {7})) == canopen::Decode::ok);  // with counter
  canopen::Tpdo1 t1;
  REQUIRE(canopen::decode_tpdo1(frame(0x182, {0x37, 0x06, 0x03}), &t1) == canopen::Decode::ok);
  CHECK(t1.node_id == 2);
  CHECK(t1.statusword == 0x0637);
  CHECK(t1.mode_display == 3);
  CHECK(cia402::decode_state(t1.statusword) == cia402::State::operation_enabled);
  CHECK((t1.statusword & cia402::kSwRemote) != 0);
  CHECK((t1.statusword & cia402::kSwTargetReached) != 0);
  canopen::Heartbeat hb;
  REQUIRE(canopen::decode_heartbeat(frame(0x702, {0x05}), &hb) == canopen::Decode::ok);
  CHECK(hb.node_id == 2);
  CHECK(hb.state == canopen::kNmtOperational);
  REQUIRE(canopen::decode_heartbeat(frame(0x702, {0x00}), &hb) == canopen::Decode::ok);
  CHECK(hb.state == canopen::kNmtBootUp);
  canopen::Emcy d;
  REQUIRE(canopen::decode_emcy(frame(0x082, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0}), &d) == canopen::Decode::ok);
  CHECK(d.node_id == 2);
  CHECK(d.error_code == 0x8130);
  CHECK(d.error_register == 0x11);
}

TEST_CASE("worked frames: the SDO mapping writes, byte for byte, and the startup list") {
  struct Row {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
    std::uint8_t size;
    const char* wire;
  };
  const Row rows[] = {
      {0x1401, 1, 0x80000302u, 4, "602#2301140102030080"},
      {0x1601, 0, 0, 1, "602#2F01160000000000"},
      {0x1601, 1, 0x607A0020u, 4, "602#2301160120007A60"},
      {0x1601, 2, 0x60FF0020u, 4, "602#230116022000FF60"},
      {0x1601, 0, 2, 1, "602#2F01160002000000"},
      {0x1401, 1, 0x00000302u, 4, "602#2301140102030000"},
      {0x1016, 1, 0x0001012Cu, 4, "602#231610012C010100"},
      {0x1017, 0, 100, 2, "602#2B17100064000000"},
      {0x6060, 0, 3, 1, "602#2F60600003000000"},
      {0x6007, 0, 3, 2, "602#2B07600003000000"},
  };
  for (const Row& r : rows) {
    CanFrame f;
    REQUIRE(canopen::encode_sdo_download(2, r.index, r.sub, r.value, r.size, &f));
    CHECK(text(f) == r.wire);
    canopen::Sdo s;  // the drive side decodes it back
    REQUIRE(canopen::decode_sdo_request(f, &s) == canopen::Decode::ok);
    CHECK(s.kind == canopen::SdoKind::download);
    CHECK(s.index == r.index);
    CHECK(s.sub == r.sub);
    CHECK(s.value == r.value);
    CHECK(s.size == r.size);
  }
  CanFrame f;
  CHECK(canopen::mapping_entry(0x60FF, 0, 32) == 0x60FF0020u);
  // The startup list holds every row of the table, in the table's order.
  SdoWriteList<40> list;
  Cia402Startup st;  // defaults = the note's values (node 2, master 1, 300 ms, 100 ms, PV, 3)
  REQUIRE(build_cia402_startup(st, &list));
  CHECK(list.size() == kCia402StartupWrites);
  int at = 0;
  for (const Row& r : rows) {
    bool found = false;
    for (; at < list.size() && !found; ++at) {
      const SdoWrite& w = list[at];
      found = w.index == r.index && w.sub == r.sub && w.value == r.value && w.size == r.size;
    }
    CHECK_MESSAGE(found, "row " << std::hex << r.index << ":" << int(r.sub));
  }
  SdoWriteList<10> small;
  CHECK_FALSE(build_cia402_startup(st, &small));
  // The event timer (drive-side watchdog) of RPDO2 and the TPDOs on every SYNC are in it.
  bool timer = false, tpdo_sync = false;
  for (int i = 0; i < list.size(); ++i) {
    timer = timer || (list[i].index == 0x1401 && list[i].sub == 5 && list[i].value == 100 && list[i].size == 2);
    tpdo_sync = tpdo_sync || (list[i].index == 0x1800 && list[i].sub == 2 && list[i].value == 1);
  }
  CHECK(timer);
  CHECK(tpdo_sync);
  // Upload request and the server replies.
  REQUIRE(canopen::encode_sdo_upload_request(2, 0x6041, 0, &f));
  CHECK(text(f) == "602#4041600000000000");
  REQUIRE(canopen::encode_sdo_download_ack(2, 0x6060, 0, &f));
  CHECK(text(f) == "582#6060600000000000");
  REQUIRE(canopen::encode_sdo_abort(2, 0x6007, 0, canopen::kSdoAbortNoObject, false, &f));
  CHECK(text(f) == "582#8007600000000206");
  REQUIRE(canopen::encode_sdo_upload_reply(2, 0x6041, 0, 0x0637, 2, &f));
  CHECK(text(f) == "582#4B41600037060000");
}

TEST_CASE("SDO responses decode: ack, upload replies of each size, abort with its code") {
  canopen::Sdo s;
  REQUIRE(canopen::decode_sdo_response(frame(0x582, {0x60, 0x60, 0x60, 0, 0, 0, 0, 0}), &s) == canopen::Decode::ok);
  CHECK(s.kind == canopen::SdoKind::download_ack);
  CHECK(s.index == 0x6060);
  REQUIRE(canopen::decode_sdo_response(frame(0x582, {0x4F, 0x61, 0x60, 0, 0x03, 0xAA, 0xBB, 0xCC}), &s) ==
          canopen::Decode::ok);
  CHECK(s.kind == canopen::SdoKind::upload_reply);
  CHECK(s.size == 1);
  CHECK(s.value == 3);  // bytes past the size are not data
  REQUIRE(canopen::decode_sdo_response(frame(0x582, {0x4B, 0x41, 0x60, 0, 0x37, 0x06, 0xFF, 0xFF}), &s) ==
          canopen::Decode::ok);
  CHECK(s.size == 2);
  CHECK(s.value == 0x0637);
  REQUIRE(canopen::decode_sdo_response(frame(0x582, {0x43, 0x64, 0x60, 0, 0xFF, 0xFF, 0xFF, 0xFF}), &s) ==
          canopen::Decode::ok);
  CHECK(s.size == 4);
  CHECK(s.value == 0xFFFFFFFFu);
  REQUIRE(canopen::decode_sdo_response(frame(0x582, {0x80, 0x07, 0x60, 0, 0x00, 0x00, 0x02, 0x06}), &s) ==
          canopen::Decode::ok);
  CHECK(s.kind == canopen::SdoKind::abort);
  CHECK(s.index == 0x6007);
  CHECK(s.value == 0x06020000u);
  // Segmented initiate replies are not expedited: refused.
  CHECK(canopen::decode_sdo_response(frame(0x582, {0x41, 0x08, 0x10, 0, 4, 0, 0, 0}), &s) == canopen::Decode::bad_value);
  CHECK(canopen::decode_sdo_response(frame(0x582, {0x60, 0, 0, 0, 0, 0, 0}), &s) == canopen::Decode::bad_length);
  CHECK(canopen::decode_sdo_response(frame(0x602, {0x60, 0, 0, 0, 0, 0, 0, 0}), &s) == canopen::Decode::wrong_id);
}

TEST_CASE("decoders check ID, flags and exact length; encoders check node IDs") {
  canopen::Tpdo1 t;
  CHECK(canopen::decode_tpdo1(frame(0x182, {0x37, 0x06}), &t) == canopen::Decode::bad_length);
  CHECK(canopen::decode_tpdo1(frame(0x182, {0x37, 0x06, 0x03, 0}), &t) == canopen::Decode::bad_length);
  CHECK(canopen::decode_tpdo1(frame(0x180, {0x37, 0x06, 0x03}), &t) == canopen::Decode::wrong_id);  // node 0
  CHECK(canopen::decode_tpdo1(frame(0x200, {0x37, 0x06, 0x03}), &t) == canopen::Decode::wrong_id);
  CanFrame f = frame(0x182, {0x37, 0x06, 0x03});
  f.flags = kFlagRemote;
  CHECK(canopen::decode_tpdo1(f, &t) == canopen::Decode::bad_frame);
  f.flags = kFlagExtended;
  CHECK(canopen::decode_tpdo1(f, &t) == canopen::Decode::bad_frame);
  f.flags = kFlagFd;
  CHECK(canopen::decode_tpdo1(f, &t) == canopen::Decode::bad_frame);
  canopen::Tpdo2 t2;
  REQUIRE(canopen::decode_tpdo2(frame(0x282, {0xFF, 0xFF, 0xFF, 0xFF, 0x18, 0xFC, 0xFF, 0xFF}), &t2) ==
          canopen::Decode::ok);
  CHECK(t2.position_actual == -1);
  CHECK(t2.velocity_actual == -1000);
  CHECK(canopen::decode_tpdo2(frame(0x282, {0, 0, 0, 0, 0, 0, 0}), &t2) == canopen::Decode::bad_length);
  canopen::Heartbeat hb;
  CHECK(canopen::decode_heartbeat(frame(0x702, {}), &hb) == canopen::Decode::bad_length);
  CHECK(canopen::decode_heartbeat(frame(0x700, {5}), &hb) == canopen::Decode::wrong_id);
  canopen::Emcy e;
  CHECK(canopen::decode_emcy(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}), &e) == canopen::Decode::wrong_id);  // SYNC
  CHECK(canopen::decode_emcy(frame(0x082, {0x30, 0x81, 0x11}), &e) == canopen::Decode::bad_length);
  CHECK(canopen::decode_sync(frame(0x080, {1, 2})) == canopen::Decode::bad_length);
  std::uint8_t cs = 0, node = 0;
  CHECK(canopen::decode_nmt(frame(0x000, {1}), &cs, &node) == canopen::Decode::bad_length);
  CHECK(canopen::decode_nmt(frame(0x000, {1, 0x80}), &cs, &node) == canopen::Decode::bad_value);
  CanFrame untouched;
  untouched.id = 0x123;
  CHECK_FALSE(canopen::encode_rpdo2(0, 0, 1, &untouched));
  CHECK_FALSE(canopen::encode_rpdo2(128, 0, 1, &untouched));
  CHECK_FALSE(canopen::encode_heartbeat(0, 5, &untouched));
  CHECK_FALSE(canopen::encode_sdo_download(2, 0x6060, 0, 3, 5, &untouched));
  CHECK_FALSE(canopen::encode_sdo_download(2, 0x6060, 0, 3, 0, &untouched));
  CHECK_FALSE(canopen::encode_nmt(0x03, 2, &untouched));
  CHECK_FALSE(canopen::encode_nmt(canopen::kNmtStart, 128, &untouched));
  CHECK(untouched.id == 0x123);
  CHECK(canopen::encode_nmt(canopen::kNmtPreOperational, 0, &f));  // all nodes
  CHECK(text(f) == "000#8000");
  REQUIRE(canopen::encode_rpdo2(127, -1, -1000, &f));
  CHECK(text(f) == "37F#FFFFFFFF18FCFFFF");
  REQUIRE(canopen::encode_sdo_download(2, 0x2000, 1, 0xABCDEF, 3, &f));
  CHECK(text(f) == "602#27002001EFCDAB00");
}

TEST_CASE("CiA 402: statusword → state, and the controlword per state to Operation enabled") {
  using cia402::State;
  struct Row {
    std::uint16_t sw;
    State s;
  };
  const Row rows[] = {
      {0x0000, State::not_ready_to_switch_on}, {0x0020, State::not_ready_to_switch_on},
      {0x0040, State::switch_on_disabled},     {0x0060, State::switch_on_disabled},
      {0x0250, State::switch_on_disabled},     {0x0021, State::ready_to_switch_on},
      {0x0231, State::ready_to_switch_on},     {0x0023, State::switched_on},
      {0x0027, State::operation_enabled},      {0x0637, State::operation_enabled},
      {0x0007, State::quick_stop_active},      {0x0017, State::quick_stop_active},
      {0x000F, State::fault_reaction_active},  {0x002F, State::fault_reaction_active},
      {0x0008, State::fault},                  {0x0028, State::fault},
      {0x0218, State::fault},                  {0x0001, State::unknown},
  };
  for (const Row& r : rows) {
    CHECK_MESSAGE(cia402::decode_state(r.sw) == r.s, "statusword 0x" << std::hex << r.sw);
  }
  for (State s : {State::switch_on_disabled, State::ready_to_switch_on, State::switched_on,
                  State::operation_enabled, State::quick_stop_active, State::fault,
                  State::fault_reaction_active}) {
    CHECK(cia402::decode_state(cia402::statusword_of(s)) == s);
  }
  // The walk: fault → 0x80, then 0x00 if still in fault (edge), SOD → 0x06 → 0x07 → 0x0F.
  cia402::EnableStep e = cia402::enable_step(State::fault, cia402::kCwShutdown);
  CHECK((e.send && e.controlword == 0x0080 && !e.done));
  e = cia402::enable_step(State::fault, 0x0080);
  CHECK((e.send && e.controlword == 0x0000));
  e = cia402::enable_step(State::switch_on_disabled, 0x0080);
  CHECK((e.send && e.controlword == 0x0006));
  e = cia402::enable_step(State::ready_to_switch_on, 0x0006);
  CHECK((e.send && e.controlword == 0x0007));
  e = cia402::enable_step(State::switched_on, 0x0007);
  CHECK((e.send && e.controlword == 0x000F));
  e = cia402::enable_step(State::operation_enabled, 0x000F);
  CHECK((e.done && !e.send));
  e = cia402::enable_step(State::quick_stop_active, 0x0002);
  CHECK((e.send && e.controlword == 0x0000));
  CHECK_FALSE(cia402::enable_step(State::not_ready_to_switch_on, 0).send);
  CHECK_FALSE(cia402::enable_step(State::fault_reaction_active, 0).send);
  // Drive side: commands and transitions.
  using cia402::Command;
  CHECK(cia402::decode_command(0x0006) == Command::shutdown);
  CHECK(cia402::decode_command(0x0007) == Command::switch_on);
  CHECK(cia402::decode_command(0x000F) == Command::enable_operation);
  CHECK(cia402::decode_command(0x0002) == Command::quick_stop);
  CHECK(cia402::decode_command(0x0000) == Command::disable_voltage);
  CHECK(cia402::decode_command(0x0080) == Command::none);
  CHECK(cia402::transition(State::switch_on_disabled, Command::shutdown) == State::ready_to_switch_on);
  CHECK(cia402::transition(State::ready_to_switch_on, Command::switch_on) == State::switched_on);
  CHECK(cia402::transition(State::switched_on, Command::enable_operation) == State::operation_enabled);
  CHECK(cia402::transition(State::operation_enabled, Command::switch_on) == State::switched_on);  // disable operation
  CHECK(cia402::transition(State::operation_enabled, Command::shutdown) == State::ready_to_switch_on);
  CHECK(cia402::transition(State::operation_enabled, Command::quick_stop) == State::quick_stop_active);
  CHECK(cia402::transition(State::operation_enabled, Command::disable_voltage) == State::switch_on_disabled);
  CHECK(cia402::transition(State::quick_stop_active, Command::disable_voltage) == State::switch_on_disabled);
  CHECK(cia402::transition(State::switch_on_disabled, Command::enable_operation) == State::switch_on_disabled);
  CHECK(cia402::transition(State::ready_to_switch_on, Command::enable_operation) == State::ready_to_switch_on);
  CHECK(cia402::transition(State::fault, Command::shutdown) == State::fault);
}

TEST_CASE("SDO client: one write at a time, acks advance, aborts and time-outs are values") {
  LoopbackBus<2, 64> bus;
  Transport& host = bus.endpoint(0);
  auto& drive = bus.endpoint(1);
  SdoWriteList<4> list;
  REQUIRE(list.add(0x1017, 0, 100, 2));
  REQUIRE(list.add(0x6060, 0, 3, 1));
  REQUIRE(list.add(0x6007, 0, 3, 2));
  CHECK_FALSE(list.add(0x6007, 0, 3, 5));
  SdoClient<4> sdo(host, 50'000);
  REQUIRE(sdo.start(2, list, 0));
  CHECK(sdo.busy());
  CHECK(drive.pending() == 1);  // one outstanding request
  CanFrame rx;
  REQUIRE(drive.receive(&rx, 0) == RxStatus::frame);
  CHECK(text(rx) == "602#2B17100064000000");
  CanFrame ack;
  // A reply for another object is stale: ignored, counted.
  REQUIRE(canopen::encode_sdo_download_ack(2, 0x6060, 0, &ack));
  CHECK(sdo.on_frame(ack, 1000));
  CHECK(sdo.counters().stale_replies == 1);
  CHECK(drive.pending() == 0);
  REQUIRE(canopen::encode_sdo_download_ack(2, 0x1017, 0, &ack));
  CHECK(sdo.on_frame(ack, 1000));
  REQUIRE(drive.receive(&rx, 0) == RxStatus::frame);
  CHECK(text(rx) == "602#2F60600003000000");
  CHECK(sdo.result().step == 1);
  // Another node's reply is not ours.
  REQUIRE(canopen::encode_sdo_download_ack(3, 0x6060, 0, &ack));
  CHECK_FALSE(sdo.on_frame(ack, 1000));
  REQUIRE(canopen::encode_sdo_abort(2, 0x6060, 0, canopen::kSdoAbortValueRange, false, &ack));
  CHECK(sdo.on_frame(ack, 2000));
  CHECK(sdo.failed());
  CHECK(sdo.result().status == SdoStatus::aborted);
  CHECK(sdo.result().index == 0x6060);
  CHECK(sdo.result().sub == 0);
  CHECK(sdo.result().code == 0x06090030u);
  CHECK(sdo.result().step == 1);
  CHECK(drive.pending() == 0);  // the list stopped there

  // Time-out: reported with 0x05040000, and the client aborts the transfer on the bus.
  REQUIRE(sdo.start(2, list, 10'000));
  REQUIRE(drive.receive(&rx, 0) == RxStatus::frame);
  sdo.poll(60'000);
  CHECK(sdo.busy());
  sdo.poll(60'001);
  CHECK(sdo.result().status == SdoStatus::timed_out);
  CHECK(sdo.result().index == 0x1017);
  CHECK(sdo.result().code == canopen::kSdoAbortTimeout);
  REQUIRE(drive.receive(&rx, 0) == RxStatus::frame);
  CHECK(text(rx) == "602#8017100000000405");
  // A late ack is stale now.
  REQUIRE(canopen::encode_sdo_download_ack(2, 0x1017, 0, &ack));
  sdo.on_frame(ack, 70'000);
  CHECK(sdo.result().status == SdoStatus::timed_out);

  // The whole list acknowledged: done.
  REQUIRE(sdo.start(2, list, 100'000));
  for (int i = 0; i < 3; ++i) {
    REQUIRE(drive.receive(&rx, 0) == RxStatus::frame);
    canopen::Sdo req;
    REQUIRE(canopen::decode_sdo_request(rx, &req) == canopen::Decode::ok);
    REQUIRE(canopen::encode_sdo_download_ack(2, req.index, req.sub, &ack));
    sdo.on_frame(ack, 100'000 + i);
  }
  CHECK(sdo.done());
  CHECK(drive.pending() == 0);
  // Sending fails: tx_failed.
  drive.set_tx_blocked(false);
  bus.endpoint(0).set_tx_blocked(true);
  CHECK_FALSE(sdo.start(2, list, 200'000));
  CHECK(sdo.result().status == SdoStatus::tx_failed);
  CHECK_FALSE(sdo.start(0, list, 200'000));
}
