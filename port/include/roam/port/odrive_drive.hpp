// roam/port/odrive_drive.hpp — one ODrive axis (CAN Simple) as a roam::port::VelocityDrive.
//
//   roam::port::OdriveDriveConfig cfg;
//   cfg.node_id = 0;
//   cfg.heartbeat_timeout_us = 250'000;           // 2.5 × the ODrive default 100 ms period
//   cfg.watchdog_timeout_us = 200'000;            // the axis's axis.config.watchdog_timeout
//   roam::port::OdriveDrive x(transport, cfg);
//   x.arm(now);   // Clear_Errors, Set_Controller_Mode(VELOCITY, PASSTHROUGH), [Set_Limits],
//                 // Set_Input_Vel(0), Set_Axis_State(CLOSED_LOOP_CONTROL)
//   ...           // the watchdog proof (below), then the same frames again;
//                 // armed once a heartbeat says CLOSED_LOOP_CONTROL with no error
//
// Behaviour (the VelocityDrive contracts, plus):
//  - the watchdog proof (prove_watchdog, on by default; docs/can.md S1): a real ODrive ships
//    with axis.config.enable_watchdog off, and then keeps its last velocity forever when the
//    host dies. So every arm() first enters closed loop at zero velocity and sends nothing
//    more to the axis — no setpoint, not even a zero: command() returns false — until a
//    heartbeat reports WATCHDOG_TIMER_EXPIRED (watchdog_error_bit) and IDLE after one that
//    reported CLOSED_LOOP_CONTROL without an error (so the error is this probe's, not an old
//    one; the heartbeat period must be shorter than the watchdog timeout). Then, in the next
//    poll(), the arm frames go out again (Clear_Errors first) and arming goes on as usual, from
//    that time. No trip within watchdog_timeout_us + heartbeat_timeout_us of arm() latches
//    watchdog-unproven (or arm-timeout if the axis never reported closed loop either); the
//    outcome and its cost in time are watchdog_proof() and watchdog_proof_us(). Without the
//    proof (prove_watchdog false) the drive-side watchdog is assumed, not known.
//  - arming: heartbeats carrying an error are ignored while arming (one may have been sent
//    before the drive saw Clear_Errors), and so are heartbeats received (frame timestamp)
//    before arm(); the drive must confirm within arm_timeout_us (of the proof's end).
//  - Set_Limits(vel_limit_turns_per_s, current_limit_a) with every arm sequence when both are
//    configured (> 0): the drive's own limits, set again on every arm.
//  - armed: a heartbeat with an axis error or a state other than CLOSED_LOOP_CONTROL latches
//    a fault (drive-error / unexpected-state); no heartbeat for heartbeat_timeout_us latches
//    heartbeat-lost (counted in heartbeat_misses). Monitoring starts at arm().
//  - command(): Set_Input_Vel(v, 0); while arming (after the proof) Set_Input_Vel(0, 0). A
//    non-finite value or one beyond a float's range never reaches the wire: non-finite is
//    latched.
//  - the safe stop is Set_Input_Vel(0, 0) then Set_Axis_State(IDLE) (drive_base.hpp: frames
//    refused are sent again by resend_stop()); a heartbeat in IDLE received after the stop
//    began confirms it (stop_status()).
//  - encoder estimates are accepted from any state; their age comes from the frame's
//    timestamp (kernel time) when it has one.
//  - frames for this node with the wrong length, RTR/FD flags or non-finite floats are
//    counted as malformed and otherwise ignored.
#ifndef ROAM_PORT_ODRIVE_DRIVE_HPP_INCLUDED
#define ROAM_PORT_ODRIVE_DRIVE_HPP_INCLUDED

#include <cmath>
#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/drive_base.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/schedule.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

