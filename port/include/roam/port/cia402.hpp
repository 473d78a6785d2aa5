// roam/port/cia402.hpp — the CiA 402 drive state machine as pure functions: statusword →
// state, the controlword a master issues per state on the way to "Operation enabled", and the
// drive-side command decoding and transitions (the simulated drive uses them). No heap, no
// exceptions, no OS headers.
//
//   using namespace roam::port;
//   const cia402::State s = cia402::decode_state(statusword);        // statusword & 0x6F
//   const cia402::EnableStep e = cia402::enable_step(s, last_controlword);
//   if (e.send) send_controlword(e.controlword);                       // 0x80/0x00, 0x06, 0x07, 0x0F
//   if (e.done) ...                                                    // Operation enabled
//
// The table (docs/can.md §1.1; statusword bits 6,5,3,2,1,0):
//   Fault x0xx1000 → fault reset: 0x0080, then 0x0000 (bit 7 acts on its rising edge, so the
//   master alternates while the drive stays in Fault) · Switch-on disabled x1xx0000 → 0x0006
//   shutdown · Ready to switch on x01x0001 → 0x0007 switch on · Switched on x01x0011 → 0x000F
//   enable operation · Operation enabled x01x0111 → done · Quick-stop active x00x0111 → 0x0000
//   disable voltage (back to Switch-on disabled) · Not ready / Fault-reaction active → wait.
// Stopping: quick stop 0x0002, disable operation 0x0007, shutdown 0x0006, disable voltage 0x0000.
#ifndef ROAM_PORT_CIA402_HPP_INCLUDED
#define ROAM_PORT_CIA402_HPP_INCLUDED

#include <cstdint>

