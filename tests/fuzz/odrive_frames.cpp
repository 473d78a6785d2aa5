// fuzz target odrive_frames — the ODrive CAN Simple codec (odrive_codec.hpp) and the
// OdriveDrive adapter (odrive_drive.hpp) at the port's CAN input. The bytes choose the
// adapter's configuration (node, timeouts, input mode, drive-side limits, sometimes NaN/Inf)
// and then a sequence of operations: arbitrary frames (any id, flags, length 0..255, data,
// timestamp), heartbeats and encoder estimates for the adapter's node, poll / arm / command
// (any double) / disarm / latch_fault, time steps (small, large, jumps to INT64_MAX, times
// handed out backwards), transmit failures (queue full, bus-off), and codec-only encode checks.
// Asserts:
//  * every decoder either returns ok or the error its contract names (bad_frame unless a
//    classic standard data frame, then wrong_command, bad_length, non_finite), leaves its
//    output untouched on error, returns finite floats, and what it accepts re-encodes to the
//    same frame; every encoder refuses exactly bad node ids / non-finite floats, and what it
//    writes is a valid frame that decodes back bit for bit;
//  * every frame the adapter sends (captured on a LoopbackBus endpoint) is a valid classic
//    frame of its node: Clear_Errors, Set_Controller_Mode(VELOCITY, configured input mode),
//    Set_Limits (the configured values) and Set_Axis_State(CLOSED_LOOP) only from arm(), or
//    from the poll() that ends a passed watchdog proof; nothing from command() during the proof;
//    Set_Input_Vel finite with zero torque, non-zero only as command(v) while armed, then
//    exactly float(v); any other Set_Axis_State is IDLE;
//  * states: `armed` only from `arming` on a heartbeat of its node with no error in
//    CLOSED_LOOP_CONTROL, received (kernel timestamp) after arm(); `arming` only by arm(); a latched fault stays (state and bits, which
//    only grow) until arm(); in fault nothing is sent except by arm()/disarm(); entering a
//    fault sends the safe stop (zero, then IDLE) when the bus takes frames; no fault bits
//    outside the fault state;
//  * after poll() with monotonic time: armed ⇒ a heartbeat within heartbeat_timeout_us,
//    arming ⇒ within arm_timeout_us of arm() (the proof: within watchdog_timeout_us +
//    heartbeat_timeout_us; then arm_timeout_us of its end); armed only after a proof passed
//    (or without one); ages are never negative;
//  * feedback is finite; counters only grow.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "can_support.hpp"
#include "fuzz_support.hpp"
#include "roam/port/can_frame.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/odrive_drive.hpp"

