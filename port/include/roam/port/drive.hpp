// roam/port/drive.hpp — the protocol-neutral velocity drive the streamer commands. A protocol
// (ODrive CAN Simple, CiA 402) is a pure codec plus one adapter implementing this interface on
// top of drive_base.hpp; the streamer never sees a frame layout.
//
//   roam::port::VelocityDrive& d = odrive_axis;   // roam/port/odrive_drive.hpp
//   d.arm(now);                                    // starts the arm sequence (non-blocking)
//   for (each received frame) d.on_frame(frame, now);
//   d.poll(now);                                   // timeouts: heartbeat, arming
//   d.command(vel_turns_per_s, now);               // armed: the value; arming: zero
//   d.disarm(now);                                 // zero velocity, then disable
//
// Contracts every adapter keeps (docs/can.md §2):
//  - An adapter sends frames only from these calls: there is no background keep-alive, so a
//    drive-side watchdog is fed only by fresh setpoints of a live application (S2, S3).
//  - command() while armed sends the value. While arming it sends zero, whatever the value,
//    as soon as the protocol can carry a setpoint (ODrive: once its watchdog proof passed —
//    at once without the proof; CiA 402: once the configuration is written and the node
//    started): the host's zeros keep the drive-side watchdogs (ODrive watchdog, CiA 402 RPDO
//    event timer) fed until the drive confirms, and nothing but zero can move a drive that is
//    not confirmed. Disarmed, in a fault, or arming before that point (an ODrive watchdog
//    proof is the host sending nothing on purpose): nothing is sent, it returns false. It
//    returns true only when the setpoint was sent (counted in commands_sent).
//  - A value the protocol cannot carry — non-finite, or beyond its range (ODrive: a float;
//    CiA 402: max_vel_units) — never reaches the wire, while armed or arming: command()
//    latches non-finite (so the safe stop goes out) and returns false.
//  - Faults latch (state `fault`, bits in `faults`): on latching, the adapter sends its safe
//    stop (zero, then disable) once and refuses commands until an explicit arm() (S10).
//  - arm() is the only way out of a fault: it clears the latched faults and re-runs the arm
//    sequence, which completes only when the drive itself confirms it is enabled — and, where
//    the adapter proves the drive-side watchdog (ODrive, docs/can.md S1), only after the drive
//    showed that it stops by itself; a watchdog that does not trip latches watchdog-unproven.
//  - Unit: turns and turns/s on the motor side; the streamer scales task space to turns.
#ifndef ROAM_PORT_DRIVE_HPP_INCLUDED
#define ROAM_PORT_DRIVE_HPP_INCLUDED

#include <cstdint>

#include "roam/port/can_frame.hpp"

