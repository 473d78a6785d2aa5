// fuzz target canopen_frames — the CANopen codec (canopen_codec.hpp), the CiA 402 state machine
// (cia402.hpp) and the Cia402Drive adapter with its CanopenMaster (cia402_drive.hpp) at the
// port's CAN input. The bytes choose the configuration (node ids, mode, scales, limits,
// heartbeat/SDO/arm timeouts, SYNC and master-heartbeat periods — absurd values included) and
// then a sequence of operations: arbitrary frames (any id, flags, length 0..255, data,
// timestamp); EMCY, TPDO1 (any statusword, or each CiA 402 state), TPDO2, heartbeat/boot-up
// frames of the drive's node; SDO replies to the outstanding start-up write (ack, abort, wrong
// sub, upload reply, any command specifier); a cooperative drive's TPDO1 that follows the last
// controlword along the CiA 402 transitions; poll / arm / command (any double) / disarm /
// latch_fault; time steps (small, large, jumps to INT64_MAX, times handed out backwards);
// transmit failures. Asserts:
//  * every decoder returns ok or the error its contract names (bad_frame unless classic
//    standard data; wrong_id; bad_length; bad_value for an SDO command specifier or NMT field
//    the message cannot carry), leaves its output untouched on error, and what it accepts
//    re-encodes to the same frame (bytes the message ignores aside);
//  * the CiA 402 functions: decode_state depends on bits 0-3, 5, 6 only and inverts
//    statusword_of; transition() follows the CiA 402 table (transitions 2-12; 16 may stay);
//    enable_step() sends nothing from not-ready / fault-reaction / unknown, enable operation
//    only from switched on, and otherwise a controlword that moves the state forward;
//  * every frame the adapter and master send is valid and one of: NMT pre-op/start of its
//    node, SYNC and the master heartbeat (from poll only, at most one each), expedited SDO
//    downloads equal to the start-up write outstanding, after a clean stop (disarm() while
//    arming or armed) the consumer clear 0x1016:01 = 0, a client's time-out abort, RPDO1
//    with the configured mode, RPDO2 with a target within max_vel_units that is non-zero only
//    as command(v) while armed (then round(v·scale)); enable operation only in answer to a
//    TPDO1 saying switched on while enabling; fault reset only to a TPDO1 saying fault;
//  * states: `armed` only from enabling on a TPDO1 saying operation enabled in the configured
//    mode, with every start-up write acknowledged; `arming` only by arm(); a latched fault
//    stays until arm() (bits only grow) and meanwhile only disarm() and the master's cyclic
//    frames go out; entering a fault sends zero, quick stop, NMT pre-op; phases match states;
//  * after poll() with monotonic time: arming ⇒ within arm_timeout_us of arm(); a busy SDO
//    write is younger than sdo_timeout_us; armed ⇒ a heartbeat within heartbeat_timeout_us;
//  * feedback finite for a configured drive; every counter only grows.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "can_support.hpp"
#include "fuzz_support.hpp"
#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/sdo_client.hpp"