namespace {

using namespace roam::port;
namespace od = roam::port::odrive;
using roam_fuzz::ByteReader;
using roam_fuzz::hex;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

od::Decode expected_header(const CanFrame& f, std::uint8_t cmd, int len) {
  if (!is_classic_standard_data(f)) return od::Decode::bad_frame;
  if (od::command_of(f.id) != cmd) return od::Decode::wrong_command;
  if (len >= 0 && f.len != len) return od::Decode::bad_length;
  return od::Decode::ok;
}

float f32_at(const CanFrame& f, int at) {
  std::uint32_t bits = roam_fuzz::get_u32(f.data + at);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void check_decode_kind(od::Decode got, od::Decode header, bool floats_finite, const CanFrame& f,
                       const char* what) {
  od::Decode want = header;
  if (header == od::Decode::ok && !floats_finite) want = od::Decode::non_finite;
  ROAM_FUZZ_CHECK(got == want, std::string(what) + ": decode result " + std::to_string(int(got)) +
                                   ", expected " + std::to_string(int(want)) + " for " + hex(f));
}

void check_reencoded(bool encoded, const CanFrame& g, const CanFrame& f, const char* what) {
  ROAM_FUZZ_CHECK(encoded, std::string(what) + ": accepted frame does not re-encode: " + hex(f));
  ROAM_FUZZ_CHECK(roam_fuzz::same_frame(g, f),
                  std::string(what) + ": re-encoded " + hex(g) + " differs from " + hex(f));
  ROAM_FUZZ_CHECK(is_valid(g), std::string(what) + ": re-encoded frame not valid");
}

// Every decoder on one frame.
void check_decoders(const CanFrame& f) {
  const std::uint8_t node = od::node_of(f.id);
  {
    od::Heartbeat hb;
    hb.axis_error = 0xDEADBEEF;
    hb.axis_state = 0xAB;
    const od::Decode d = od::decode_heartbeat(f, &hb);
    check_decode_kind(d, expected_header(f, od::kHeartbeat, 8), true, f, "decode_heartbeat");
    if (d == od::Decode::ok) {
      ROAM_FUZZ_CHECK(hb.node_id == node, "heartbeat node");
      CanFrame g;
      check_reencoded(od::encode_heartbeat(node, hb, &g), g, f, "heartbeat");
    } else {
      ROAM_FUZZ_CHECK(hb.axis_error == 0xDEADBEEF && hb.axis_state == 0xAB, "heartbeat written on error");
    }
  }
  {
    od::EncoderEstimates e;
    e.pos_turns = 7.f;
    e.vel_turns_per_s = -7.f;
    const od::Decode d = od::decode_encoder_estimates(f, &e);
    const bool finite = f.len < 8 || (std::isfinite(f32_at(f, 0)) && std::isfinite(f32_at(f, 4)));
    check_decode_kind(d, expected_header(f, od::kEncoderEstimates, 8), finite, f, "decode_encoder_estimates");
    if (d == od::Decode::ok) {
      ROAM_FUZZ_CHECK(std::isfinite(e.pos_turns) && std::isfinite(e.vel_turns_per_s), "non-finite estimate accepted");
      CanFrame g;
      check_reencoded(od::encode_encoder_estimates(node, e.pos_turns, e.vel_turns_per_s, &g), g, f, "estimates");
    } else {
      ROAM_FUZZ_CHECK(e.pos_turns == 7.f && e.vel_turns_per_s == -7.f, "estimates written on error");
    }
  }
  {
    std::uint32_t state = 0x12345678u;
    const od::Decode d = od::decode_set_axis_state(f, &state);
    check_decode_kind(d, expected_header(f, od::kSetAxisState, 4), true, f, "decode_set_axis_state");
    if (d == od::Decode::ok) {
      CanFrame g;
      check_reencoded(od::encode_set_axis_state(node, state, &g), g, f, "set_axis_state");
    } else {
      ROAM_FUZZ_CHECK(state == 0x12345678u, "axis state written on error");
    }
  }
  {
    std::int32_t cm = 77, im = 78;
    const od::Decode d = od::decode_set_controller_mode(f, &cm, &im);
    check_decode_kind(d, expected_header(f, od::kSetControllerMode, 8), true, f, "decode_set_controller_mode");
    if (d == od::Decode::ok) {
      CanFrame g;
      check_reencoded(od::encode_set_controller_mode(node, cm, im, &g), g, f, "set_controller_mode");
    } else {
      ROAM_FUZZ_CHECK(cm == 77 && im == 78, "controller mode written on error");
    }
  }
  {
    float v = 5.f, t = 6.f;
    const od::Decode d = od::decode_set_input_vel(f, &v, &t);
    const bool finite = f.len < 8 || (std::isfinite(f32_at(f, 0)) && std::isfinite(f32_at(f, 4)));
    check_decode_kind(d, expected_header(f, od::kSetInputVel, 8), finite, f, "decode_set_input_vel");
    if (d == od::Decode::ok) {
      ROAM_FUZZ_CHECK(std::isfinite(v) && std::isfinite(t), "non-finite input vel accepted");
      CanFrame g;
      check_reencoded(od::encode_set_input_vel(node, v, t, &g), g, f, "set_input_vel");
    } else {
      ROAM_FUZZ_CHECK(v == 5.f && t == 6.f, "input vel written on error");
    }
  }
  {
    float v = 5.f, c = 6.f;
    const od::Decode d = od::decode_set_limits(f, &v, &c);
    const bool finite = f.len < 8 || (std::isfinite(f32_at(f, 0)) && std::isfinite(f32_at(f, 4)));
    check_decode_kind(d, expected_header(f, od::kSetLimits, 8), finite, f, "decode_set_limits");
    if (d == od::Decode::ok) {
      ROAM_FUZZ_CHECK(std::isfinite(v) && std::isfinite(c), "non-finite limits accepted");
      CanFrame g;
      check_reencoded(od::encode_set_limits(node, v, c, &g), g, f, "set_limits");
    } else {
      ROAM_FUZZ_CHECK(v == 5.f && c == 6.f, "limits written on error");
    }
  }
  for (const std::uint8_t cmd : {std::uint8_t(od::kEstop), std::uint8_t(od::kClearErrors)}) {
    const od::Decode d = od::decode_no_payload(f, cmd);
    check_decode_kind(d, expected_header(f, cmd, -1), true, f, "decode_no_payload");
    if (d == od::Decode::ok) {
      CanFrame g;
      const bool ok = cmd == od::kEstop ? od::encode_estop(node, &g) : od::encode_clear_errors(node, &g);
      ROAM_FUZZ_CHECK(ok && g.id == f.id && is_valid(g), "no-payload command does not re-encode");
    }
  }
  // Id helpers: the id of an accepted frame is make_id of its parts.
  if (is_classic_standard_data(f)) {
    ROAM_FUZZ_CHECK(od::make_id(node, od::command_of(f.id)) == f.id, "make_id(node_of, command_of) != id");
  }
}

float any_float(ByteReader& in) {
  return (in.byte() & 1u) ? in.raw<float>() : static_cast<float>(in.number());
}

// The encoders on fuzz values: refuse exactly what they promise to, and decode back.
void check_encoders(ByteReader& in) {
  const std::uint8_t node = in.byte();
  const float a = any_float(in), b = any_float(in);
  const std::uint32_t u = in.raw<std::uint32_t>();
  const bool node_ok = node <= od::kMaxNodeId;
  const bool ab_ok = node_ok && std::isfinite(a) && std::isfinite(b);
  CanFrame g;
  g.id = 0x5A5;
  float x = 0.f, y = 0.f;
  const auto untouched = [&](const char* what) {
    ROAM_FUZZ_CHECK(g.id == 0x5A5, std::string(what) + ": refused but wrote the frame");
  };
  const auto valid = [&](const char* what) {
    ROAM_FUZZ_CHECK(is_valid(g) && is_classic_standard_data(g) && od::node_of(g.id) == node,
                    std::string(what) + ": encoded an invalid frame " + hex(g));
  };
  bool ok = od::encode_set_input_vel(node, a, b, &g);
  ROAM_FUZZ_CHECK(ok == ab_ok, "encode_set_input_vel: wrong refusal");
  if (ok) {
    valid("set_input_vel");
    ROAM_FUZZ_CHECK(od::decode_set_input_vel(g, &x, &y) == od::Decode::ok && same_bits(x, a) && same_bits(y, b),
                    "set_input_vel does not decode back");
  } else {
    untouched("encode_set_input_vel");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  ok = od::encode_set_limits(node, a, b, &g);
  ROAM_FUZZ_CHECK(ok == ab_ok, "encode_set_limits: wrong refusal");
  if (ok) {
    valid("set_limits");
    ROAM_FUZZ_CHECK(od::decode_set_limits(g, &x, &y) == od::Decode::ok && same_bits(x, a) && same_bits(y, b),
                    "set_limits does not decode back");
  } else {
    untouched("encode_set_limits");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  ok = od::encode_encoder_estimates(node, a, b, &g);
  ROAM_FUZZ_CHECK(ok == ab_ok, "encode_encoder_estimates: wrong refusal");
  if (ok) {
    valid("encoder_estimates");
    od::EncoderEstimates e;
    ROAM_FUZZ_CHECK(od::decode_encoder_estimates(g, &e) == od::Decode::ok && same_bits(e.pos_turns, a) &&
                        same_bits(e.vel_turns_per_s, b) && e.node_id == node,
                    "encoder_estimates do not decode back");
  } else {
    untouched("encode_encoder_estimates");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  ok = od::encode_set_axis_state(node, u, &g);
  ROAM_FUZZ_CHECK(ok == node_ok, "encode_set_axis_state: wrong refusal");
  if (ok) {
    valid("set_axis_state");
    std::uint32_t s = 0;
    ROAM_FUZZ_CHECK(od::decode_set_axis_state(g, &s) == od::Decode::ok && s == u, "axis state does not decode back");
  } else {
    untouched("encode_set_axis_state");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  const std::int32_t mode_a = std::int32_t(u), mode_b = in.raw<std::int32_t>();
  ok = od::encode_set_controller_mode(node, mode_a, mode_b, &g);
  ROAM_FUZZ_CHECK(ok == node_ok, "encode_set_controller_mode: wrong refusal");
  if (ok) {
    valid("set_controller_mode");
    std::int32_t c = 0, m = 0;
    ROAM_FUZZ_CHECK(od::decode_set_controller_mode(g, &c, &m) == od::Decode::ok && c == mode_a && m == mode_b,
                    "controller mode does not decode back");
  } else {
    untouched("encode_set_controller_mode");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  od::Heartbeat hb;
  hb.axis_error = u;
  hb.axis_state = in.byte();
  hb.flags[0] = in.byte();
  ok = od::encode_heartbeat(node, hb, &g);
  ROAM_FUZZ_CHECK(ok == node_ok, "encode_heartbeat: wrong refusal");
  if (ok) {
    valid("heartbeat");
    od::Heartbeat back;
    ROAM_FUZZ_CHECK(od::decode_heartbeat(g, &back) == od::Decode::ok && back.axis_error == u &&
                        back.axis_state == hb.axis_state && back.flags[0] == hb.flags[0] && back.node_id == node,
                    "heartbeat does not decode back");
  } else {
    untouched("encode_heartbeat");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  ok = od::encode_estop(node, &g);
  ROAM_FUZZ_CHECK(ok == node_ok, "encode_estop: wrong refusal");
  if (ok) {
    valid("estop");
    ROAM_FUZZ_CHECK(od::decode_no_payload(g, od::kEstop) == od::Decode::ok, "estop does not decode back");
  }
  g = CanFrame{};
  g.id = 0x5A5;
  ok = od::encode_clear_errors(node, &g);
  ROAM_FUZZ_CHECK(ok == node_ok, "encode_clear_errors: wrong refusal");
  if (ok) {
    valid("clear_errors");
    ROAM_FUZZ_CHECK(od::decode_no_payload(g, od::kClearErrors) == od::Decode::ok, "clear_errors does not decode back");
  }
}

enum class Op : std::uint8_t { frame, heartbeat, estimates, poll, arm, command, disarm, latch, time, tx, encode, count };

const char* op_name(Op op) {
  static const char* names[] = {"frame", "heartbeat", "estimates", "poll", "arm", "command",
                                "disarm", "latch_fault", "time", "tx", "encode"};
  return names[int(op)];
}

std::int64_t any_timeout(ByteReader& in) {
  const std::uint8_t t = in.byte();
  switch (t % 6u) {
    case 0: return 250'000;
    case 1: return 1'000'000;
    case 2: return std::int64_t(in.raw<std::uint16_t>()) * 100;
    case 3: return in.raw<std::int64_t>();  // negative and huge included
    case 4: return 0;
    default: return 100'000;
  }
}

struct Harness {
  LoopbackBus<2, 64> bus;
  OdriveDriveConfig config;
  OdriveDrive* drive = nullptr;
  roam_fuzz::TxFaults tx_faults;
  std::int64_t arm_time = 0;   // arm(), or the poll() that armed for real after the proof
  bool proving = false;        // the watchdog proof of the last arm() is running
};

template <typename Context>
void check_frames(const Harness& h, Op op, double commanded, DriveState before, bool proof_passed,
                  const std::vector<CanFrame>& tx, const Context& ctx) {
  const OdriveDriveConfig& c = h.config;
  // The arm sequence: from arm(), and again from the poll() after a passed watchdog proof.
  const bool arming_op = op == Op::arm || (op == Op::poll && proof_passed);
  for (std::size_t i = 0; i < tx.size(); ++i) {
    const CanFrame& f = tx[i];
    const auto where = [&] { return ctx() + ": sent " + hex(f); };
    ROAM_FUZZ_CHECK(is_valid(f) && is_classic_standard_data(f), where() + ": invalid frame");
    ROAM_FUZZ_CHECK(od::node_of(f.id) == c.node_id, where() + ": another node's id");
    switch (od::command_of(f.id)) {
      case od::kClearErrors:
        ROAM_FUZZ_CHECK(arming_op && f.len == 1, where() + ": Clear_Errors outside arm()");
        break;
      case od::kSetControllerMode: {
        std::int32_t cm = 0, im = 0;
        ROAM_FUZZ_CHECK(arming_op, where() + ": Set_Controller_Mode outside arm()");
        ROAM_FUZZ_CHECK(od::decode_set_controller_mode(f, &cm, &im) == od::Decode::ok &&
                            cm == od::kControlVelocity && im == c.input_mode,
                        where() + ": wrong controller mode");
        break;
      }
      case od::kSetLimits: {
        float v = 0.f, a = 0.f;
        ROAM_FUZZ_CHECK(arming_op, where() + ": Set_Limits outside arm()");
        ROAM_FUZZ_CHECK(od::decode_set_limits(f, &v, &a) == od::Decode::ok &&
                            same_bits(v, c.vel_limit_turns_per_s) && same_bits(a, c.current_limit_a) &&
                            v > 0.f && a > 0.f,
                        where() + ": Set_Limits not the configured limits");
        break;
      }
      case od::kSetInputVel: {
        float v = 1.f, t = 1.f;
        ROAM_FUZZ_CHECK(od::decode_set_input_vel(f, &v, &t) == od::Decode::ok, where() + ": undecodable Set_Input_Vel");
        ROAM_FUZZ_CHECK(t == 0.f, where() + ": torque feed-forward not zero");
        if (v != 0.f) {
          ROAM_FUZZ_CHECK(op == Op::command && before == DriveState::armed && i == 0,
                          where() + ": non-zero velocity while not commanding an armed drive");
          ROAM_FUZZ_CHECK(std::isfinite(commanded) && std::fabs(commanded) <= 3.0e38 &&
                              same_bits(v, static_cast<float>(commanded)),
                          where() + ": velocity is not the commanded value");
        }
        break;
      }
      case od::kSetAxisState: {
        std::uint32_t s = 0;
        ROAM_FUZZ_CHECK(od::decode_set_axis_state(f, &s) == od::Decode::ok, where() + ": undecodable Set_Axis_State");
        if (s == od::kStateClosedLoop) {
          ROAM_FUZZ_CHECK(arming_op, where() + ": CLOSED_LOOP requested outside arm()");
        } else {
          ROAM_FUZZ_CHECK(s == od::kStateIdle, where() + ": an axis state other than IDLE/CLOSED_LOOP");
        }
        break;
      }
      default:
        ROAM_FUZZ_CHECK(false, where() + ": unexpected command");
    }
  }
}

void run(ByteReader& in) {
  Harness h;
  const std::uint8_t cfg = in.byte();
  h.config.node_id = (cfg & 0x80u) ? in.byte() : std::uint8_t(in.byte() & od::kMaxNodeId);
  h.config.heartbeat_timeout_us = (cfg & 1u) ? any_timeout(in) : 250'000;
  h.config.arm_timeout_us = (cfg & 2u) ? any_timeout(in) : 1'000'000;
  h.config.input_mode = (cfg & 4u) ? in.raw<std::int32_t>() : od::kInputPassthrough;
  if (cfg & 8u) {
    h.config.vel_limit_turns_per_s = static_cast<float>(in.number());
    h.config.current_limit_a = static_cast<float>(in.number());
  }
  h.config.prove_watchdog = (cfg & 32u) != 0;
  if (cfg & 64u) h.config.watchdog_timeout_us = any_timeout(in);
  roam_fuzz::FuzzTime time((cfg & 16u) ? std::int64_t(in.raw<std::uint32_t>()) : 1'000'000);
  OdriveDrive drive(h.bus.endpoint(0), h.config);
  h.drive = &drive;
  auto& sniffer = h.bus.endpoint(1);

  int ops = 0;
  while (!in.empty() && ops++ < 400) {
    const Op op = Op(in.byte() % std::uint8_t(Op::count));
    const std::int64_t now = time.now();
    const DriveFeedback before = drive.feedback(now);
    const DriveCounters counters = drive.counters();
    const WatchdogProof proof_before = drive.watchdog_proof();
    const bool probing_before = h.proving && before.state == DriveState::arming;
    double commanded = 0.0;
    bool returned = false;
    bool hb_ok_closed = false;  // the op fed a heartbeat of this node: no error, CLOSED_LOOP
    CanFrame f;
    switch (op) {
      case Op::frame:
      case Op::heartbeat:
      case Op::estimates: {
        if (op == Op::frame) {
          f = roam_fuzz::any_frame(in, now);
        } else {
          const std::uint8_t b = in.byte();
          f = roam_fuzz::data_frame(od::make_id(h.config.node_id, op == Op::heartbeat ? od::kHeartbeat
                                                                                     : od::kEncoderEstimates),
                                    8);
          if (op == Op::heartbeat) {
            roam_fuzz::put_u32(f.data, (b & 1u) ? in.raw<std::uint32_t>() : 0u);
            f.data[4] = (b & 2u) ? in.byte() : std::uint8_t(od::kStateClosedLoop);
            f.data[5] = (b & 4u) ? in.byte() : 0;
          } else {
            for (int i = 0; i < 8; ++i) f.data[i] = in.byte();
          }
          f.timestamp_us = roam_fuzz::stamp(in, b >> 4, now);
        }
        check_decoders(f);
        od::Heartbeat hb;
        // The heartbeat must also be newer than arm(): one the drive sent before it saw the arm
        // sequence (kernel timestamp before arm(), read in a later drain) confirms nothing.
        const std::int64_t received = f.timestamp_us > 0 && f.timestamp_us <= now ? f.timestamp_us : now;
        hb_ok_closed = od::node_of(f.id) == h.config.node_id && !(f.flags & kFlagExtended) &&
                       f.id <= kCanStandardIdMask && od::decode_heartbeat(f, &hb) == od::Decode::ok &&
                       hb.axis_error == 0 && hb.axis_state == od::kStateClosedLoop && received >= h.arm_time;
        const bool mine = !(f.flags & kFlagExtended) && f.id <= kCanStandardIdMask &&
                          od::node_of(f.id) == h.config.node_id;
        returned = drive.on_frame(f, now);
        ROAM_FUZZ_CHECK(returned == mine, "on_frame: consumed " + hex(f) + " = " + std::to_string(returned));
        break;
      }
      case Op::poll:
        drive.poll(now);
        break;
      case Op::arm:
        returned = drive.arm(now);
        h.arm_time = now;
        h.proving = h.config.prove_watchdog;
        break;
      case Op::command:
        commanded = in.number();
        returned = drive.command(commanded, now);
        break;
      case Op::disarm:
        drive.disarm(now);
        break;
      case Op::latch: {
        std::uint32_t bits = in.raw<std::uint16_t>() & 0x1FFu;
        if (bits == 0) bits = kDriveFaultBusOff;
        drive.latch_fault(bits, now);
        break;
      }
      case Op::time:
        time.op(in);
        break;
      case Op::tx:
        h.tx_faults.apply(in.byte(), h.bus);
        break;
      case Op::encode:
        check_encoders(in);
        break;
      case Op::count:
        break;
    }

    const std::int64_t t = time.now();
    const DriveFeedback after = drive.feedback(t);
    const std::vector<CanFrame> tx = roam_fuzz::capture(sniffer);
    const auto ctx = [&] { return std::string("op ") + std::to_string(ops) + " " + op_name(op) + " (" +
                            drive_state_name(before.state) + " -> " + drive_state_name(after.state) + ")"; };

#ifdef ROAM_FUZZ_TRACE
    // Triage: build with -DROAM_FUZZ_TRACE to see every operation and what it sent.
    std::fprintf(stderr, "%s\n", ctx().c_str());
    for (const CanFrame& g : tx) std::fprintf(stderr, "  tx %s\n", hex(g).c_str());
#endif
    const bool proof_passed = op == Op::poll && probing_before && proof_before == WatchdogProof::proven;
    check_frames(h, op, commanded, before.state, proof_passed, tx, ctx);
    if (probing_before && op == Op::command) ROAM_FUZZ_CHECK(tx.empty(), ctx() + ": a setpoint during the watchdog proof");
    if (after.state == DriveState::armed && before.state != DriveState::armed) {
      ROAM_FUZZ_CHECK(!probing_before, ctx() + ": armed during the watchdog proof");
    }
    if (probing_before && op == Op::poll && after.state == DriveState::arming) {
      if (proof_passed) {
        h.arm_time = now;  // armed for real from here
        h.proving = false;
      } else {
        const std::int64_t wd = h.config.watchdog_timeout_us > 0 ? h.config.watchdog_timeout_us : 0;
        const std::int64_t hbt = h.config.heartbeat_timeout_us > 0 ? h.config.heartbeat_timeout_us : 0;
        if (time.monotonic()) {
          ROAM_FUZZ_CHECK(now <= saturating_add(saturating_add(h.arm_time, wd), hbt),
                          ctx() + ": still proving past the watchdog time + heartbeat timeout");
        }
      }
    }
    if (after.state != DriveState::arming) h.proving = false;

    // States.
    if (before.state == DriveState::fault && op != Op::arm) {
      ROAM_FUZZ_CHECK(after.state == DriveState::fault, ctx() + ": a latched fault was left without arm()");
      ROAM_FUZZ_CHECK((after.faults & before.faults) == before.faults, ctx() + ": latched fault bits were cleared");
      if (op != Op::disarm) ROAM_FUZZ_CHECK(tx.empty(), ctx() + ": sent frames while in fault");
    }
    if (after.state == DriveState::armed && before.state != DriveState::armed) {
      ROAM_FUZZ_CHECK(before.state == DriveState::arming && hb_ok_closed,
                      ctx() + ": armed without a CLOSED_LOOP heartbeat (received after arm()) while arming");
    }
    if (after.state == DriveState::arming && before.state != DriveState::arming) {
      ROAM_FUZZ_CHECK(op == Op::arm, ctx() + ": arming not by arm()");
    }
    if (after.state == DriveState::disarmed && before.state != DriveState::disarmed) {
      ROAM_FUZZ_CHECK(op == Op::disarm, ctx() + ": disarmed not by disarm()");
    }
    if (after.state != DriveState::fault) ROAM_FUZZ_CHECK(after.faults == 0, ctx() + ": fault bits outside the fault state");
    if (after.state == DriveState::fault) ROAM_FUZZ_CHECK(after.faults != 0, ctx() + ": fault state without a bit");
    // The bus takes frames and the node can be encoded (a node > 63 sends nothing at all).
    const bool tx_ok = h.tx_faults.works() && h.config.node_id <= od::kMaxNodeId;
    if (after.state == DriveState::fault && before.state != DriveState::fault && tx_ok) {
      ROAM_FUZZ_CHECK(tx.size() >= 2, ctx() + ": fault latched without the safe stop");
      float v = 1.f, tq = 1.f;
      std::uint32_t s = 0;
      ROAM_FUZZ_CHECK(od::decode_set_input_vel(tx[tx.size() - 2], &v, &tq) == od::Decode::ok && v == 0.f &&
                          od::decode_set_axis_state(tx.back(), &s) == od::Decode::ok && s == od::kStateIdle,
                      ctx() + ": the safe stop is not zero then IDLE");
    }
    if (op == Op::arm && tx_ok) {
      ROAM_FUZZ_CHECK(returned == (h.config.node_id <= od::kMaxNodeId &&
                                   !(h.config.current_limit_a > 0.f && h.config.vel_limit_turns_per_s > 0.f &&
                                     !(std::isfinite(h.config.current_limit_a) &&
                                       std::isfinite(h.config.vel_limit_turns_per_s)))),
                      ctx() + ": arm() result");
    }
    if (op == Op::arm && returned) ROAM_FUZZ_CHECK(after.state == DriveState::arming, ctx() + ": arm() true but not arming");
    if (op == Op::command) {
      ROAM_FUZZ_CHECK(returned == (tx.size() == 1), ctx() + ": command() result does not match what was sent");
      if (before.state == DriveState::armed && tx_ok && std::isfinite(commanded) && std::fabs(commanded) <= 3.0e38) {
        ROAM_FUZZ_CHECK(returned, ctx() + ": a finite command to an armed drive was not sent");
      }
    }
    if (op == Op::disarm && tx_ok) {
      ROAM_FUZZ_CHECK(tx.size() == 2, ctx() + ": disarm() is not zero then IDLE");
    }

    // Timeouts, where time is monotonic.
    if (time.monotonic()) {
      if (after.position_age_us != kAgeNever) ROAM_FUZZ_CHECK(after.position_age_us >= 0, ctx() + ": negative position age");
      if (after.heartbeat_age_us != kAgeNever) ROAM_FUZZ_CHECK(after.heartbeat_age_us >= 0, ctx() + ": negative heartbeat age");
      if (op == Op::poll) {
        if (after.state == DriveState::armed) {
          ROAM_FUZZ_CHECK(after.heartbeat_age_us <= h.config.heartbeat_timeout_us,
                          ctx() + ": armed after poll() without a recent heartbeat");
        }
        if (after.state == DriveState::arming && !h.proving) {
          ROAM_FUZZ_CHECK(now - h.arm_time <= h.config.arm_timeout_us, ctx() + ": still arming past the arm timeout");
        }
      }
    }
    ROAM_FUZZ_CHECK(std::isfinite(after.pos_turns) && std::isfinite(after.vel_turns_per_s), ctx() + ": non-finite feedback");

    const DriveCounters& c = drive.counters();
    ROAM_FUZZ_MONOTONE(counters, c, heartbeats);
    ROAM_FUZZ_MONOTONE(counters, c, heartbeat_misses);
    ROAM_FUZZ_MONOTONE(counters, c, feedback_frames);
    ROAM_FUZZ_MONOTONE(counters, c, malformed_frames);
    ROAM_FUZZ_MONOTONE(counters, c, commands_sent);
    ROAM_FUZZ_MONOTONE(counters, c, tx_failures);
    ROAM_FUZZ_MONOTONE(counters, c, faults_latched);
    ROAM_FUZZ_CHECK(c.faults_latched - counters.faults_latched ==
                        (after.state == DriveState::fault && (before.state != DriveState::fault || op == Op::arm)
                             ? 1u
                             : 0u),
                    ctx() + ": faults_latched does not count entries into fault");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  run(in);
  return 0;
}
