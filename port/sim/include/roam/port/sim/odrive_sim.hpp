// roam/port/sim/odrive_sim.hpp — simulated ODrive axes speaking CAN Simple on any Transport: the
// drive side of the unit tests (loopback) and of `roam drive-sim` (SocketCAN). No heap. Target
// roam::port_sim: a test and tool model, not part of the headers a firmware includes.
//
//   roam::port::OdriveSimConfig c;  c.node_id = 0;  c.watchdog_timeout_us = 200'000;
//   roam::port::OdriveSim<2> sim;   sim.axis(0).configure(c);  ...
//   sim.poll(transport, now_us);    // drain commands, advance the physics, send what is due
//
// Model of one axis (ODrive fw 0.5.x behaviour, simplified):
//  - states IDLE and CLOSED_LOOP_CONTROL. Set_Axis_State(8) enters closed loop only without
//    an axis error (else the request is refused: INVALID_STATE); calibration requests finish
//    at once (→ IDLE); other values set INVALID_STATE. Entering closed loop zeroes input_vel
//    and feeds the watchdog.
//  - velocity mode: the velocity follows the input (clamped to vel_limit) with a first-order
//    lag (vel_time_constant_s) and an acceleration limit; the position integrates it (the
//    motor of plant.hpp). In
//    IDLE, or another control mode, the target is 0 (IDLE: the motor coasts down).
//  - cyclic Heartbeat every heartbeat_period_us (100 ms) and Encoder_Estimates every
//    encoder_period_us (10 ms), the ODrive defaults; late ticks are not sent in a burst.
//  - watchdog (watchdog_timeout_us > 0): every message addressed to the axis feeds it (as
//    can_simple.cpp does); expiry in closed loop sets WATCHDOG_TIMER_EXPIRED and goes IDLE.
//  - Estop sets ESTOP_REQUESTED and goes IDLE; Clear_Errors clears the error.
//  - fault injection: stop heartbeats, stop estimates, go silent (send nothing), report an
//    axis error.
//  - a hand (kinesthetic teaching, `roam drive-sim --play`): move_by_hand() sets the position
//    and velocity of an axis that holds no torque (any state but closed loop); the estimates
//    report them. In closed loop the motor holds: nothing changes. limit_position(): end stops.
// Malformed frames addressed to the axis are counted and ignored.
#ifndef ROAM_PORT_SIM_ODRIVE_SIM_HPP_INCLUDED
#define ROAM_PORT_SIM_ODRIVE_SIM_HPP_INCLUDED

#include <cmath>
#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/schedule.hpp"
#include "roam/port/sim/drain.hpp"
#include "roam/port/sim/plant.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

struct OdriveSimConfig {
  std::uint8_t node_id = 0;
  double vel_time_constant_s = 0.02;
  double accel_limit_turns_per_s2 = 50.0;
  double vel_limit_turns_per_s = 10.0;
  std::int64_t heartbeat_period_us = 100'000;
  std::int64_t encoder_period_us = 10'000;
  std::int64_t watchdog_timeout_us = 0;   // 0: disabled (the ODrive default; enable it!)
  double initial_pos_turns = 0.0;
};

struct OdriveSimCounters {
  std::uint64_t commands = 0;
  std::uint64_t malformed = 0;
  std::uint64_t watchdog_expiries = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t estimates_sent = 0;
  std::uint64_t tx_failures = 0;
};

/// What changed in the last poll, for a log line (bits).
enum OdriveSimEvent : std::uint32_t {
  kSimEventNone = 0,
  kSimEventClosedLoop = 1u << 0,
  kSimEventIdle = 1u << 1,
  kSimEventWatchdog = 1u << 2,
  kSimEventError = 1u << 3,
  kSimEventEstop = 1u << 4,
  kSimEventCleared = 1u << 5,
};

class OdriveSimAxis {
 public:
  void configure(const OdriveSimConfig& c) {
    config_ = c;
    // Only the position is set: the motor keeps its velocity.
    plant_.set_pos(std::isfinite(c.initial_pos_turns) ? c.initial_pos_turns : 0.0);
    vel_limit_ = c.vel_limit_turns_per_s;
    plant_.restart_clock();
  }
  const OdriveSimConfig& config() const { return config_; }