namespace {

using namespace roam::port;
namespace co = roam::port::canopen;
namespace ds = roam::port::cia402;
using roam_fuzz::ByteReader;
using roam_fuzz::hex;

// ---- codec -----------------------------------------------------------------------------------

co::Decode expected(const CanFrame& f, std::uint32_t base, int len) {
  if (!is_classic_standard_data(f)) return co::Decode::bad_frame;
  if (!(f.id > base && f.id <= base + co::kMaxNodeId)) return co::Decode::wrong_id;
  if (f.len != len) return co::Decode::bad_length;
  return co::Decode::ok;
}

void kind(co::Decode got, co::Decode want, const CanFrame& f, const char* what) {
  ROAM_FUZZ_CHECK(got == want, std::string(what) + ": decode result " + std::to_string(int(got)) +
                                   ", expected " + std::to_string(int(want)) + " for " + hex(f));
}

void same_bytes(const CanFrame& g, const CanFrame& f, int from, int to, const char* what) {
  ROAM_FUZZ_CHECK(g.id == f.id && g.len == f.len && is_valid(g), std::string(what) + ": re-encoded header differs: " + hex(g) + " vs " + hex(f));
  for (int i = from; i < to; ++i) {
    ROAM_FUZZ_CHECK(g.data[i] == f.data[i], std::string(what) + ": re-encoded " + hex(g) + " differs from " + hex(f));
  }
}

bool nmt_command(std::uint8_t cs) {
  return cs == co::kNmtStart || cs == co::kNmtStop || cs == co::kNmtPreOperational ||
         cs == co::kNmtResetNode || cs == co::kNmtResetCommunication;
}

void check_decoders(const CanFrame& f) {
  const bool classic = is_classic_standard_data(f);
  {
    std::uint8_t cs = 0xEE, node = 0xEE;
    const co::Decode d = co::decode_nmt(f, &cs, &node);
    co::Decode want = !classic ? co::Decode::bad_frame
                      : f.id != co::kCobNmt ? co::Decode::wrong_id
                      : f.len != 2 ? co::Decode::bad_length
                      : (f.data[1] > co::kMaxNodeId || !nmt_command(f.data[0])) ? co::Decode::bad_value
                      : co::Decode::ok;
    kind(d, want, f, "decode_nmt");
    if (d == co::Decode::ok) {
      CanFrame g;
      ROAM_FUZZ_CHECK(co::encode_nmt(cs, node, &g), "NMT accepted but does not re-encode: " + hex(f));
      same_bytes(g, f, 0, 2, "nmt");
    } else {
      ROAM_FUZZ_CHECK(cs == 0xEE && node == 0xEE, "NMT written on error");
    }
  }
  {
    const co::Decode d = co::decode_sync(f);
    kind(d, !classic ? co::Decode::bad_frame : f.id != co::kCobSync ? co::Decode::wrong_id
            : f.len > 1 ? co::Decode::bad_length : co::Decode::ok, f, "decode_sync");
  }
  {
    co::Heartbeat hb;
    hb.node_id = 0xEE;
    const co::Decode d = co::decode_heartbeat(f, &hb);
    kind(d, expected(f, co::kCobHeartbeat, 1), f, "decode_heartbeat");
    if (d == co::Decode::ok) {
      ROAM_FUZZ_CHECK(hb.node_id == f.id - co::kCobHeartbeat && hb.state == (f.data[0] & 0x7F), "heartbeat fields");
      CanFrame g;
      ROAM_FUZZ_CHECK(co::encode_heartbeat(hb.node_id, hb.state, &g), "heartbeat does not re-encode");
      ROAM_FUZZ_CHECK(g.id == f.id && g.len == 1 && g.data[0] == (f.data[0] & 0x7F), "heartbeat re-encoded differs");
    } else {
      ROAM_FUZZ_CHECK(hb.node_id == 0xEE, "heartbeat written on error");
    }
  }
  {
    co::Emcy e;
    e.node_id = 0xEE;
    const co::Decode d = co::decode_emcy(f, &e);
    kind(d, expected(f, co::kCobEmcy, 8), f, "decode_emcy");
    if (d == co::Decode::ok) {
      CanFrame g;
      ROAM_FUZZ_CHECK(co::encode_emcy(e.node_id, e, &g), "EMCY does not re-encode");
      same_bytes(g, f, 0, 8, "emcy");
    } else {
      ROAM_FUZZ_CHECK(e.node_id == 0xEE, "EMCY written on error");
    }
  }
  const std::uint8_t cs = f.data[0];
  {
    co::Sdo s;
    s.node_id = 0xEE;
    const co::Decode d = co::decode_sdo_response(f, &s);
    co::Decode want = expected(f, co::kCobSdoTx, 8);
    const bool upload = (cs & 0xE0) == 0x40 && (cs & 0x10) == 0 && (cs & 0x02) != 0;  // scs 2, expedited
    if (want == co::Decode::ok && !(cs == 0x60 || cs == 0x80 || upload)) want = co::Decode::bad_value;
    kind(d, want, f, "decode_sdo_response");
    if (d == co::Decode::ok) {
      CanFrame g;
      ROAM_FUZZ_CHECK(s.node_id == f.id - co::kCobSdoTx && s.index == roam_fuzz::get_u16(f.data + 1) && s.sub == f.data[3],
                      "SDO response fields");
      if (s.kind == co::SdoKind::download_ack) {
        ROAM_FUZZ_CHECK(cs == 0x60 && s.value == 0, "SDO ack fields");
        ROAM_FUZZ_CHECK(co::encode_sdo_download_ack(s.node_id, s.index, s.sub, &g), "ack does not re-encode");
        same_bytes(g, f, 0, 4, "sdo ack");
      } else if (s.kind == co::SdoKind::abort) {
        ROAM_FUZZ_CHECK(cs == 0x80 && s.value == roam_fuzz::get_u32(f.data + 4), "SDO abort fields");
        ROAM_FUZZ_CHECK(co::encode_sdo_abort(s.node_id, s.index, s.sub, s.value, false, &g), "abort does not re-encode");
        same_bytes(g, f, 0, 8, "sdo abort");
      } else {
        ROAM_FUZZ_CHECK(s.kind == co::SdoKind::upload_reply && upload, "SDO response kind");
        const int size = (cs & 1) ? 4 - ((cs >> 2) & 3) : 4;
        ROAM_FUZZ_CHECK(s.size == size, "SDO upload size");
        ROAM_FUZZ_CHECK(size == 4 || (s.value >> (8 * size)) == 0, "SDO upload value wider than its size");
        ROAM_FUZZ_CHECK(co::encode_sdo_upload_reply(s.node_id, s.index, s.sub, s.value, s.size, &g),
                        "upload reply does not re-encode");
        same_bytes(g, f, 1, 4 + size, "sdo upload reply");
        ROAM_FUZZ_CHECK(g.data[0] == ((cs & 1) ? cs : 0x43), "upload reply command specifier");
      }
    } else {
      ROAM_FUZZ_CHECK(s.node_id == 0xEE, "SDO response written on error");
    }
  }
  {
    co::Sdo s;
    s.node_id = 0xEE;
    const co::Decode d = co::decode_sdo_request(f, &s);
    co::Decode want = expected(f, co::kCobSdoRx, 8);
    const bool download = (cs & 0xF0) == 0x20 && (cs & 0x02) != 0;  // ccs 1, expedited
    if (want == co::Decode::ok && !(cs == 0x40 || cs == 0x80 || download)) want = co::Decode::bad_value;
    kind(d, want, f, "decode_sdo_request");
    if (d == co::Decode::ok) {
      CanFrame g;
      if (s.kind == co::SdoKind::download) {
        const int size = (cs & 1) ? 4 - ((cs >> 2) & 3) : 4;
        ROAM_FUZZ_CHECK(download && s.size == size && (size == 4 || (s.value >> (8 * size)) == 0), "SDO download fields");
        ROAM_FUZZ_CHECK(co::encode_sdo_download(s.node_id, s.index, s.sub, s.value, s.size, &g), "download does not re-encode");
        same_bytes(g, f, 1, 4 + size, "sdo download");
      } else if (s.kind == co::SdoKind::upload) {
        ROAM_FUZZ_CHECK(cs == 0x40, "SDO upload request");
        ROAM_FUZZ_CHECK(co::encode_sdo_upload_request(s.node_id, s.index, s.sub, &g), "upload request does not re-encode");
        same_bytes(g, f, 0, 4, "sdo upload request");
      } else {
        ROAM_FUZZ_CHECK(s.kind == co::SdoKind::abort && cs == 0x80, "SDO request kind");
        ROAM_FUZZ_CHECK(co::encode_sdo_abort(s.node_id, s.index, s.sub, s.value, true, &g), "abort does not re-encode");
        same_bytes(g, f, 0, 8, "sdo abort request");
      }
    } else {
      ROAM_FUZZ_CHECK(s.node_id == 0xEE, "SDO request written on error");
    }
  }
  {
    co::Rpdo1 p;
    p.node_id = 0xEE;
    const co::Decode d = co::decode_rpdo1(f, &p);
    kind(d, expected(f, co::kCobRpdo1, 3), f, "decode_rpdo1");
    CanFrame g;
    if (d == co::Decode::ok) {
      ROAM_FUZZ_CHECK(co::encode_rpdo1(p.node_id, p.controlword, p.mode, &g), "RPDO1 does not re-encode");
      same_bytes(g, f, 0, 3, "rpdo1");
    } else {
      ROAM_FUZZ_CHECK(p.node_id == 0xEE, "RPDO1 written on error");
    }
  }
  {
    co::Rpdo2 p;
    p.node_id = 0xEE;
    const co::Decode d = co::decode_rpdo2(f, &p);
    kind(d, expected(f, co::kCobRpdo2, 8), f, "decode_rpdo2");
    CanFrame g;
    if (d == co::Decode::ok) {
      ROAM_FUZZ_CHECK(co::encode_rpdo2(p.node_id, p.target_position, p.target_velocity, &g), "RPDO2 does not re-encode");
      same_bytes(g, f, 0, 8, "rpdo2");
    } else {
      ROAM_FUZZ_CHECK(p.node_id == 0xEE, "RPDO2 written on error");
    }
  }
  {
    co::Tpdo1 p;
    p.node_id = 0xEE;
    const co::Decode d = co::decode_tpdo1(f, &p);
    kind(d, expected(f, co::kCobTpdo1, 3), f, "decode_tpdo1");
    CanFrame g;
    if (d == co::Decode::ok) {
      ROAM_FUZZ_CHECK(co::encode_tpdo1(p.node_id, p.statusword, p.mode_display, &g), "TPDO1 does not re-encode");
      same_bytes(g, f, 0, 3, "tpdo1");
    } else {
      ROAM_FUZZ_CHECK(p.node_id == 0xEE, "TPDO1 written on error");
    }
  }
  {
    co::Tpdo2 p;
    p.node_id = 0xEE;
    const co::Decode d = co::decode_tpdo2(f, &p);
    kind(d, expected(f, co::kCobTpdo2, 8), f, "decode_tpdo2");
    CanFrame g;
    if (d == co::Decode::ok) {
      ROAM_FUZZ_CHECK(co::encode_tpdo2(p.node_id, p.position_actual, p.velocity_actual, &g), "TPDO2 does not re-encode");
      same_bytes(g, f, 0, 8, "tpdo2");
    } else {
      ROAM_FUZZ_CHECK(p.node_id == 0xEE, "TPDO2 written on error");
    }
  }
}

// ---- CiA 402 ---------------------------------------------------------------------------------

/// CiA 402's device control table, written out: the state a command leads to (2-12), or the
/// same state where the command does nothing.
ds::State allowed(ds::State s, ds::Command c) {
  using S = ds::State;
  using C = ds::Command;
  switch (s) {
    case S::switch_on_disabled:
      return c == C::shutdown ? S::ready_to_switch_on : s;  // 2
    case S::ready_to_switch_on:
      if (c == C::switch_on) return S::switched_on;                               // 3
      if (c == C::disable_voltage || c == C::quick_stop) return S::switch_on_disabled;  // 7
      return s;
    case S::switched_on:
      if (c == C::enable_operation) return S::operation_enabled;                  // 4
      if (c == C::shutdown) return S::ready_to_switch_on;                         // 6
      if (c == C::disable_voltage || c == C::quick_stop) return S::switch_on_disabled;  // 10
      return s;
    case S::operation_enabled:
      if (c == C::switch_on) return S::switched_on;            // 5 (disable operation)
      if (c == C::shutdown) return S::ready_to_switch_on;      // 8
      if (c == C::disable_voltage) return S::switch_on_disabled;  // 9
      if (c == C::quick_stop) return S::quick_stop_active;     // 11
      return s;
    case S::quick_stop_active:
      return c == C::disable_voltage ? S::switch_on_disabled : s;  // 12 (16 not implemented)
    default:
      return s;  // not ready, fault reaction, fault: no device-control command applies
  }
}

void check_cia402(std::uint16_t sw, std::uint16_t cw) {
  const ds::State s = ds::decode_state(sw);
  ROAM_FUZZ_CHECK(s == ds::decode_state(std::uint16_t(sw & 0x6F)), "decode_state depends on bits outside 0x6F");
  if (s != ds::State::unknown) {
    ROAM_FUZZ_CHECK(ds::decode_state(ds::statusword_of(s)) == s, "statusword_of does not decode back");
    ROAM_FUZZ_CHECK(ds::decode_state(std::uint16_t(ds::statusword_of(s) | (sw & 0xFF90))) == s,
                    "statusword_of plus the other bits decodes differently");
  }
  const ds::Command c = ds::decode_command(cw);
  if (cw & ds::kCwFaultResetBit) ROAM_FUZZ_CHECK(c == ds::Command::none, "a fault-reset controlword is also a command");
  if (c == ds::Command::enable_operation) ROAM_FUZZ_CHECK((cw & 0x0F) == 0x0F, "enable operation without bits 0-3");
  ROAM_FUZZ_CHECK(ds::decode_command(std::uint16_t(cw & 0x8F)) == c, "decode_command depends on bits outside 0x8F");
  for (int i = 0; i <= int(ds::State::unknown); ++i) {
    const ds::State from = ds::State(i);
    const ds::State to = ds::transition(from, c);
    const ds::State want = allowed(from, c);
    const bool sixteen = from == ds::State::quick_stop_active && c == ds::Command::enable_operation;
    ROAM_FUZZ_CHECK(to == want || (sixteen && to == from),
                    std::string("transition(") + ds::state_name(from) + ", cw " + std::to_string(cw) + ") = " +
                        ds::state_name(to) + ", CiA 402 says " + ds::state_name(want));
  }
  const ds::EnableStep e = ds::enable_step(s, cw);
  ROAM_FUZZ_CHECK(e.done == (s == ds::State::operation_enabled), "enable_step: done");
  if (s == ds::State::not_ready_to_switch_on || s == ds::State::fault_reaction_active || s == ds::State::unknown ||
      s == ds::State::operation_enabled) {
    ROAM_FUZZ_CHECK(!e.send, std::string("enable_step sends in ") + ds::state_name(s));
  } else {
    ROAM_FUZZ_CHECK(e.send, std::string("enable_step sends nothing in ") + ds::state_name(s));
  }
  if (e.send) {
    const ds::Command next = ds::decode_command(e.controlword);
    if (next == ds::Command::enable_operation) {
      ROAM_FUZZ_CHECK(s == ds::State::switched_on, std::string("enable operation from ") + ds::state_name(s));
    }
    if (s == ds::State::fault) {
      ROAM_FUZZ_CHECK(e.controlword == ((cw & 0x80) ? 0x0000 : 0x0080), "fault reset: not the alternating edge");
    } else {
      ROAM_FUZZ_CHECK(ds::transition(s, next) != s, std::string("enable_step's controlword does not move ") + ds::state_name(s));
      ROAM_FUZZ_CHECK(!(e.controlword & ds::kCwHaltBit), "enable_step sets halt");
    }
  }
}

// ---- the adapter -----------------------------------------------------------------------------

enum class Op : std::uint8_t { frame, emcy, tpdo1, tpdo2, heartbeat, sdo_reply, coop, poll, arm, command, disarm, latch, time, tx, count };
const char* op_name(Op op) {
  static const char* names[] = {"frame", "emcy", "tpdo1", "tpdo2", "heartbeat", "sdo_reply", "coop_tpdo1",
                                "poll", "arm", "command", "disarm", "latch_fault", "time", "tx"};
  return names[int(op)];
}

std::int64_t any_timeout(ByteReader& in, std::int64_t usual) {
  const std::uint8_t t = in.byte();
  switch (t % 6u) {
    case 0: return usual;
    case 1: return 1'000'000;
    case 2: return std::int64_t(in.raw<std::uint16_t>()) * 100;
    case 3: return in.raw<std::int64_t>();  // negative and huge included
    case 4: return 0;
    default: return 100'000;
  }
}

double any_scale(ByteReader& in) {
  static const double scales[] = {4096.0, 1.0, -4096.0, 1e-3, 1e6, 0.0};
  const std::uint8_t t = in.byte();
  return t < 200 ? scales[t % 6] : in.number();
}

double any_max(ByteReader& in) {
  static const double maxima[] = {2147483647.0, 1e4, 1e9, 0.5};
  const std::uint8_t t = in.byte();
  return t < 200 ? maxima[t % 4] : in.number();
}

void run(ByteReader& in) {
  LoopbackBus<2, 64> bus;
  auto& sniffer = bus.endpoint(1);
  const std::uint8_t b0 = in.byte(), b1 = in.byte();
  CanopenMasterConfig mc;
  if (b0 & 1u) mc.node_id = in.byte();
  if (b0 & 2u) {
    const std::uint8_t t = in.byte();
    mc.sync_period_us = t % 4 == 0 ? 1000 : t % 4 == 1 ? 10'000 : t % 4 == 2 ? in.raw<std::int64_t>() : 0;
  }
  if (b0 & 4u) mc.heartbeat_period_us = any_timeout(in, 100'000);
  Cia402DriveConfig c;
  c.node_id = (b0 & 8u) ? in.byte() : std::uint8_t(1 + in.byte() % co::kMaxNodeId);
  c.mode = (b0 & 16u) ? std::int8_t(in.byte()) : ((b1 & 1u) ? ds::kModeCyclicSyncVelocity : ds::kModeProfileVelocity);
  if (b0 & 32u) {
    c.counts_per_turn = any_scale(in);
    c.vel_units_per_turn_per_s = any_scale(in);
    c.max_vel_units = any_max(in);
  }
  if (b0 & 64u) {
    c.producer_heartbeat_ms = in.raw<std::uint16_t>();
    c.master_heartbeat_timeout_ms = in.raw<std::uint16_t>();
    c.rpdo_timeout_ms = in.raw<std::uint16_t>();
    c.abort_connection_option = in.raw<std::int16_t>();
  }
  if (b0 & 128u) {
    c.heartbeat_timeout_us = any_timeout(in, 250'000);
    c.sdo_timeout_us = any_timeout(in, 100'000);
    c.arm_timeout_us = any_timeout(in, 2'000'000);
  }
  c.map_pdos = !(b1 & 2u);
  roam_fuzz::FuzzTime time((b1 & 4u) ? std::int64_t(in.raw<std::uint32_t>()) : 1'000'000);

  CanopenMaster master(bus.endpoint(0), mc);
  Cia402Drive drive(bus.endpoint(0), master, c);
  const std::uint8_t n = c.node_id;
  roam_fuzz::TxFaults tx_faults;
  std::int64_t arm_time = 0, sdo_sent_time = 0;
  // The cooperative drive: its CiA 402 state and the controlwords it has seen.
  ds::State sim = ds::State::switch_on_disabled;
  std::uint16_t last_cw = 0, prev_cw = 0;
  bool cw_unseen = true;

  int ops = 0;
  while (!in.empty() && ops++ < 400) {
    const Op op = Op(in.byte() % std::uint8_t(Op::count));
    const std::int64_t now = time.now();
    const DriveFeedback before = drive.feedback(now);
    const Cia402Drive::Phase phase_before = drive.phase();
    const DriveCounters counters = drive.counters();
    const SdoCounters sdo_counters = drive.sdo().counters();
    const CanopenMasterCounters master_counters = master.counters();
    const std::uint64_t emcys = drive.emcy_count(), boot_ups = drive.boot_ups();
    double commanded = 0.0;
    bool tpdo1_op = false;
    ds::State tpdo1_state = ds::State::unknown;
    std::int8_t tpdo1_mode = 0;
    CanFrame f;
    bool frame_op = true;
    switch (op) {
      case Op::frame:
        f = roam_fuzz::any_frame(in, now);
        break;
      case Op::emcy: {
        f = roam_fuzz::data_frame(co::kCobEmcy + n, 8);
        const std::uint8_t b = in.byte();
        roam_fuzz::put_u16(f.data, (b & 1u) ? in.raw<std::uint16_t>() : co::kEmcyNoError);
        f.data[2] = in.byte();
        break;
      }
      case Op::tpdo1: {
        f = roam_fuzz::data_frame(co::kCobTpdo1 + n, 3);
        const std::uint8_t b = in.byte();
        const std::uint16_t sw = (b & 1u) ? in.raw<std::uint16_t>()
                                          : std::uint16_t(ds::statusword_of(ds::State((b >> 1) % 9)) | ds::kSwVoltageEnabled);
        roam_fuzz::put_u16(f.data, sw);
        f.data[2] = (b & 0x80u) ? in.byte() : std::uint8_t(c.mode);
        break;
      }
      case Op::tpdo2:
        f = roam_fuzz::data_frame(co::kCobTpdo2 + n, 8);
        for (int i = 0; i < 8; ++i) f.data[i] = in.byte();
        f.timestamp_us = roam_fuzz::stamp(in, in.byte(), now);
        break;
      case Op::heartbeat: {
        f = roam_fuzz::data_frame(co::kCobHeartbeat + n, 1);
        const std::uint8_t b = in.byte();
        static const std::uint8_t states[] = {co::kNmtOperational, co::kNmtBootUp, co::kNmtPreOp, co::kNmtStopped};
        f.data[0] = (b & 4u) ? in.byte() : states[b & 3u];
        f.timestamp_us = roam_fuzz::stamp(in, b >> 3, now);
        break;
      }
      case Op::sdo_reply: {
        // A reply to the write outstanding (as far as config_result() tells), or close to it.
        const SdoResult& r = drive.config_result();
        f = roam_fuzz::data_frame(co::kCobSdoTx + n, 8);
        const std::uint8_t b = in.byte();
        std::uint16_t index = r.index;
        std::uint8_t sub = r.sub;
        std::uint8_t cs = 0x60;
        switch (b % 8u) {
          case 0: case 1: case 2: break;                        // the ack
          case 3: cs = 0x80; roam_fuzz::put_u32(f.data + 4, in.raw<std::uint32_t>()); break;  // abort
          case 4: sub = std::uint8_t(sub + 1 + in.byte() % 255); break;    // ack, wrong sub
          case 5: index = std::uint16_t(index ^ (1u + in.raw<std::uint16_t>() % 0xFFFFu)); break;  // wrong index
          case 6: cs = 0x4F; f.data[4] = in.byte(); break;      // upload reply
          default: cs = in.byte(); for (int i = 4; i < 8; ++i) f.data[i] = in.byte(); break;  // any cs (segmented, toggles)
        }
        f.data[0] = cs;
        roam_fuzz::put_u16(f.data + 1, index);
        f.data[3] = sub;
        break;
      }
      case Op::coop: {
        // The drive acts on the last controlword (fault reset on the rising edge of bit 7).
        if (!cw_unseen) {
          if (sim == ds::State::fault && (last_cw & 0x80) && !(prev_cw & 0x80)) {
            sim = ds::State::switch_on_disabled;
          } else {
            sim = ds::transition(sim, ds::decode_command(last_cw));
          }
          cw_unseen = true;
        }
        const std::uint8_t b = in.byte();
        if (b & 1u) sim = ds::State((b >> 1) % 8);  // a drive that moves by itself (fault, ...)
        f = roam_fuzz::data_frame(co::kCobTpdo1 + n, 3);
        roam_fuzz::put_u16(f.data, std::uint16_t(ds::statusword_of(sim) | ds::kSwVoltageEnabled));
        f.data[2] = std::uint8_t(c.mode);
        break;
      }
      default:
        frame_op = false;
        break;
    }
    if (frame_op) {
      check_decoders(f);
      check_cia402(roam_fuzz::get_u16(f.data), roam_fuzz::get_u16(f.data + 3));
      co::Tpdo1 p;
      if (!(f.flags & kFlagExtended) && co::decode_tpdo1(f, &p) == co::Decode::ok && p.node_id == n) {
        tpdo1_op = true;
        tpdo1_state = ds::decode_state(p.statusword);
        tpdo1_mode = p.mode_display;
      }
      const bool mine = !(f.flags & kFlagExtended) && f.id <= kCanStandardIdMask &&
                        (f.id == co::kCobEmcy + n || f.id == co::kCobTpdo1 + n || f.id == co::kCobTpdo2 + n ||
                         f.id == co::kCobSdoTx + n || f.id == co::kCobHeartbeat + n);
      ROAM_FUZZ_CHECK(drive.on_frame(f, now) == mine, "on_frame: consumed " + hex(f));
    }
    switch (op) {
      case Op::poll: drive.poll(now); break;
      case Op::arm: drive.arm(now); arm_time = now; break;
      case Op::command: commanded = in.number(); drive.command(commanded, now); break;
      case Op::disarm: drive.disarm(now); break;
      case Op::latch: {
        std::uint32_t bits = in.raw<std::uint16_t>() & 0x1FFu;
        drive.latch_fault(bits ? bits : kDriveFaultBusOff, now);
        break;
      }
      case Op::time: time.op(in); break;
      case Op::tx:
        tx_faults.apply(in.byte(), bus);
        break;
      default: break;
    }

    const DriveFeedback after = drive.feedback(time.now());
    const Cia402Drive::Phase phase = drive.phase();
    const std::vector<CanFrame> tx = roam_fuzz::capture(sniffer);
    const auto ctx = [&] { return std::string("op ") + std::to_string(ops) + " " + op_name(op) + " (" +
                            drive_state_name(before.state) + " -> " + drive_state_name(after.state) + ")"; };
#ifdef ROAM_FUZZ_TRACE
    // Triage: build with -DROAM_FUZZ_TRACE to see every operation and what it sent.
    std::fprintf(stderr, "%s\n", ctx().c_str());
    for (const CanFrame& g : tx) std::fprintf(stderr, "  tx %s\n", hex(g).c_str());
#endif
    const bool entered_fault = after.state == DriveState::fault && (before.state != DriveState::fault || op == Op::arm);
    const bool node_ok = co::valid_node(n);
    const bool tx_ok = tx_faults.works();

    // What went out.
    int syncs = 0, master_hbs = 0, downloads = 0, clears = 0;
    for (const CanFrame& g : tx) {
      const auto where = [&] { return ctx() + ": sent " + hex(g); };
      ROAM_FUZZ_CHECK(is_valid(g) && is_classic_standard_data(g), where() + ": invalid frame");
      if (g.id == co::kCobNmt) {
        ROAM_FUZZ_CHECK(g.len == 2 && g.data[1] == n, where() + ": NMT not for the drive's node");
        ROAM_FUZZ_CHECK(g.data[0] == co::kNmtPreOperational || g.data[0] == co::kNmtStart, where() + ": NMT command");
        if (g.data[0] == co::kNmtStart) {
          ROAM_FUZZ_CHECK((op == Op::poll || op == Op::sdo_reply || op == Op::frame) &&
                              phase_before == Cia402Drive::Phase::configuring && drive.config_result().status == SdoStatus::done,
                          where() + ": NMT start before the configuration is written");
        }
      } else if (g.id == co::kCobSync) {
        ROAM_FUZZ_CHECK(g.len == 0 && op == Op::poll, where() + ": SYNC outside poll()");
        ++syncs;
      } else if (g.id == co::kCobHeartbeat + mc.node_id) {
        ROAM_FUZZ_CHECK(g.len == 1 && g.data[0] == co::kNmtOperational && op == Op::poll, where() + ": master heartbeat");
        ++master_hbs;
      } else if (g.id == co::kCobSdoRx + n) {
        co::Sdo s;
        ROAM_FUZZ_CHECK(co::decode_sdo_request(g, &s) == co::Decode::ok, where() + ": undecodable SDO request");
        const SdoResult& r = drive.config_result();
        const SdoResult& cr = drive.consumer_clear_result();
        const bool clear = s.index == 0x1016 && s.sub == 1;  // the clean stop's consumer clear
        if (s.kind == co::SdoKind::download && clear && after.state == DriveState::disarmed) {
          ++clears;
          ROAM_FUZZ_CHECK(s.size == 4 && s.value == 0 && c.master_heartbeat_timeout_ms != 0,
                          where() + ": the consumer clear is not 0x1016:01 = 0");
          ROAM_FUZZ_CHECK(before.state == DriveState::arming || before.state == DriveState::armed ||
                              before.state == DriveState::disarmed,
                          where() + ": the consumer cleared after a fault's stop");
        } else if (s.kind == co::SdoKind::download) {
          ++downloads;
          ROAM_FUZZ_CHECK(r.step >= 0 && r.step < drive.startup_writes().size(), where() + ": SDO step out of range");
          const SdoWrite& w = drive.startup_writes()[r.step];
          ROAM_FUZZ_CHECK(s.index == w.index && s.sub == w.sub && s.size == w.size && s.value == w.value,
                          where() + ": SDO download is not the outstanding start-up write");
        } else {
          const bool config_timeout = r.status == SdoStatus::timed_out && s.index == r.index && s.sub == r.sub;
          const bool clear_timeout = cr.status == SdoStatus::timed_out && clear;
          ROAM_FUZZ_CHECK(s.kind == co::SdoKind::abort && s.value == co::kSdoAbortTimeout && op == Op::poll &&
                              (config_timeout || clear_timeout),
                          where() + ": an SDO abort other than a client's time-out");
        }
      } else if (g.id == co::kCobRpdo1 + n) {
        ROAM_FUZZ_CHECK(g.len == 3 && std::int8_t(g.data[2]) == c.mode, where() + ": RPDO1 mode");
        const std::uint16_t cw = roam_fuzz::get_u16(g.data);
        ROAM_FUZZ_CHECK(cw == 0x0000 || cw == 0x0002 || cw == 0x0006 || cw == 0x0007 || cw == 0x000F || cw == 0x0080,
                        where() + ": controlword");
        if (cw == ds::kCwEnableOperation) {
          ROAM_FUZZ_CHECK(tpdo1_op && tpdo1_state == ds::State::switched_on && before.state == DriveState::arming &&
                              phase_before == Cia402Drive::Phase::enabling,
                          where() + ": enable operation not in answer to 'switched on' while enabling");
        }
        if (cw == ds::kCwFaultReset) {
          ROAM_FUZZ_CHECK(tpdo1_op && tpdo1_state == ds::State::fault, where() + ": fault reset not in answer to 'fault'");
        }
        if (cw == ds::kCwQuickStop) ROAM_FUZZ_CHECK(entered_fault, where() + ": quick stop without a fault");
        prev_cw = last_cw;
        last_cw = cw;
        cw_unseen = false;
      } else if (g.id == co::kCobRpdo2 + n) {
        co::Rpdo2 p;
        ROAM_FUZZ_CHECK(co::decode_rpdo2(g, &p) == co::Decode::ok && p.target_position == 0, where() + ": RPDO2");
        ROAM_FUZZ_CHECK(p.target_velocity == 0 || std::fabs(double(p.target_velocity)) <= c.max_vel_units + 0.5,
                        where() + ": target beyond max_vel_units");
        if (p.target_velocity != 0) {
          ROAM_FUZZ_CHECK(op == Op::command && before.state == DriveState::armed, where() + ": non-zero target while not armed");
          ROAM_FUZZ_CHECK(double(p.target_velocity) == std::round(commanded * c.vel_units_per_turn_per_s),
                          where() + ": target is not the commanded velocity");
        }
      } else {
        ROAM_FUZZ_CHECK(false, where() + ": unexpected frame");
      }
    }
    ROAM_FUZZ_CHECK(syncs <= 1 && master_hbs <= 1, ctx() + ": more than one SYNC or master heartbeat");
    ROAM_FUZZ_CHECK(downloads <= 1 && clears <= 1, ctx() + ": more than one SDO request at a time");
    if (downloads == 1) sdo_sent_time = now;

    // States and phases.
    if (before.state == DriveState::fault && op != Op::arm) {
      ROAM_FUZZ_CHECK(after.state == DriveState::fault, ctx() + ": a latched fault was left without arm()");
      ROAM_FUZZ_CHECK((after.faults & before.faults) == before.faults, ctx() + ": latched fault bits were cleared");
      if (op != Op::disarm) ROAM_FUZZ_CHECK(tx.size() == std::size_t(syncs + master_hbs), ctx() + ": drive frames while in fault");
    }
    if (after.state == DriveState::armed && before.state != DriveState::armed) {
      ROAM_FUZZ_CHECK(before.state == DriveState::arming && phase_before == Cia402Drive::Phase::enabling && tpdo1_op &&
                          tpdo1_state == ds::State::operation_enabled && tpdo1_mode == c.mode,
                      ctx() + ": armed without 'operation enabled' in the configured mode while enabling");
      ROAM_FUZZ_CHECK(drive.config_result().status == SdoStatus::done &&
                          drive.sdo().counters().acks >= std::uint64_t(drive.startup_writes().size()),
                      ctx() + ": armed before the start-up writes were acknowledged");
    }
    if (after.state == DriveState::arming && before.state != DriveState::arming) {
      ROAM_FUZZ_CHECK(op == Op::arm, ctx() + ": arming not by arm()");
    }
    if (after.state == DriveState::disarmed && before.state != DriveState::disarmed) {
      ROAM_FUZZ_CHECK(op == Op::disarm, ctx() + ": disarmed not by disarm()");
    }
    ROAM_FUZZ_CHECK((after.state == DriveState::fault) == (after.faults != 0), ctx() + ": fault bits and state disagree");
    switch (after.state) {
      case DriveState::armed:
        ROAM_FUZZ_CHECK(phase == Cia402Drive::Phase::running, ctx() + ": armed but not running");
        break;
      case DriveState::arming:
        ROAM_FUZZ_CHECK(phase == Cia402Drive::Phase::configuring || phase == Cia402Drive::Phase::enabling,
                        ctx() + ": arming in phase " + std::to_string(int(phase)));
        break;
      default:
        ROAM_FUZZ_CHECK(phase == Cia402Drive::Phase::idle, ctx() + ": phase not idle while " + drive_state_name(after.state));
        ROAM_FUZZ_CHECK(!drive.sdo().busy(), ctx() + ": SDO client still busy while " + drive_state_name(after.state));
    }
    if (entered_fault && tx_ok && node_ok && drive.configured()) {
      ROAM_FUZZ_CHECK(tx.size() >= 3, ctx() + ": fault latched without the safe stop");
      const CanFrame& z = tx[tx.size() - 3];
      const CanFrame& q = tx[tx.size() - 2];
      const CanFrame& m = tx.back();
      ROAM_FUZZ_CHECK(z.id == co::kCobRpdo2 + n && roam_fuzz::get_u32(z.data + 4) == 0 && q.id == co::kCobRpdo1 + n &&
                          roam_fuzz::get_u16(q.data) == ds::kCwQuickStop && m.id == co::kCobNmt &&
                          m.data[0] == co::kNmtPreOperational,
                      ctx() + ": the safe stop is not zero, quick stop, pre-operational");
    }
    if (op == Op::command && before.state == DriveState::armed && tx_ok && std::isfinite(commanded) &&
        std::fabs(commanded * c.vel_units_per_turn_per_s) <= c.max_vel_units) {
      ROAM_FUZZ_CHECK(after.state == DriveState::armed && tx.size() == 1, ctx() + ": an in-range command was not sent");
    }

    // Timeouts, where time is monotonic.
    if (time.monotonic() && op == Op::poll) {
      if (after.state == DriveState::arming) {
        ROAM_FUZZ_CHECK(now - arm_time <= c.arm_timeout_us, ctx() + ": still arming past the arm timeout");
      }
      if (drive.sdo().busy()) {
        ROAM_FUZZ_CHECK(now - sdo_sent_time <= c.sdo_timeout_us, ctx() + ": SDO write outstanding past its timeout");
      }
      if (after.state == DriveState::armed && after.heartbeat_age_us != kAgeNever) {
        ROAM_FUZZ_CHECK(after.heartbeat_age_us <= c.heartbeat_timeout_us, ctx() + ": armed without a recent heartbeat");
      }
    }
    if (drive.configured()) {
      ROAM_FUZZ_CHECK(std::isfinite(after.pos_turns) && std::isfinite(after.vel_turns_per_s),
                      ctx() + ": non-finite feedback from a configured drive");
    }

    const DriveCounters& dc = drive.counters();
    ROAM_FUZZ_MONOTONE(counters, dc, heartbeats);
    ROAM_FUZZ_MONOTONE(counters, dc, heartbeat_misses);
    ROAM_FUZZ_MONOTONE(counters, dc, feedback_frames);
    ROAM_FUZZ_MONOTONE(counters, dc, malformed_frames);
    ROAM_FUZZ_MONOTONE(counters, dc, commands_sent);
    ROAM_FUZZ_MONOTONE(counters, dc, tx_failures);
    ROAM_FUZZ_MONOTONE(counters, dc, faults_latched);
    ROAM_FUZZ_CHECK(dc.faults_latched - counters.faults_latched == (entered_fault ? 1u : 0u),
                    ctx() + ": faults_latched does not count entries into fault");
    const SdoCounters& sc = drive.sdo().counters();
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, requests);
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, acks);
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, aborts);
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, timeouts);
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, stale_replies);
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, malformed);
    ROAM_FUZZ_MONOTONE(sdo_counters, sc, tx_failures);
    ROAM_FUZZ_CHECK(sc.requests - sdo_counters.requests == std::uint64_t(downloads), ctx() + ": SDO requests miscounted");
    const CanopenMasterCounters& mcc = master.counters();
    ROAM_FUZZ_MONOTONE(master_counters, mcc, syncs);
    ROAM_FUZZ_MONOTONE(master_counters, mcc, heartbeats);
    ROAM_FUZZ_MONOTONE(master_counters, mcc, tx_failures);
    ROAM_FUZZ_CHECK(drive.emcy_count() >= emcys && drive.boot_ups() >= boot_ups, ctx() + ": EMCY/boot-up counts went down");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  run(in);
  return 0;
}
