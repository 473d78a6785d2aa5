// roam/port/drive_base.hpp — the protocol-neutral half of every VelocityDrive adapter: the
// state and its latched faults, the feedback and heartbeat timestamps, sending with counting,
// and command() as drive.hpp's contract defines it. An adapter (odrive_drive.hpp,
// cia402_drive.hpp) derives from DriveBase<itself> and supplies only the protocol:
//
//   class MyDrive final : public DriveBase<MyDrive> {
//     friend class DriveBase<MyDrive>;
//     bool ready_for_setpoints() const;        // arming: may a (zero) setpoint go out yet?
//     bool can_carry(double vel) const;        // finite and within what the protocol carries
//     bool send_velocity(double vel);          // encode the setpoint and send() it
//     void safe_stop(std::int64_t now_us);     // once, on entering the fault state
//     int stop_frame_count() const;            // the stop sequence: frame 0 the zero, then
//     bool send_stop_frame(int i);             //   the disable frames (idle, 402 commands, NMT)
//     ...on_frame, poll, arm, disarm (VelocityDrive)
//   };
//
// The stop (disarm() or a fault's safe stop) is a sequence of frames sent through
// run_stop(quick): frame 0 is the zero setpoint, the rest disable the drive. A frame the
// transport refuses is not forgotten: resend_stop() sends it in a later cycle (the streamer
// calls it each cycle after a stop, the zeros of every drive first), and the whole sequence
// again while the drive has not confirmed; the drive
// confirms the stop from its own state (ODrive heartbeat IDLE, CiA 402 NMT pre-operational or
// a statusword other than Operation enabled), received after the stop began: stop_status().
// A stop of a drive that was never armed or arming is sent once and not tracked.
//
// Static polymorphism (CRTP): no virtual call beyond the VelocityDrive interface itself, no
// heap, no exceptions; errors are the latched fault bits and the counters.
#ifndef ROAM_PORT_DRIVE_BASE_HPP_INCLUDED
#define ROAM_PORT_DRIVE_BASE_HPP_INCLUDED

#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

/// When the frame was received: its kernel timestamp if it has a usable one (positive, not
/// after now), else now.
constexpr std::int64_t reception_time_us(const CanFrame& frame, std::int64_t now_us) {
  return frame.timestamp_us > 0 && frame.timestamp_us <= now_us ? frame.timestamp_us : now_us;
}

template <class Adapter>
class DriveBase : public VelocityDrive {
 public:
  /// drive.hpp's contract: armed, or arming once the adapter is ready for setpoints; a value
  /// the protocol cannot carry latches non-finite (the safe stop goes out instead); while
  /// arming the value sent is zero.
  bool command(double vel_turns_per_s, std::int64_t now_us) override {
    if (state_ != DriveState::armed && !(state_ == DriveState::arming && self().ready_for_setpoints())) {
      return false;
    }
    if (!self().can_carry(vel_turns_per_s)) {
      latch_fault(kDriveFaultNonFinite, now_us);
      return false;
    }
    if (state_ == DriveState::arming) vel_turns_per_s = 0.0;  // only zero before confirmed
    if (!self().send_velocity(vel_turns_per_s)) return false;
    ++counters_.commands_sent;
    return true;
  }

  void latch_fault(std::uint32_t fault, std::int64_t now_us) override {
    faults_ |= fault;
    if (state_ != DriveState::fault) {
      ++counters_.faults_latched;
      begin_stop(now_us);
      state_ = DriveState::fault;
      self().safe_stop(now_us);
    }
  }

  void stop_zero(std::int64_t now_us) override {
    begin_stop(now_us);
    if (stop_status_ != StopStatus::pending) return;  // untracked: disarm() sends it as before
    stop_quick_ = false;
    send_stop_frames(true, false);
    zero_sent_us_ = now_us;  // the disarm()/latch_fault() that follows now sends the rest
  }

  void resend_stop(bool zero_part, bool restart) override {
    if (stop_status_ != StopStatus::pending) return;
    if (restart) stop_unsent_ = all_stop_frames();
    const std::uint32_t before = stop_unsent_;
    send_stop_frames(zero_part, !zero_part);
    if ((before & 1u) && !(stop_unsent_ & 1u)) stop_unsent_ |= ~1u;  // a zero again: its disable follows
    counters_.stop_frames_resent += std::uint64_t(popcount(before & ~stop_unsent_));
  }

  StopStatus stop_status() const override { return stop_status_; }

  DriveFeedback feedback(std::int64_t now_us) const override {
    DriveFeedback fb;
    fb.pos_turns = pos_turns_;
    fb.vel_turns_per_s = vel_turns_per_s_;
    fb.position_age_us = has_position_ ? now_us - position_stamp_us_ : kAgeNever;
    fb.heartbeat_age_us = heartbeat_ever_ ? now_us - heartbeat_stamp_us_ : kAgeNever;
    fb.state = state_;
    fb.faults = faults_;
    fb.drive_error = drive_error_;
    fb.drive_state = drive_state_;
    return fb;
  }
  const DriveCounters& counters() const override { return counters_; }