namespace roam::port::cia402 {

enum class State : std::uint8_t {
  not_ready_to_switch_on,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
  unknown,
};

// Controlword values (0x6040).
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;
inline constexpr std::uint16_t kCwDisableOperation = 0x0007;
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;
inline constexpr std::uint16_t kCwFaultResetBit = 0x0080;
inline constexpr std::uint16_t kCwHaltBit = 0x0100;

// Statusword bits (0x6041) beyond the state pattern.
inline constexpr std::uint16_t kSwVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kSwWarning = 0x0080;
inline constexpr std::uint16_t kSwRemote = 0x0200;
inline constexpr std::uint16_t kSwTargetReached = 0x0400;
inline constexpr std::uint16_t kSwInternalLimit = 0x0800;

// Modes of operation (0x6060 / 0x6061).
inline constexpr std::int8_t kModeProfileVelocity = 3;
inline constexpr std::int8_t kModeCyclicSyncVelocity = 9;

/// The state from the statusword (bits 0,1,2,3,5,6; bit 5 is "don't care" where the table
/// says x).
constexpr State decode_state(std::uint16_t statusword) {
  const std::uint16_t s = std::uint16_t(statusword & 0x6F);
  if ((s & 0x4F) == 0x00) return State::not_ready_to_switch_on;
  if ((s & 0x4F) == 0x40) return State::switch_on_disabled;
  if (s == 0x21) return State::ready_to_switch_on;
  if (s == 0x23) return State::switched_on;
  if (s == 0x27) return State::operation_enabled;
  if (s == 0x07) return State::quick_stop_active;
  if ((s & 0x4F) == 0x0F) return State::fault_reaction_active;
  if ((s & 0x4F) == 0x08) return State::fault;
  return State::unknown;
}

/// The statusword pattern of a state (drive side; bit 4 and the others are the caller's).
constexpr std::uint16_t statusword_of(State s) {
  switch (s) {
    case State::not_ready_to_switch_on: return 0x0000;
    case State::switch_on_disabled: return 0x0040;
    case State::ready_to_switch_on: return 0x0021;
    case State::switched_on: return 0x0023;
    case State::operation_enabled: return 0x0027;
    case State::quick_stop_active: return 0x0007;
    case State::fault_reaction_active: return 0x000F;
    case State::fault: return 0x0008;
    case State::unknown: return 0x0000;
  }
  return 0x0000;
}

struct EnableStep {
  bool done = false;              ///< Operation enabled: nothing to send
  bool send = false;              ///< send `controlword` now
  std::uint16_t controlword = 0;
};

/// The master's next controlword towards Operation enabled, from the drive's state and the
/// controlword sent last (for the fault-reset edge).
constexpr EnableStep enable_step(State s, std::uint16_t last_controlword) {
  switch (s) {
    case State::fault:
      return {false, true, (last_controlword & kCwFaultResetBit) ? kCwDisableVoltage : kCwFaultReset};
    case State::switch_on_disabled: return {false, true, kCwShutdown};
    case State::ready_to_switch_on: return {false, true, kCwSwitchOn};
    case State::switched_on: return {false, true, kCwEnableOperation};
    case State::operation_enabled: return {true, false, kCwEnableOperation};
    case State::quick_stop_active: return {false, true, kCwDisableVoltage};
    case State::not_ready_to_switch_on:
    case State::fault_reaction_active:
    case State::unknown: return {false, false, 0};
  }
  return {false, false, 0};
}

// ---- drive side ----------------------------------------------------------------------------
enum class Command : std::uint8_t {
  none,               ///< no device-control command (reserved pattern)
  shutdown,           ///< xxxx x110 (bit 7 = 0)
  switch_on,          ///< xxxx 0111 — also "disable operation" from Operation enabled
  enable_operation,   ///< xxxx 1111
  disable_voltage,    ///< xxxx xx0x
  quick_stop,         ///< xxxx x01x
};

/// The device-control command of a controlword (fault reset, the rising edge of bit 7, is
/// the caller's: it needs the previous controlword).
constexpr Command decode_command(std::uint16_t cw) {
  if ((cw & 0x0082) == 0x0000) return Command::disable_voltage;
  if ((cw & 0x0086) == 0x0002) return Command::quick_stop;
  if ((cw & 0x0087) == 0x0006) return Command::shutdown;
  if ((cw & 0x008F) == 0x0007) return Command::switch_on;
  if ((cw & 0x008F) == 0x000F) return Command::enable_operation;
  return Command::none;
}

/// The drive's next state for a command (CiA 402 transitions 2-12; 16 is not implemented:
/// quick-stop active leaves only through disable voltage or the end of the ramp). Quick stop
/// from Operation enabled enters quick_stop_active; the ramp's end is the caller's.
constexpr State transition(State s, Command c) {
  switch (c) {
    case Command::shutdown:
      if (s == State::switch_on_disabled || s == State::switched_on || s == State::operation_enabled) {
        return State::ready_to_switch_on;
      }
      return s;
    case Command::switch_on:
      if (s == State::ready_to_switch_on || s == State::operation_enabled) return State::switched_on;
      return s;
    case Command::enable_operation:
      if (s == State::switched_on) return State::operation_enabled;
      return s;
    case Command::disable_voltage:
      if (s == State::ready_to_switch_on || s == State::switched_on ||
          s == State::operation_enabled || s == State::quick_stop_active) {
        return State::switch_on_disabled;
      }
      return s;
    case Command::quick_stop:
      if (s == State::ready_to_switch_on || s == State::switched_on) return State::switch_on_disabled;
      if (s == State::operation_enabled) return State::quick_stop_active;
      return s;
    case Command::none: return s;
  }
  return s;
}

inline const char* state_name(State s) {
  switch (s) {
    case State::not_ready_to_switch_on: return "not ready to switch on";
    case State::switch_on_disabled: return "switch on disabled";
    case State::ready_to_switch_on: return "ready to switch on";
    case State::switched_on: return "switched on";
    case State::operation_enabled: return "operation enabled";
    case State::quick_stop_active: return "quick stop active";
    case State::fault_reaction_active: return "fault reaction active";
    case State::fault: return "fault";
    case State::unknown: return "unknown";
  }
  return "?";
}

}  // namespace roam::port::cia402

#endif  // ROAM_PORT_CIA402_HPP_INCLUDED