struct OdriveDriveConfig {
  std::uint8_t node_id = 0;
  std::int64_t heartbeat_timeout_us = 250'000;
  std::int64_t arm_timeout_us = 1'000'000;
  std::int32_t input_mode = odrive::kInputPassthrough;
  /// Drive-side limits sent with Set_Limits in every arm sequence (S8); 0: don't send.
  float vel_limit_turns_per_s = 0.f;
  float current_limit_a = 0.f;
  /// The watchdog proof at every arm (docs/can.md S1); false: the watchdog is assumed.
  bool prove_watchdog = true;
  /// The axis's configured axis.config.watchdog_timeout: the proof waits this long, plus
  /// heartbeat_timeout_us for the heartbeat that reports the trip.
  std::int64_t watchdog_timeout_us = 200'000;
  /// The heartbeat's error bit of the trip: fw 0.5.x 0x800; fw 0.6.x 0x01000000.
  std::uint32_t watchdog_error_bit = odrive::kAxisErrorWatchdogTimerExpired;
};

/// The outcome of the watchdog proof of the last arm().
enum class WatchdogProof : std::uint8_t {
  off,               ///< not asked for (prove_watchdog false): the watchdog is assumed
  running,           ///< closed loop at zero, nothing sent to the axis, waiting for the trip
  proven,            ///< the axis reported the trip (and IDLE) after closed loop
  no_trip,           ///< closed loop, but no trip within the watchdog timeout + margin
  trip_unconfirmed,  ///< a trip, but no heartbeat reported closed loop before it
  no_closed_loop,    ///< the axis reported neither closed loop nor a trip (arm-timeout)
  aborted,           ///< a fault (heartbeat loss, drive error, ...) or disarm() ended it
};

inline const char* watchdog_proof_name(WatchdogProof p) {
  switch (p) {
    case WatchdogProof::off: return "not checked";
    case WatchdogProof::running: return "running";
    case WatchdogProof::proven: return "proven";
    case WatchdogProof::no_trip: return "no trip";
    case WatchdogProof::trip_unconfirmed: return "trip without closed loop";
    case WatchdogProof::no_closed_loop: return "no closed loop";
    case WatchdogProof::aborted: return "aborted";
  }
  return "?";
}

class OdriveDrive final : public DriveBase<OdriveDrive> {
 public:
  /// The most frames one cycle sends to one axis: arm() (Clear_Errors, mode, Set_Limits,
  /// Set_Input_Vel, Set_Axis_State) and the cycle's zero; a stop is 2 (send-buffer sizing).
  static constexpr int kMaxBurstFrames = 6;
  OdriveDrive(Transport& transport, const OdriveDriveConfig& config)
      : DriveBase(transport), config_(config) {}

  bool on_frame(const CanFrame& frame, std::int64_t now_us) override {
    if ((frame.flags & kFlagExtended) || frame.id > kCanStandardIdMask ||
        odrive::node_of(frame.id) != config_.node_id) {
      return false;
    }
    if (!is_classic_standard_data(frame)) {  // RTR or FD with this node's ID
      ++counters_.malformed_frames;
      return true;
    }
    const std::int64_t stamp = reception_time_us(frame, now_us);
    switch (odrive::command_of(frame.id)) {
      case odrive::kHeartbeat: {
        odrive::Heartbeat hb;
        if (odrive::decode_heartbeat(frame, &hb) != odrive::Decode::ok) {
          ++counters_.malformed_frames;
          return true;
        }
        on_heartbeat(hb, stamp, now_us);
        return true;
      }
      case odrive::kEncoderEstimates: {
        odrive::EncoderEstimates e;
        if (odrive::decode_encoder_estimates(frame, &e) != odrive::Decode::ok) {
          ++counters_.malformed_frames;
          return true;
        }
        on_position(double(e.pos_turns), double(e.vel_turns_per_s), stamp);
        return true;
      }
      default:
        return true;  // our node's other messages (our own commands echoed, RTR replies)
    }
  }