 protected:
  explicit DriveBase(Transport& transport) : transport_(transport) {}
  ~DriveBase() = default;

  /// Starts an arm sequence: faults cleared, state arming, the arm time noted.
  void begin_arm(std::int64_t now_us) {
    faults_ = kDriveFaultNone;
    state_ = DriveState::arming;
    arm_started_us_ = now_us;
    stop_status_ = StopStatus::none;
    stop_unsent_ = 0;
    zero_sent_us_ = INT64_MIN;
  }
  /// A stop begins (before the state changes): tracked if the drive was arming or armed. Right
  /// after stop_zero() at the same time it continues that stop (its zero is not sent again);
  /// any other stop sends its whole sequence, even at the instant of an earlier one.
  void begin_stop(std::int64_t now_us) {
    if (zero_sent_us_ == now_us) {
      zero_sent_us_ = INT64_MIN;
      return;
    }
    const bool active = state_ == DriveState::arming || state_ == DriveState::armed;
    if (active || stop_status_ == StopStatus::pending) {
      if (stop_status_ != StopStatus::pending) stop_started_us_ = now_us;
      stop_status_ = StopStatus::pending;
    }
    stop_unsent_ = all_stop_frames();
  }
  /// Sends the frames of the stop sequence not sent yet (frame 0, the zero, unless
  /// stop_zero() sent it), in order; refused ones stay for resend_stop() when the stop is
  /// tracked. quick: the fault variant.
  void run_stop(bool quick) {
    stop_quick_ = quick;
    send_stop_frames(true, true);
    if (stop_status_ != StopStatus::pending) stop_unsent_ = 0;  // untracked: sent once
  }
  /// The drive reports its stopped state, in a frame received at stamp_us.
  void confirm_stop(std::int64_t stamp_us) {
    if (stop_status_ == StopStatus::pending && stamp_us >= stop_started_us_) {
      stop_status_ = StopStatus::confirmed;
    }
  }
  /// After the adapter's disarm frames: disarmed, unless a fault stays latched.
  void end_disarm() {
    if (state_ != DriveState::fault) state_ = DriveState::disarmed;
  }
  /// A decoded position/velocity estimate, received at stamp_us.
  void on_position(double pos_turns, double vel_turns_per_s, std::int64_t stamp_us) {
    ++counters_.feedback_frames;
    pos_turns_ = pos_turns;
    vel_turns_per_s_ = vel_turns_per_s;
    position_stamp_us_ = stamp_us;
    has_position_ = true;
  }
  /// A decoded heartbeat, received at stamp_us.
  void on_heartbeat_at(std::int64_t stamp_us) {
    ++counters_.heartbeats;
    heartbeat_ever_ = true;
    heartbeat_stamp_us_ = stamp_us;
  }
  /// Sends; a refused frame is counted in tx_failures.
  bool send(const CanFrame& f) {
    if (transport_.send(f) == TxStatus::ok) return true;
    ++counters_.tx_failures;
    return false;
  }

  DriveState state_ = DriveState::disarmed;
  std::uint32_t faults_ = kDriveFaultNone;
  DriveCounters counters_;
  std::int64_t arm_started_us_ = 0;
  std::int64_t heartbeat_stamp_us_ = 0;  ///< the last heartbeat (or the start of monitoring)
  bool heartbeat_ever_ = false;
  std::uint32_t drive_error_ = 0;        ///< DriveFeedback::drive_error
  std::uint32_t drive_state_ = 0;        ///< DriveFeedback::drive_state
  StopStatus stop_status_ = StopStatus::none;
  bool stop_quick_ = false;              ///< the stop sequence in progress is the fault variant
  std::uint32_t stop_unsent_ = 0;        ///< bit i: frame i of the stop sequence not sent yet
  std::int64_t stop_started_us_ = 0;     ///< the tracked stop began
  std::int64_t zero_sent_us_ = INT64_MIN;  ///< stop_zero() sent the zero of the stop at this time

 private:
  static constexpr std::uint32_t all_stop_frames() { return ~0u; }  // (the count may change with quick)
  void send_stop_frames(bool zero, bool rest) {
    const int n = self().stop_frame_count();
    for (int i = zero ? 0 : 1; i < (rest ? n : 1); ++i) {
      if ((stop_unsent_ & (1u << i)) && self().send_stop_frame(i)) stop_unsent_ &= ~(1u << i);
    }
  }

  static int popcount(std::uint32_t v) {
    int n = 0;
    for (; v != 0; v &= v - 1) ++n;
    return n;
  }

  Adapter& self() { return static_cast<Adapter&>(*this); }
  const Adapter& self() const { return static_cast<const Adapter&>(*this); }

  Transport& transport_;
  double pos_turns_ = 0.0;
  double vel_turns_per_s_ = 0.0;
  std::int64_t position_stamp_us_ = 0;
  bool has_position_ = false;
};

}  // namespace roam::port

#endif  // ROAM_PORT_DRIVE_BASE_HPP_INCLUDED
