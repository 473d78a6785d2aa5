// roam/port/odrive_codec.hpp — ODrive "CAN Simple" messages as pure functions: command →
// frame, frame → message. Header-only, no heap, no exceptions, no OS headers: the same code
// runs on a microcontroller's own CAN driver.
//
//   using namespace roam::port;
//   CanFrame f;
//   if (odrive::encode_set_input_vel(3, 1.5f, 0.f, &f)) bus.send(f);   // 06D#0000C03F00000000
//   odrive::Heartbeat hb;
//   if (odrive::decode_heartbeat(rx, &hb) == odrive::Decode::ok) ...     // node in hb.node_id
//
// The protocol (ODrive fw 0.5.x docs/can-protocol.rst; 0.6.x keeps these messages):
//  - standard 11-bit ID = node_id << 5 | cmd_id, node_id 0..63; all values little-endian;
//    floats are IEEE-754 binary32 (turns, turns/s, Nm, A).
//  - every encoder writes a classic data frame with the length ODrive sends or expects;
//    encoders of float commands refuse non-finite values (return false, frame untouched):
//    NaN must never reach the wire (a drive may read it as "no limit").
//  - decoders check the ID's command, RTR/extended/FD flags and the exact length; anything
//    else is a `Decode` error, never a partial message.
#ifndef ROAM_PORT_ODRIVE_CODEC_HPP_INCLUDED
#define ROAM_PORT_ODRIVE_CODEC_HPP_INCLUDED

#include <cmath>
#include <cstdint>

#include "roam/port/byte_order.hpp"
#include "roam/port/can_frame.hpp"