  /// True if the frame was addressed to this axis.
  bool on_frame(const CanFrame& f, std::int64_t now_us) {
    if ((f.flags & kFlagExtended) || f.id > kCanStandardIdMask ||
        odrive::node_of(f.id) != config_.node_id) {
      return false;
    }
    if (f.flags & kFlagRemote) return true;  // RTR requests: the cyclic messages cover them
    const std::uint8_t cmd = odrive::command_of(f.id);
    if (cmd == odrive::kHeartbeat || cmd == odrive::kEncoderEstimates) return true;  // our own
    advance(now_us);
    bool ok = true;
    switch (cmd) {
      case odrive::kSetAxisState: {
        std::uint32_t s = 0;
        ok = odrive::decode_set_axis_state(f, &s) == odrive::Decode::ok;
        if (ok) request_state(s);
        break;
      }
      case odrive::kSetControllerMode: {
        std::int32_t cm = 0, im = 0;
        ok = odrive::decode_set_controller_mode(f, &cm, &im) == odrive::Decode::ok;
        if (ok) { control_mode_ = cm; input_mode_ = im; }
        break;
      }
      case odrive::kSetInputVel: {
        float v = 0.f, t = 0.f;
        ok = odrive::decode_set_input_vel(f, &v, &t) == odrive::Decode::ok;
        if (ok) input_vel_ = double(v);
        break;
      }
      case odrive::kSetLimits: {
        float v = 0.f, c = 0.f;
        ok = odrive::decode_set_limits(f, &v, &c) == odrive::Decode::ok;
        if (ok && v > 0.f) vel_limit_ = double(v);
        break;
      }
      case odrive::kEstop:
        ok = odrive::decode_no_payload(f, odrive::kEstop) == odrive::Decode::ok;
        if (ok) {
          axis_error_ |= odrive::kAxisErrorEstopRequested;
          go_idle();
          events_ |= kSimEventEstop;
        }
        break;
      case odrive::kClearErrors:
        ok = odrive::decode_no_payload(f, odrive::kClearErrors) == odrive::Decode::ok;
        if (ok && axis_error_ != 0) {
          axis_error_ = 0;
          events_ |= kSimEventCleared;
        }
        break;
      default:
        break;  // messages this model does not implement: still "addressed to the axis"
    }
    if (!ok) {
      ++counters_.malformed;
      return true;
    }
    ++counters_.commands;
    last_feed_us_ = now_us;  // can_simple.cpp feeds the watchdog on every message to the axis
    return true;
  }

  /// Advances the physics to now_us, checks the watchdog, sends the cyclic messages due.
  void step(std::int64_t now_us, Transport& tx) {
    advance(now_us);
    if (config_.watchdog_timeout_us > 0 && state_ == odrive::kStateClosedLoop &&
        now_us - last_feed_us_ > config_.watchdog_timeout_us) {
      axis_error_ |= odrive::kAxisErrorWatchdogTimerExpired;
      ++counters_.watchdog_expiries;
      go_idle();
      events_ |= kSimEventWatchdog;
    }
    if (!have_schedule_) {
      next_hb_us_ = now_us;
      next_enc_us_ = now_us;
      have_schedule_ = true;
    }
    if (now_us >= next_enc_us_) {
      if (!silent_ && estimates_) {
        CanFrame f;
        if (odrive::encode_encoder_estimates(config_.node_id, float(plant_.pos()),
                                             float(plant_.vel()), &f)) {
          send(tx, f, &counters_.estimates_sent);
        }
      }
      next_enc_us_ = reschedule(next_enc_us_, config_.encoder_period_us, now_us);
    }
    if (now_us >= next_hb_us_) {
      if (!silent_ && heartbeats_) {
        odrive::Heartbeat hb;
        hb.axis_error = axis_error_;
        hb.axis_state = std::uint8_t(state_);
        CanFrame f;
        if (odrive::encode_heartbeat(config_.node_id, hb, &f)) send(tx, f, &counters_.heartbeats_sent);
      }
      next_hb_us_ = reschedule(next_hb_us_, config_.heartbeat_period_us, now_us);
    }
  }

  /// A hand moves the unpowered motor to pos_turns at vel_turns_per_s (after advancing to
  /// now_us). False, and nothing changes, in closed loop (the motor holds) or for a non-finite
  /// value.
  bool move_by_hand(double pos_turns, double vel_turns_per_s, std::int64_t now_us) {
    advance(now_us);
    if (state_ == odrive::kStateClosedLoop || !std::isfinite(pos_turns) || !std::isfinite(vel_turns_per_s)) {
      return false;
    }
    plant_.set_state(pos_turns, vel_turns_per_s);
    return true;
  }

  /// End stops (a joint's hard limits, `roam drive-sim --robot`): after advancing to now_us,
  /// a position beyond [lo_turns, hi_turns] is put back on the stop and the velocity into it
  /// zeroed. True if it was beyond.
  bool limit_position(double lo_turns, double hi_turns, std::int64_t now_us) {
    advance(now_us);
    const double p = plant_.pos(), v = plant_.vel();
    if (p < lo_turns) plant_.set_state(lo_turns, v > 0.0 ? v : 0.0);
    else if (p > hi_turns) plant_.set_state(hi_turns, v < 0.0 ? v : 0.0);
    else return false;
    return true;
  }

  // ---- fault injection ----
  void set_heartbeats(bool on) { heartbeats_ = on; }
  void set_silent(bool on) { silent_ = on; }
  void set_estimates(bool on) { estimates_ = on; }
  void inject_error(std::uint32_t error) {
    axis_error_ |= error;
    go_idle();
    events_ |= kSimEventError;
  }