namespace roam::port {

enum class DriveState : std::uint8_t { disarmed, arming, armed, fault };

/// Latched fault bits (DriveFeedback::faults).
enum DriveFault : std::uint32_t {
  kDriveFaultNone = 0,
  kDriveFaultHeartbeatLost = 1u << 0,    ///< no heartbeat within the timeout
  kDriveFaultDriveError = 1u << 1,       ///< the drive reports an error
  kDriveFaultUnexpectedState = 1u << 2,  ///< the drive left its enabled state by itself
  kDriveFaultArmTimeout = 1u << 3,       ///< the drive did not confirm arming in time
  kDriveFaultStaleFeedback = 1u << 4,    ///< position feedback too old for too long
  kDriveFaultBusOff = 1u << 5,           ///< the bus went off (or the interface down)
  kDriveFaultNonFinite = 1u << 6,        ///< a non-finite command or field value
  kDriveFaultSetpointTimeout = 1u << 7,  ///< the host did not produce a setpoint in time
  kDriveFaultTx = 1u << 8,               ///< a safety-relevant frame could not be sent
  kDriveFaultClock = 1u << 9,            ///< the host clock went backwards (its timeouts are void)
  kDriveFaultWatchdogUnproven = 1u << 10,  ///< arming: the drive-side watchdog did not trip when tested
  kDriveFaultErrorPassive = 1u << 11,    ///< the controller stayed error-passive too long
  kDriveFaultLinkCollision = 1u << 12,   ///< an arm's link is in, or about to enter, an obstacle
  kDriveFaultJointLimit = 1u << 13,      ///< an arm's joint is beyond a position limit
};

/// Whether a drive's last stop (disarm or fault stop) is confirmed by the drive itself.
enum class StopStatus : std::uint8_t {
  none,           ///< no stop of an armed or arming drive since the last arm()
  pending,        ///< stop sent (or refused), the drive has not confirmed it yet
  confirmed,      ///< the drive reported its stopped state after the stop began
  not_confirmed,  ///< (the streamer's verdict) no confirmation within the stop timeout
};

inline constexpr std::int64_t kAgeNever = INT64_MAX;

struct DriveFeedback {
  double pos_turns = 0.0;
  double vel_turns_per_s = 0.0;
  std::int64_t position_age_us = kAgeNever;   ///< now − reception of the last estimate
  std::int64_t heartbeat_age_us = kAgeNever;  ///< now − reception of the last heartbeat
  DriveState state = DriveState::disarmed;
  std::uint32_t faults = kDriveFaultNone;     ///< latched DriveFault bits
  std::uint32_t drive_error = 0;              ///< the drive's own error code (protocol-specific)
  std::uint32_t drive_state = 0;              ///< the drive's own state (protocol-specific)
};

struct DriveCounters {
  std::uint64_t heartbeats = 0;
  std::uint64_t heartbeat_misses = 0;   ///< heartbeat timeouts
  std::uint64_t feedback_frames = 0;
  std::uint64_t malformed_frames = 0;   ///< addressed to this drive but not decodable
  std::uint64_t commands_sent = 0;
  std::uint64_t tx_failures = 0;
  std::uint64_t faults_latched = 0;
  std::uint64_t stop_frames_resent = 0;  ///< stop frames sent again after a refusal or unconfirmed
};

class VelocityDrive {
 public:
  /// True if the frame was addressed to this drive (consumed, even if malformed).
  virtual bool on_frame(const CanFrame& frame, std::int64_t now_us) = 0;
  /// Timeouts; call once per cycle after the frames.
  virtual void poll(std::int64_t now_us) = 0;
  virtual bool arm(std::int64_t now_us) = 0;
  virtual bool command(double vel_turns_per_s, std::int64_t now_us) = 0;
  virtual void disarm(std::int64_t now_us) = 0;
  /// Latches `fault` (a host-side cause such as bus-off): safe stop sent once, state fault.
  virtual void latch_fault(std::uint32_t fault, std::int64_t now_us) = 0;
  virtual DriveFeedback feedback(std::int64_t now_us) const = 0;
  virtual const DriveCounters& counters() const = 0;
  /// The first half of a stop, for stopping several drives: the zero setpoint alone, so every
  /// drive's zero goes out before any disable; the disarm()/latch_fault() that follows at the
  /// same time sends the rest of the stop sequence.
  virtual void stop_zero(std::int64_t now_us) = 0;
  /// After a stop, each cycle until the drive confirms it: the frames of the stop sequence not
  /// yet accepted by the transport, zero_part (the zero) or the rest; `restart` sends the
  /// whole sequence again (accepted, but not confirmed).
  virtual void resend_stop(bool zero_part, bool restart) = 0;
  virtual StopStatus stop_status() const = 0;

 protected:
  ~VelocityDrive() = default;
};

inline const char* stop_status_name(StopStatus s) {
  switch (s) {
    case StopStatus::none: return "none";
    case StopStatus::pending: return "pending";
    case StopStatus::confirmed: return "confirmed";
    case StopStatus::not_confirmed: return "NOT confirmed";
  }
  return "?";
}

inline const char* drive_state_name(DriveState s) {
  switch (s) {
    case DriveState::disarmed: return "disarmed";
    case DriveState::arming: return "arming";
    case DriveState::armed: return "armed";
    case DriveState::fault: return "fault";
  }
  return "?";
}

namespace detail {
/// The set bits of `bits` as the words names[bit], space-separated, into buf (always
/// terminated, cut at size − 1 characters).
inline const char* bit_names(std::uint32_t bits, const char* const* names, int count, char* buf, int size) {
  int n = 0;
  if (size <= 0) return buf;
  buf[0] = '\0';
  for (int bit = 0; bit < count; ++bit) {
    if (!(bits & (1u << bit))) continue;
    for (const char* p = n ? " " : ""; *p && n < size - 1; ++p) buf[n++] = *p;
    for (const char* p = names[bit]; *p && n < size - 1; ++p) buf[n++] = *p;
  }
  buf[n] = '\0';
  return buf;
}
}  // namespace detail

/// The fault bits as words ("heartbeat-lost bus-off"), written into buf (always terminated).
inline const char* drive_fault_names(std::uint32_t faults, char* buf, int size) {
  static constexpr const char* kNames[] = {"heartbeat-lost", "drive-error",   "unexpected-state",
                                           "arm-timeout",    "stale-feedback", "bus-off",
                                           "non-finite",     "setpoint-timeout", "tx-failure",
                                           "clock-backwards", "watchdog-unproven",
                                           "error-passive",  "link-collision", "joint-limit"};
  return detail::bit_names(faults, kNames, int(sizeof kNames / sizeof kNames[0]), buf, size);
}

}  // namespace roam::port

#endif  // ROAM_PORT_DRIVE_HPP_INCLUDED