namespace roam::port::odrive {

inline constexpr std::uint8_t kMaxNodeId = 0x3F;

enum Command : std::uint8_t {
  kHeartbeat = 0x01,
  kEstop = 0x02,
  kSetAxisState = 0x07,
  kEncoderEstimates = 0x09,
  kSetControllerMode = 0x0B,
  kSetInputVel = 0x0D,
  kSetLimits = 0x0F,
  kClearErrors = 0x18,
};

/// Axis states (ODrive AxisState).
enum AxisState : std::uint32_t {
  kStateUndefined = 0,
  kStateIdle = 1,
  kStateStartupSequence = 2,
  kStateFullCalibration = 3,
  kStateMotorCalibration = 4,
  kStateEncoderIndexSearch = 6,
  kStateEncoderOffsetCalibration = 7,
  kStateClosedLoop = 8,
};

enum ControlMode : std::int32_t { kControlVoltage = 0, kControlTorque = 1, kControlVelocity = 2, kControlPosition = 3 };
enum InputMode : std::int32_t { kInputInactive = 0, kInputPassthrough = 1, kInputVelRamp = 2 };

/// Axis error bits used here. fw 0.5.x: AXIS_ERROR_*; fw 0.6.x reports ODriveError in
/// Heartbeat with WATCHDOG_TIMER_EXPIRED = 0x01000000, ESTOP_REQUESTED = 0x02000000.
inline constexpr std::uint32_t kAxisErrorInvalidState = 0x00000001u;
inline constexpr std::uint32_t kAxisErrorWatchdogTimerExpired = 0x00000800u;
inline constexpr std::uint32_t kAxisErrorEstopRequested = 0x00004000u;

enum class Decode : std::uint8_t {
  ok,
  wrong_command,   ///< the ID is another message
  bad_frame,       ///< extended, remote, FD or malformed frame
  bad_length,      ///< the payload length is not the message's
  non_finite,      ///< a float field is NaN or Inf
};

constexpr std::uint32_t make_id(std::uint8_t node_id, std::uint8_t cmd) {
  return (std::uint32_t(node_id & kMaxNodeId) << 5) | (cmd & 0x1Fu);
}
constexpr std::uint8_t node_of(std::uint32_t id) { return std::uint8_t((id >> 5) & kMaxNodeId); }
constexpr std::uint8_t command_of(std::uint32_t id) { return std::uint8_t(id & 0x1Fu); }

// ---- wire helpers (endian-independent: byte_order.hpp) --------------------------------------
namespace detail {
using bytes::get_f32;
using bytes::get_u32;
using bytes::put_f32;
using bytes::put_u32;
inline void start(CanFrame* f, std::uint8_t node_id, std::uint8_t cmd, std::uint8_t len) {
  *f = CanFrame{};
  f->id = make_id(node_id, cmd);
  f->len = len;
}
inline Decode check(const CanFrame& f, std::uint8_t cmd, std::uint8_t len) {
  if (!is_classic_standard_data(f)) return Decode::bad_frame;
  if (command_of(f.id) != cmd) return Decode::wrong_command;
  if (f.len != len) return Decode::bad_length;
  return Decode::ok;
}
}  // namespace detail

// ---- host → drive ---------------------------------------------------------------------------
inline bool encode_set_axis_state(std::uint8_t node_id, std::uint32_t state, CanFrame* f) {
  if (node_id > kMaxNodeId) return false;
  detail::start(f, node_id, kSetAxisState, 4);
  detail::put_u32(f->data, state);
  return true;
}
inline bool encode_set_controller_mode(std::uint8_t node_id, std::int32_t control_mode,
                                       std::int32_t input_mode, CanFrame* f) {
  if (node_id > kMaxNodeId) return false;
  detail::start(f, node_id, kSetControllerMode, 8);
  detail::put_u32(f->data, std::uint32_t(control_mode));
  detail::put_u32(f->data + 4, std::uint32_t(input_mode));
  return true;
}
inline bool encode_set_input_vel(std::uint8_t node_id, float vel_turns_per_s,
                                 float torque_ff_nm, CanFrame* f) {
  if (node_id > kMaxNodeId || !std::isfinite(vel_turns_per_s) || !std::isfinite(torque_ff_nm)) {
    return false;
  }
  detail::start(f, node_id, kSetInputVel, 8);
  detail::put_f32(f->data, vel_turns_per_s);
  detail::put_f32(f->data + 4, torque_ff_nm);
  return true;
}
inline bool encode_set_limits(std::uint8_t node_id, float vel_limit_turns_per_s,
                              float current_limit_a, CanFrame* f) {
  if (node_id > kMaxNodeId || !std::isfinite(vel_limit_turns_per_s) ||
      !std::isfinite(current_limit_a)) {
    return false;
  }
  detail::start(f, node_id, kSetLimits, 8);
  detail::put_f32(f->data, vel_limit_turns_per_s);
  detail::put_f32(f->data + 4, current_limit_a);
  return true;
}
inline bool encode_estop(std::uint8_t node_id, CanFrame* f) {
  if (node_id > kMaxNodeId) return false;
  detail::start(f, node_id, kEstop, 0);
  return true;
}
/// fw 0.6 reads byte 0 as "identify" (0: don't blink); fw 0.5 ignores the payload.
inline bool encode_clear_errors(std::uint8_t node_id, CanFrame* f) {
  if (node_id > kMaxNodeId) return false;
  detail::start(f, node_id, kClearErrors, 1);
  return true;
}

// ---- drive → host ---------------------------------------------------------------------------
struct Heartbeat {
  std::uint8_t node_id = 0;
  std::uint32_t axis_error = 0;
  std::uint8_t axis_state = 0;
  /// Bytes 5..7: fw 0.5.x motor/encoder/controller error flags (+ trajectory_done in bit 7
  /// of byte 7); fw 0.6.x procedure_result, trajectory_done. Kept raw.
  std::uint8_t flags[3] = {};
};

struct EncoderEstimates {
  std::uint8_t node_id = 0;
  float pos_turns = 0.f;
  float vel_turns_per_s = 0.f;
};

inline bool encode_heartbeat(std::uint8_t node_id, const Heartbeat& hb, CanFrame* f) {
  if (node_id > kMaxNodeId) return false;
  detail::start(f, node_id, kHeartbeat, 8);
  detail::put_u32(f->data, hb.axis_error);
  f->data[4] = hb.axis_state;
  f->data[5] = hb.flags[0];
  f->data[6] = hb.flags[1];
  f->data[7] = hb.flags[2];
  return true;
}
inline Decode decode_heartbeat(const CanFrame& f, Heartbeat* hb) {
  const Decode d = detail::check(f, kHeartbeat, 8);
  if (d != Decode::ok) return d;
  hb->node_id = node_of(f.id);
  hb->axis_error = detail::get_u32(f.data);
  hb->axis_state = f.data[4];
  hb->flags[0] = f.data[5];
  hb->flags[1] = f.data[6];
  hb->flags[2] = f.data[7];
  return Decode::ok;
}

inline bool encode_encoder_estimates(std::uint8_t node_id, float pos_turns,
                                     float vel_turns_per_s, CanFrame* f) {
  if (node_id > kMaxNodeId || !std::isfinite(pos_turns) || !std::isfinite(vel_turns_per_s)) {
    return false;
  }
  detail::start(f, node_id, kEncoderEstimates, 8);
  detail::put_f32(f->data, pos_turns);
  detail::put_f32(f->data + 4, vel_turns_per_s);
  return true;
}
inline Decode decode_encoder_estimates(const CanFrame& f, EncoderEstimates* e) {
  const Decode d = detail::check(f, kEncoderEstimates, 8);
  if (d != Decode::ok) return d;
  const float pos = detail::get_f32(f.data);
  const float vel = detail::get_f32(f.data + 4);
  if (!std::isfinite(pos) || !std::isfinite(vel)) return Decode::non_finite;
  e->node_id = node_of(f.id);
  e->pos_turns = pos;
  e->vel_turns_per_s = vel;
  return Decode::ok;
}

// ---- decoders of the commands (the drive side: the simulator, a firmware) -------------------
inline Decode decode_set_axis_state(const CanFrame& f, std::uint32_t* state) {
  const Decode d = detail::check(f, kSetAxisState, 4);
  if (d != Decode::ok) return d;
  *state = detail::get_u32(f.data);
  return Decode::ok;
}
inline Decode decode_set_controller_mode(const CanFrame& f, std::int32_t* control_mode,
                                         std::int32_t* input_mode) {
  const Decode d = detail::check(f, kSetControllerMode, 8);
  if (d != Decode::ok) return d;
  *control_mode = std::int32_t(detail::get_u32(f.data));
  *input_mode = std::int32_t(detail::get_u32(f.data + 4));
  return Decode::ok;
}
inline Decode decode_set_input_vel(const CanFrame& f, float* vel_turns_per_s, float* torque_ff_nm) {
  const Decode d = detail::check(f, kSetInputVel, 8);
  if (d != Decode::ok) return d;
  const float v = detail::get_f32(f.data);
  const float t = detail::get_f32(f.data + 4);
  if (!std::isfinite(v) || !std::isfinite(t)) return Decode::non_finite;
  *vel_turns_per_s = v;
  *torque_ff_nm = t;
  return Decode::ok;
}
inline Decode decode_set_limits(const CanFrame& f, float* vel_limit_turns_per_s,
                                float* current_limit_a) {
  const Decode d = detail::check(f, kSetLimits, 8);
  if (d != Decode::ok) return d;
  const float v = detail::get_f32(f.data);
  const float c = detail::get_f32(f.data + 4);
  if (!std::isfinite(v) || !std::isfinite(c)) return Decode::non_finite;
  *vel_limit_turns_per_s = v;
  *current_limit_a = c;
  return Decode::ok;
}
/// Estop and Clear_Errors: the drive acts on the ID alone (fw 0.5 sends them with any length).
inline Decode decode_no_payload(const CanFrame& f, std::uint8_t cmd) {
  if (!is_classic_standard_data(f)) return Decode::bad_frame;
  if (command_of(f.id) != cmd) return Decode::wrong_command;
  return Decode::ok;
}

inline const char* axis_state_name(std::uint32_t s) {
  switch (s) {
    case kStateUndefined: return "UNDEFINED";
    case kStateIdle: return "IDLE";
    case kStateStartupSequence: return "STARTUP_SEQUENCE";
    case kStateFullCalibration: return "FULL_CALIBRATION_SEQUENCE";
    case kStateMotorCalibration: return "MOTOR_CALIBRATION";
    case kStateEncoderIndexSearch: return "ENCODER_INDEX_SEARCH";
    case kStateEncoderOffsetCalibration: return "ENCODER_OFFSET_CALIBRATION";
    case kStateClosedLoop: return "CLOSED_LOOP_CONTROL";
    default: return "?";
  }
}

}  // namespace roam::port::odrive

#endif  // ROAM_PORT_ODRIVE_CODEC_HPP_INCLUDED