  // ---- observation ----
  std::uint32_t state() const { return state_; }
  std::uint32_t axis_error() const { return axis_error_; }
  double pos_turns() const { return plant_.pos(); }
  double vel_turns_per_s() const { return plant_.vel(); }
  double input_vel() const { return input_vel_; }
  double vel_limit() const { return vel_limit_; }
  std::int32_t control_mode() const { return control_mode_; }
  const OdriveSimCounters& counters() const { return counters_; }
  /// Events since the last call (OdriveSimEvent bits).
  std::uint32_t take_events() {
    const std::uint32_t e = events_;
    events_ = 0;
    return e;
  }

 private:
  // A period ≤ 0 sends once a second.
  static std::int64_t reschedule(std::int64_t due, std::int64_t period, std::int64_t now) {
    return period > 0 ? next_due(due, period, now) : saturating_add(now, 1'000'000);
  }

  void request_state(std::uint32_t s) {
    if (s == odrive::kStateClosedLoop) {
      if (axis_error_ != 0) return;  // refused: the error must be cleared first
      if (state_ != odrive::kStateClosedLoop) {
        state_ = odrive::kStateClosedLoop;
        input_vel_ = 0.0;
        events_ |= kSimEventClosedLoop;
      }
    } else if (s == odrive::kStateIdle || s == odrive::kStateFullCalibration ||
               s == odrive::kStateMotorCalibration || s == odrive::kStateEncoderIndexSearch ||
               s == odrive::kStateEncoderOffsetCalibration) {
      go_idle();
    } else {
      axis_error_ |= odrive::kAxisErrorInvalidState;
      go_idle();
      events_ |= kSimEventError;
    }
  }

  void go_idle() {
    if (state_ != odrive::kStateIdle) events_ |= kSimEventIdle;
    state_ = odrive::kStateIdle;
    input_vel_ = 0.0;
  }

  void advance(std::int64_t now_us) {
    if (!plant_.advance(now_us, [this](double h) { substep(h); })) last_feed_us_ = now_us;
  }
  void substep(double h) {
    sim::PlantInput in;
    in.tau_s = sim::VelocityPlant::kCoastTimeConstantS;
    if (state_ == odrive::kStateClosedLoop && control_mode_ == odrive::kControlVelocity) {
      in.target = input_vel_ > vel_limit_ ? vel_limit_ : (input_vel_ < -vel_limit_ ? -vel_limit_ : input_vel_);
      in.tau_s = config_.vel_time_constant_s;
    }
    in.accel = config_.accel_limit_turns_per_s2;
    in.limited = state_ == odrive::kStateClosedLoop;
    plant_.integrate(h, in);
  }

  void send(Transport& tx, const CanFrame& f, std::uint64_t* sent) {
    if (tx.send(f) == TxStatus::ok) {
      ++*sent;
    } else {
      ++counters_.tx_failures;
    }
  }

  OdriveSimConfig config_;
  std::uint32_t state_ = odrive::kStateIdle;
  std::uint32_t axis_error_ = 0;
  std::int32_t control_mode_ = odrive::kControlVelocity;  // fw 0.5 default: position; tests arm it
  std::int32_t input_mode_ = odrive::kInputPassthrough;
  double input_vel_ = 0.0;
  double vel_limit_ = 10.0;
  sim::VelocityPlant plant_;
  std::int64_t last_feed_us_ = 0;
  std::int64_t next_hb_us_ = 0;
  std::int64_t next_enc_us_ = 0;
  bool have_schedule_ = false;
  bool heartbeats_ = true;
  bool silent_ = false;
  bool estimates_ = true;
  std::uint32_t events_ = 0;
  OdriveSimCounters counters_;
};

/// Up to kMaxAxes simulated axes on one transport (set_axis_count: how many are in use).
template <int kMaxAxes>
class OdriveSim {
 public:
  static constexpr int kMaxFramesPerPoll = sim::kMaxFramesPerPoll;

  void set_axis_count(int n) { count_ = n < 0 ? 0 : (n > kMaxAxes ? kMaxAxes : n); }
  int axis_count() const { return count_; }

  OdriveSimAxis& axis(int i) { return axes_[i]; }
  const OdriveSimAxis& axis(int i) const { return axes_[i]; }

  /// Drains the transport (frames to no axis are counted), then steps every axis.
  void poll(Transport& transport, std::int64_t now_us) {
    sim::drain(transport, [&](const CanFrame& f) {
      bool claimed = false;
      for (int i = 0; i < count_; ++i) claimed = axes_[i].on_frame(f, now_us) || claimed;
      if (!claimed) ++unknown_frames_;
    });
    for (int i = 0; i < count_; ++i) axes_[i].step(now_us, transport);
  }
  std::uint64_t unknown_frames() const { return unknown_frames_; }

 private:
  OdriveSimAxis axes_[kMaxAxes];
  int count_ = kMaxAxes;
  std::uint64_t unknown_frames_ = 0;
};

}  // namespace roam::port

#endif  // ROAM_PORT_SIM_ODRIVE_SIM_HPP_INCLUDED
