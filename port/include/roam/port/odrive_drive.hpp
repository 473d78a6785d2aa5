// roam/port/odrive_drive.hpp — one ODrive axis (CAN Simple) as a roam::port::VelocityDrive.
//
//   roam::port::OdriveDriveConfig cfg;
//   cfg.node_id = 0;
//   cfg.heartbeat_timeout_us = 250'000;           // 2.5 × the ODrive default 100 ms period
//   roam::port::OdriveDrive x(transport, cfg);
//   x.arm(now);   // Clear_Errors, Set_Controller_Mode(VELOCITY, PASSTHROUGH), [Set_Limits],
//                 // Set_Input_Vel(0), Set_Axis_State(CLOSED_LOOP_CONTROL)
//   ...           // armed once a heartbeat says CLOSED_LOOP_CONTROL with no error
//
// Behaviour (the VelocityDrive contracts, plus):
//  - arming: heartbeats carrying an error are ignored while arming (one may have been sent
//    before the drive saw Clear_Errors), and so are heartbeats received (frame timestamp)
//    before arm(); the drive must confirm within arm_timeout_us.
//  - armed: a heartbeat with an axis error or a state other than CLOSED_LOOP_CONTROL latches
//    a fault (drive-error / unexpected-state); no heartbeat for heartbeat_timeout_us latches
//    heartbeat-lost (counted in heartbeat_misses). Monitoring starts at arm().
//  - command(): Set_Input_Vel(v, 0); while arming Set_Input_Vel(0, 0). A non-finite value or
//    one beyond a float's range never reaches the wire: non-finite is latched.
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
#include "roam/port/transport.hpp"

namespace roam::port {

struct OdriveDriveConfig {
  std::uint8_t node_id = 0;
  std::int64_t heartbeat_timeout_us = 250'000;
  std::int64_t arm_timeout_us = 1'000'000;
  std::int32_t input_mode = odrive::kInputPassthrough;
  /// Drive-side limits sent with Set_Limits while arming (S8); 0 current: don't send.
  float vel_limit_turns_per_s = 0.f;
  float current_limit_a = 0.f;
};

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
    if (state_ == DriveState::arming && now_us - arm_started_us_ > config_.arm_timeout_us) {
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
    if (!sent) latch_fault(kDriveFaultTx, now_us);
    return sent;
  }

  void disarm(std::int64_t now_us) override {
    begin_stop(now_us);
    run_stop(false);
    end_disarm();
  }

  std::uint8_t node_id() const { return config_.node_id; }

 private:
  friend class DriveBase<OdriveDrive>;

  // ---- DriveBase ----
  /// Set_Input_Vel is accepted in any state: the zeros while arming go out at once.
  bool ready_for_setpoints() const { return true; }
  /// What a float carries (the encoder refuses the rest).
  bool can_carry(double vel_turns_per_s) const {
    return std::isfinite(vel_turns_per_s) && std::fabs(vel_turns_per_s) <= 3.0e38;
  }
  bool send_velocity(double vel_turns_per_s) {
    CanFrame f;
    return odrive::encode_set_input_vel(config_.node_id, float(vel_turns_per_s), 0.f, &f) && send(f);
  }
  /// Set_Input_Vel(0, 0), then Set_Axis_State(IDLE); also the disarm sequence.
  void safe_stop(std::int64_t /*now_us*/) { run_stop(true); }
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
    if (state_ == DriveState::arming) {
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

  OdriveDriveConfig config_;
  bool heartbeat_seen_ = false;   // since the last arm()
};

}  // namespace roam::port

#endif  // ROAM_PORT_ODRIVE_DRIVE_HPP_INCLUDED