  void poll(std::int64_t now_us) override {
    if (state_ == DriveState::arming && probing_) {
      if (proof_ == WatchdogProof::proven) {  // seen in on_frame: arm for real, from now
        probing_ = false;
        proof_us_ = now_us - proof_started_us_;
        arm_started_us_ = now_us;
        if (!send_arm_sequence()) {
          latch_fault(kDriveFaultTx, now_us);
          return;
        }
      } else if (now_us > proof_deadline_us_) {
        const WatchdogProof why = proof_closed_loop_ ? WatchdogProof::no_trip
                                  : proof_trip_  ? WatchdogProof::trip_unconfirmed
                                                 : WatchdogProof::no_closed_loop;
        proof_us_ = now_us - proof_started_us_;
        latch_fault(why == WatchdogProof::no_closed_loop ? kDriveFaultArmTimeout : kDriveFaultWatchdogUnproven,
                    now_us);
        proof_ = why;  // after the safe stop (which marks a running proof aborted)
        return;
      }
    } else if (state_ == DriveState::arming && now_us - arm_started_us_ > config_.arm_timeout_us) {
      latch_fault(kDriveFaultArmTimeout, now_us);
      return;
    }
    if (state_ == DriveState::armed || state_ == DriveState::arming) {
      const std::int64_t since = now_us - (heartbeat_seen_ ? heartbeat_stamp_us_ : arm_started_us_);
      if (since > config_.heartbeat_timeout_us) {
        ++counters_.heartbeat_misses;
        latch_fault(kDriveFaultHeartbeatLost, now_us);
      }
    }
  }

  bool arm(std::int64_t now_us) override {
    begin_arm(now_us);
    // Monitoring restarts: an old heartbeat must not count for this arm sequence.
    heartbeat_seen_ = false;
    probing_ = config_.prove_watchdog;
    proof_ = probing_ ? WatchdogProof::running : WatchdogProof::off;
    proof_started_us_ = now_us;
    proof_deadline_us_ = saturating_add(
        saturating_add(now_us, config_.watchdog_timeout_us > 0 ? config_.watchdog_timeout_us : 0),
        config_.heartbeat_timeout_us > 0 ? config_.heartbeat_timeout_us : 0);
    proof_us_ = 0;
    proof_closed_loop_ = false;
    proof_trip_ = false;
    const bool sent = send_arm_sequence();
    if (!sent) latch_fault(kDriveFaultTx, now_us);
    return sent;
  }

  void disarm(std::int64_t now_us) override {
    begin_stop(now_us);
    run_stop(false);
    end_disarm();
  }

  std::uint8_t node_id() const { return config_.node_id; }
  const OdriveDriveConfig& config() const { return config_; }
  /// The watchdog proof of the last arm() (off without prove_watchdog).
  WatchdogProof watchdog_proof() const { return proof_; }
  /// How long the last proof took, from arm() to its outcome (0 while it runs or when off).
  std::int64_t watchdog_proof_us() const { return proof_us_; }

 private:
  friend class DriveBase<OdriveDrive>;

  // ---- DriveBase ----
  /// Set_Input_Vel is accepted in any state: the zeros while arming go out at once — except
  /// during the watchdog proof, when nothing may feed the watchdog.
  bool ready_for_setpoints() const { return !probing_; }
  /// What a float carries (the encoder refuses the rest).
  bool can_carry(double vel_turns_per_s) const {
    return std::isfinite(vel_turns_per_s) && std::fabs(vel_turns_per_s) <= 3.0e38;
  }
  bool send_velocity(double vel_turns_per_s) {
    CanFrame f;
    return odrive::encode_set_input_vel(config_.node_id, float(vel_turns_per_s), 0.f, &f) && send(f);
  }
  /// Set_Input_Vel(0, 0), then Set_Axis_State(IDLE); also the disarm sequence.
  void safe_stop(std::int64_t /*now_us*/) {
    if (probing_) {
      probing_ = false;
      if (proof_ == WatchdogProof::running || proof_ == WatchdogProof::proven) proof_ = WatchdogProof::aborted;
    }
    run_stop(true);
  }
  int stop_frame_count() const { return 2; }
  bool send_stop_frame(int i) {
    CanFrame f;
    const bool encoded = i == 0 ? odrive::encode_set_input_vel(config_.node_id, 0.f, 0.f, &f)
                                : odrive::encode_set_axis_state(config_.node_id, odrive::kStateIdle, &f);
    return encoded && send(f);
  }

