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
//  - the safe stop is Set_Input_Vel(0, 0) then Set_Axis_State(IDLE).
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

class OdriveDrive final : public VelocityDrive {
 public:
  OdriveDrive(Transport& transport, const OdriveDriveConfig& config)
      : transport_(transport), config_(config) {}

  bool on_frame(const CanFrame& frame, std::int64_t now_us) override {
    if ((frame.flags & kFlagExtended) || frame.id > kCanStandardIdMask ||
        odrive::node_of(frame.id) != config_.node_id) {
      return false;
    }
    if (!is_classic_standard_data(frame)) {  // RTR or FD with this node's ID
      ++counters_.malformed_frames;
      return true;
    }
    const std::int64_t stamp = frame.timestamp_us > 0 && frame.timestamp_us <= now_us
                                   ? frame.timestamp_us
                                   : now_us;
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
        ++counters_.feedback_frames;
        pos_turns_ = double(e.pos_turns);
        vel_turns_per_s_ = double(e.vel_turns_per_s);
        position_stamp_us_ = stamp;
        has_position_ = true;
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
    faults_ = kDriveFaultNone;
    state_ = DriveState::arming;
    arm_started_us_ = now_us;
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

  bool command(double vel_turns_per_s, std::int64_t /*now_us*/) override {
    if (state_ != DriveState::armed && state_ != DriveState::arming) return false;
    // While arming only zero goes out (it keeps a drive-side watchdog fed by a live host).
    if (state_ == DriveState::arming) vel_turns_per_s = 0.0;
    CanFrame f;
    if (!std::isfinite(vel_turns_per_s) || std::fabs(vel_turns_per_s) > 3.0e38) return false;
    if (!odrive::encode_set_input_vel(config_.node_id, float(vel_turns_per_s), 0.f, &f)) {
      return false;
    }
    if (!send(f)) return false;
    ++counters_.commands_sent;
    return true;
  }

  void disarm(std::int64_t /*now_us*/) override {
    safe_stop();
    if (state_ != DriveState::fault) state_ = DriveState::disarmed;
  }

  void latch_fault(std::uint32_t fault, std::int64_t /*now_us*/) override {
    faults_ |= fault;
    if (state_ != DriveState::fault) {
      ++counters_.faults_latched;
      state_ = DriveState::fault;
      safe_stop();
    }
  }

  DriveFeedback feedback(std::int64_t now_us) const override {
    DriveFeedback fb;
    fb.pos_turns = pos_turns_;
    fb.vel_turns_per_s = vel_turns_per_s_;
    fb.position_age_us = has_position_ ? now_us - position_stamp_us_ : kAgeNever;
    fb.heartbeat_age_us = heartbeat_ever_ ? now_us - heartbeat_stamp_us_ : kAgeNever;
    fb.state = state_;
    fb.faults = faults_;
    fb.drive_error = axis_error_;
    fb.drive_state = axis_state_;
    return fb;
  }
  const DriveCounters& counters() const override { return counters_; }
  std::uint8_t node_id() const { return config_.node_id; }

 private:
  void on_heartbeat(const odrive::Heartbeat& hb, std::int64_t stamp_us, std::int64_t now_us) {
    ++counters_.heartbeats;
    // A heartbeat received before arm() (its kernel timestamp is older; read in a later drain)
    // was sent before the drive saw the arm sequence: it neither confirms arming nor counts
    // as monitoring for this sequence.
    const bool since_arm = stamp_us >= arm_started_us_;
    if (since_arm) heartbeat_seen_ = true;
    heartbeat_ever_ = true;
    heartbeat_stamp_us_ = stamp_us;
    axis_error_ = hb.axis_error;
    axis_state_ = hb.axis_state;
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

  void safe_stop() {
    CanFrame f;
    if (odrive::encode_set_input_vel(config_.node_id, 0.f, 0.f, &f)) send(f);
    if (odrive::encode_set_axis_state(config_.node_id, odrive::kStateIdle, &f)) send(f);
  }

  bool send(const CanFrame& f) {
    if (transport_.send(f) == TxStatus::ok) return true;
    ++counters_.tx_failures;
    return false;
  }

  Transport& transport_;
  OdriveDriveConfig config_;
  DriveState state_ = DriveState::disarmed;
  std::uint32_t faults_ = kDriveFaultNone;
  DriveCounters counters_;
  std::int64_t arm_started_us_ = 0;
  std::int64_t heartbeat_stamp_us_ = 0;
  bool heartbeat_seen_ = false;   // since the last arm()
  bool heartbeat_ever_ = false;
  std::uint32_t axis_error_ = 0;
  std::uint32_t axis_state_ = 0;
  double pos_turns_ = 0.0;
  double vel_turns_per_s_ = 0.0;
  std::int64_t position_stamp_us_ = 0;
  bool has_position_ = false;
};

}  // namespace roam::port

#endif  // ROAM_PORT_ODRIVE_DRIVE_HPP_INCLUDED