  void on_heartbeat(const odrive::Heartbeat& hb, std::int64_t stamp_us, std::int64_t now_us) {
    // A heartbeat received before arm() (its kernel timestamp is older; read in a later drain)
    // was sent before the drive saw the arm sequence: it neither confirms arming nor counts
    // as monitoring for this sequence.
    const bool since_arm = stamp_us >= arm_started_us_;
    if (since_arm) heartbeat_seen_ = true;
    on_heartbeat_at(stamp_us);
    drive_error_ = hb.axis_error;
    drive_state_ = hb.axis_state;
    if (hb.axis_state == odrive::kStateIdle) confirm_stop(stamp_us);  // the stop took effect
    if (state_ == DriveState::arming && probing_) {
      if (since_arm) on_probe_heartbeat(hb, now_us);
    } else if (state_ == DriveState::arming) {
      if (since_arm && hb.axis_error == 0 && hb.axis_state == odrive::kStateClosedLoop) {
        state_ = DriveState::armed;
      }
    } else if (state_ == DriveState::armed) {
      if (hb.axis_error != 0) {
        latch_fault(kDriveFaultDriveError, now_us);
      } else if (hb.axis_state != odrive::kStateClosedLoop) {
        latch_fault(kDriveFaultUnexpectedState, now_us);
      }
    }
  }

  /// Clear_Errors, Set_Controller_Mode, [Set_Limits], Set_Input_Vel(0), Set_Axis_State(8):
  /// of arm(), and again after the watchdog proof. False if a frame could not be sent.
  bool send_arm_sequence() {
    CanFrame f;
    bool sent = odrive::encode_clear_errors(config_.node_id, &f) && send(f);
    sent = odrive::encode_set_controller_mode(config_.node_id, odrive::kControlVelocity,
                                              config_.input_mode, &f) && send(f) && sent;
    if (config_.current_limit_a > 0.f && config_.vel_limit_turns_per_s > 0.f) {
      sent = odrive::encode_set_limits(config_.node_id, config_.vel_limit_turns_per_s,
                                       config_.current_limit_a, &f) && send(f) && sent;
    }
    sent = odrive::encode_set_input_vel(config_.node_id, 0.f, 0.f, &f) && send(f) && sent;
    sent = odrive::encode_set_axis_state(config_.node_id, odrive::kStateClosedLoop, &f) &&
           send(f) && sent;
    return sent;
  }

  /// A heartbeat (received since arm()) during the watchdog proof. Before closed loop was
  /// reported, errors are ignored (an old one, sent before Clear_Errors); after it, the trip
  /// (watchdog bit and IDLE) proves the watchdog, anything else leaving closed loop is a fault.
  void on_probe_heartbeat(const odrive::Heartbeat& hb, std::int64_t now_us) {
    const bool trip = (hb.axis_error & config_.watchdog_error_bit) != 0 && hb.axis_state == odrive::kStateIdle;
    if (!proof_closed_loop_) {
      if (hb.axis_error == 0 && hb.axis_state == odrive::kStateClosedLoop) proof_closed_loop_ = true;
      else if (trip) proof_trip_ = true;
      return;
    }
    if (trip) {
      proof_ = WatchdogProof::proven;  // poll() arms for real
    } else if (hb.axis_error != 0) {
      latch_fault(kDriveFaultDriveError, now_us);
    } else if (hb.axis_state != odrive::kStateClosedLoop) {
      latch_fault(kDriveFaultUnexpectedState, now_us);
    }
  }

  OdriveDriveConfig config_;
  bool heartbeat_seen_ = false;   // since the last arm()
  bool probing_ = false;          // arming, the watchdog proof running: nothing to the axis
  WatchdogProof proof_ = WatchdogProof::off;
  std::int64_t proof_started_us_ = 0;
  std::int64_t proof_deadline_us_ = 0;  // arm() + watchdog_timeout_us + heartbeat_timeout_us
  std::int64_t proof_us_ = 0;
  bool proof_closed_loop_ = false;  // a heartbeat since arm() said closed loop, no error
  bool proof_trip_ = false;         // a trip heartbeat before that
};

}  // namespace roam::port

#endif  // ROAM_PORT_ODRIVE_DRIVE_HPP_INCLUDED
