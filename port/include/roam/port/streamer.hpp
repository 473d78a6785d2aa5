// roam/port/streamer.hpp — the fixed-rate velocity streamer: each cycle, the latest encoder
// estimates → task-space position → field (the core) → saturation and slew limits → one
// velocity command per axis. Protocol-neutral: it talks to VelocityDrive adapters.
//
//   struct MyField { bool operator()(const double* x, double* v) const; };  // false: fault
//   (or FieldVerdict operator()(...): a fault bit to latch, or the goal — an arm's field
//   decides its goal in task space while the streamer works in joint space)
//   roam::port::StreamerConfig<2> cfg;          // period, scaling, limits, timeouts, goal
//   cfg.turns_per_unit[0] = cfg.turns_per_unit[1] = 0.01;
//   roam::port::VelocityDrive* drives[2] = {&x_axis, &y_axis};
//   roam::port::Streamer<2, MyField> s(transport, drives, field, cfg);
//   const roam::port::StopReason why = s.run(clock, &stop_flag, duration_us);   // or step() yourself
//
// Per cycle (step(now_us)):
//  1. drain the transport (at most kMaxFramesPerCycle frames: a flood cannot stall the loop)
//     and hand every frame to the drives; frames no drive claims are counted (unknown IDs);
//  2. act on the bus (S7): a bus-off event, or the bus being off or down, latches bus-off;
//     tx_failure_limit refused sends in a row, or setpoint_timeout_us since the transport last
//     accepted a frame, latches tx-failure; error-passive for longer than setpoint_timeout_us
//     latches error-passive (S6, S12);
//  3. the host watchdog (S2): more than setpoint_timeout_us since the previous cycle means the
//     setpoints are not fresh: latch setpoint-timeout; a time before the previous cycle's (the
//     clock went backwards: every timeout would wait out the jump) latches clock-backwards;
//  4. drive timeouts (heartbeat, arming); any drive fault stops every drive (zero, then idle)
//     and the streamer latches: only rearm() (explicit) starts again (S10);
//  5. arming: zero to every drive until all confirm (an ODrive adapter proving its drive's
//     watchdog sends nothing until the proof passed: odrive_drive.hpp); running: x_k = pos_k / turns_per_unit_k +
//     offset_units_k; within goal_tolerance_units of the attractor → stop (goal); else
//     v = field(x), cmd_k = limit(v_k · turns_per_unit_k); a FieldVerdict's fault latches that
//     fault, its goal stops (goal). Feedback older than
//     stale_feedback_us is refused (S15): the target becomes 0 (counted) and after
//     feedback_timeout_us of it the streamer latches stale-feedback. A field fault or a
//     non-finite value gives zero and latches non-finite.
// Every command is finite, |cmd| ≤ max_vel_turns_per_s and |Δcmd| ≤ max_accel·Δt (Δt between
// the two cycles' times; none while time stands still). The one exception is the safe stop:
// its zero may break the slew limit, and the adapter follows it at once with idle / disable /
// quick stop. After a stop only zeros are sent until start() or rearm(), after a fault until
// rearm(), and a re-armed axis ramps from zero again (tests/port/test_failsafe.cpp).
// run() paces step() on Clock::sleep_until_us (absolute deadlines), counts overruns and skips
// missed cycles instead of catching up (S14), steps at once rather than sleep out a clock that
// went back during a cycle (that step latches), stops on the flag (SIGINT/SIGTERM), the
// duration, the goal or a fault, and always ends with the drives stopped (S9). A flag already
// set when run() is called arms nothing: run() returns stop_requested at once.
// A stop (or fault) sends every drive's zero first and the disables after; stop frames the
// transport refused go out again in the following step()s (or settle(), await_stop() after
// run()) until each drive confirms its stop or stop_timeout_us passes, or the interface is
// down (BusState::stopped: nothing can reach a drive): stop_status().
// No allocation, no exceptions; one thread.
#ifndef ROAM_PORT_STREAMER_HPP_INCLUDED
#define ROAM_PORT_STREAMER_HPP_INCLUDED

#include <atomic>
#include <cmath>
#include <cstdint>

#include "roam/port/clock.hpp"
#include "roam/port/cycle_stats.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/transport.hpp"
#include "roam/port/velocity_limiter.hpp"

namespace roam::port {

/// What a field may return instead of bool: a DriveFault bit to latch (none: carry on), or
/// that its goal is reached (stop: goal). Lets a field decide faults and the goal itself, e.g.
/// an arm (link-collision, joint-limit; the tool at the attractor).
struct FieldVerdict {
  std::uint32_t fault = kDriveFaultNone;
  bool goal = false;
};

namespace detail {
inline FieldVerdict field_verdict(bool ok) {
  FieldVerdict v;
  if (!ok) v.fault = kDriveFaultNonFinite;
  return v;
}
inline FieldVerdict field_verdict(FieldVerdict v) { return v; }
}  // namespace detail

template <int kAxes>
struct StreamerConfig {
  std::int64_t period_us = 2000;                // 500 Hz
  double turns_per_unit[kAxes] = {};            // task unit → motor turns (sign = direction)
  double offset_units[kAxes] = {};              // task position at 0 turns
  double max_vel_turns_per_s = 1.0;
  double max_accel_turns_per_s2 = 10.0;
  double attractor[kAxes] = {};                 // task space
  double goal_tolerance_units = 1.0;            // ≤ 0: never stop at the goal
  std::int64_t stale_feedback_us = 50'000;
  std::int64_t feedback_timeout_us = 250'000;
  std::int64_t setpoint_timeout_us = 100'000;
  /// Sustained send refusal (S12): this many refused sends in a row (cycles without one
  /// accepted frame), or setpoint_timeout_us since the last accepted one, latches tx-failure.
  std::uint32_t tx_failure_limit = 64;
  /// After a stop, the drives must confirm it (drive.hpp StopStatus) within this time; until
  /// then refused stop frames are sent again each cycle, and the whole stop every
  /// stop_resend_us.
  std::int64_t stop_timeout_us = 750'000;
  std::int64_t stop_resend_us = 250'000;  ///< > a heartbeat period: a confirming drive gets none
};

enum class StreamPhase : std::uint8_t { idle, arming, running, stopped, faulted };
enum class StopReason : std::uint8_t { none, goal_reached, duration, stop_requested, fault };

struct StreamerCounters {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;          ///< deadlines missed (skipped, not caught up)
  std::uint64_t stale_feedback = 0;    ///< cycles with refused (too old) feedback
  std::uint64_t field_faults = 0;
  std::uint64_t non_finite = 0;        ///< non-finite field outputs or positions
  std::uint64_t unknown_frames = 0;    ///< frames no drive claimed
  std::uint64_t frames = 0;
  std::uint64_t drain_limit_hits = 0;  ///< cycles that stopped draining at kMaxFramesPerCycle
  std::uint64_t commands_refused = 0;  ///< command() returned false while running
  std::uint64_t stop_cycles = 0;       ///< cycles spent waiting for the drives to confirm a stop
};

template <int kAxes>
struct CycleRecord {
  std::int64_t t_us = 0;
  StreamPhase phase = StreamPhase::idle;
  double x[kAxes] = {};                    // task-space position used
  double field[kAxes] = {};                // field output, task units/s
  double cmd_turns_per_s[kAxes] = {};      // what was sent
  std::int64_t max_position_age_us = 0;
  std::uint32_t faults = 0;
};

template <int kAxes, typename Field>
class Streamer {
  static_assert(kAxes >= 1, "at least one axis");

 public:
  static constexpr int kMaxFramesPerCycle = 1024;
  using CycleHook = void (*)(void* context, const CycleRecord<kAxes>& record);

  Streamer(Transport& transport, VelocityDrive* const (&drives)[kAxes], Field& field,
           const StreamerConfig<kAxes>& config)
      : transport_(transport), field_(field), config_(config) {
    configured_ = config.period_us > 0 && std::isfinite(config.goal_tolerance_units);
    for (int k = 0; k < kAxes; ++k) {
      drives_[k] = drives[k];
      configured_ = configured_ && drives[k] != nullptr &&
                    limiters_[k].configure(config.max_vel_turns_per_s, config.max_accel_turns_per_s2) &&
                    std::isfinite(config.turns_per_unit[k]) && config.turns_per_unit[k] != 0.0 &&
                    std::fabs(config.turns_per_unit[k]) < 1e12 &&
                    std::isfinite(config.offset_units[k]) && std::isfinite(config.attractor[k]);
    }
    bus_off_seen_ = transport.counters().bus_off_events;
  }

  /// All limits and scales valid; an unconfigured streamer never arms.
  bool configured() const { return configured_; }
  void set_cycle_hook(CycleHook hook, void* context) { hook_ = hook; hook_context_ = context; }

  /// Arms every drive (phase arming). From idle or stopped; from faulted use rearm().
  bool start(std::int64_t now_us) {
    if (!configured_ || phase_ == StreamPhase::arming || phase_ == StreamPhase::running ||
        phase_ == StreamPhase::faulted) {
      return false;
    }
    return arm_all(now_us);
  }
  /// The explicit re-arm after a latched fault (S10): clears it and arms again.
  bool rearm(std::int64_t now_us) {
    if (!configured_ || (phase_ != StreamPhase::faulted && phase_ != StreamPhase::stopped)) {
      return false;
    }
    faults_ = kDriveFaultNone;
    return arm_all(now_us);
  }
  /// Zero, then idle, on every drive (S9): every drive's zero first, then the disables; the
  /// drives then confirm (stop_status()), refused frames are sent again by the next steps.
  void stop(std::int64_t now_us, StopReason reason) {
    for (VelocityDrive* d : drives_) d->stop_zero(now_us);
    for (VelocityDrive* d : drives_) d->disarm(now_us);
    begin_settle(now_us);
    if (phase_ != StreamPhase::faulted) {
      phase_ = StreamPhase::stopped;
      reason_ = reason;
    }
  }

  void step(std::int64_t now_us) {
    CycleRecord<kAxes> rec;
    rec.t_us = now_us;
    drain(now_us);
    const bool active = phase_ == StreamPhase::arming || phase_ == StreamPhase::running;
    const TransportCounters& tc = transport_.counters();
    if (active) {
      const BusState bs = transport_.state();
      if (tc.bus_off_events != bus_off_seen_ || bs == BusState::bus_off || bs == BusState::stopped) {
        latch(kDriveFaultBusOff, true, now_us);
      }
      if (have_last_step_ && now_us - last_step_us_ > config_.setpoint_timeout_us) {
        latch(kDriveFaultSetpointTimeout, true, now_us);
      }
      // A clock going backwards voids every timeout (heartbeat, stale feedback, this
      // watchdog): they would wait out the jump before acting. Latch instead.
      if (have_last_step_ && now_us < last_step_us_) latch(kDriveFaultClock, true, now_us);
      check_tx(tc, bs, now_us);
    }
    bus_off_seen_ = tc.bus_off_events;
    tx_ok_seen_ = tc.tx_frames;
    tx_dropped_seen_ = tc.tx_dropped;
    if (settling_ && !active) resend_stops(now_us);
    for (VelocityDrive* d : drives_) d->poll(now_us);
    if (phase_ == StreamPhase::arming || phase_ == StreamPhase::running) {
      for (VelocityDrive* d : drives_) {
        const DriveFeedback fb = d->feedback(now_us);
        if (fb.state == DriveState::fault) latch(fb.faults, false, now_us);
      }
    }
    bool just_armed = false;  // this step's record still says arming: it carries no position
    if (phase_ == StreamPhase::arming) {
      bool all = true;
      for (VelocityDrive* d : drives_) {
        all = all && d->feedback(now_us).state == DriveState::armed;
        d->command(0.0, now_us);  // fresh zero: keeps armed drives' watchdogs fed
      }
      if (all) {
        phase_ = StreamPhase::running;
        just_armed = true;
        for (VelocityLimiter<double>& l : limiters_) l.reset(0.0);
        stale_since_us_ = -1;
      }
    } else if (phase_ == StreamPhase::running) {
      run_cycle(now_us, &rec);
    }
    ++counters_.cycles;
    last_step_us_ = now_us;
    have_last_step_ = true;
    rec.phase = just_armed ? StreamPhase::arming : phase_;
    rec.faults = faults_;
    last_ = rec;
    if (hook_ != nullptr) hook_(hook_context_, rec);
  }

  /// Paces step() every period_us until the goal, the duration (0: none), the stop flag or a
  /// fault; returns why it stopped. The drives are stopped on return.
  StopReason run(Clock& clock, const std::atomic<bool>* stop_flag, std::int64_t duration_us) {
    const std::int64_t t0 = clock.now_us();
    std::int64_t next = t0;
    std::int64_t prev_start = -1;
    if (stop_flag != nullptr && stop_flag->load(std::memory_order_relaxed) && phase_ != StreamPhase::arming &&
        phase_ != StreamPhase::running) {
      // Stopped before the start (a signal during the set-up): nothing is armed.
      if (phase_ != StreamPhase::faulted) {
        phase_ = StreamPhase::stopped;
        reason_ = StopReason::stop_requested;
      }
      return reason_;
    }
    if (!start(t0) && phase_ != StreamPhase::arming) {
      if (phase_ != StreamPhase::faulted) {
        phase_ = StreamPhase::faulted;
        reason_ = StopReason::fault;
      }
      stop(t0, StopReason::fault);
      return reason_;
    }
    for (;;) {
      const std::int64_t now = clock.now_us();
      latency_.add(now - next);
      if (prev_start >= 0) period_stats_.add(now - prev_start);
      prev_start = now;
      if (stop_flag != nullptr && stop_flag->load(std::memory_order_relaxed)) {
        step(now);
        stop(now, StopReason::stop_requested);
      } else if (duration_us > 0 && now - t0 >= duration_us) {
        step(now);
        stop(now, StopReason::duration);
      } else {
        step(now);
      }
      if (phase_ == StreamPhase::stopped || phase_ == StreamPhase::faulted) break;
      const std::int64_t end = clock.now_us();
      compute_.add(end - now);
      next += config_.period_us;
      if (end >= next) {  // overrun: skip the missed deadlines (don't catch up)
        const std::int64_t missed = (end - next) / config_.period_us + 1;
        counters_.overruns += std::uint64_t(missed);
        next += missed * config_.period_us;
      } else if (next - end > config_.period_us) {
        // The clock went back during this cycle: sleeping until the old deadline would wait
        // out the jump. Step again now; that step latches clock-backwards.
        next = end;
      }
      while (!clock.sleep_until_us(next)) {
        if (stop_flag != nullptr && stop_flag->load(std::memory_order_relaxed)) break;
      }
    }
    return reason_;
  }

  /// After run() (or a stop/fault under step()): paces settle() every period_us until every
  /// stopped drive confirms its stop or stop_timeout_us passes; refused stop frames go out
  /// again meanwhile. Returns stop_status(): confirmed, not_confirmed or none.
  StopStatus await_stop(Clock& clock) {
    for (std::int64_t t = clock.now_us(); settle(t); t = clock.now_us()) {
      clock.sleep_until_us(t + config_.period_us);
    }
    return stop_status();
  }

  /// One cycle of waiting for the stop's confirmation (what step() does once stopped or
  /// faulted, without the cycle record): drain, resend what is unconfirmed, poll. False when
  /// nothing is left to wait for.
  bool settle(std::int64_t now_us) {
    if (!settling_) return false;
    drain(now_us);
    resend_stops(now_us);
    for (VelocityDrive* d : drives_) d->poll(now_us);
    return settling_;
  }

  /// The last stop as the drives confirmed it: none (no armed drive was stopped), pending,
  /// confirmed (every stopped drive reported its stopped state), or not_confirmed (the stop
  /// timeout passed first). The value behind "drives idle after stop".
  StopStatus stop_status() const {
    if (stop_verdict_ == StopStatus::not_confirmed) return StopStatus::not_confirmed;
    bool any = false;
    for (const VelocityDrive* d : drives_) {
      const StopStatus st = d->stop_status();
      if (st == StopStatus::pending) return settling_ ? StopStatus::pending : StopStatus::not_confirmed;
      any = any || st != StopStatus::none;
    }
    return any ? StopStatus::confirmed : StopStatus::none;
  }
  /// How many drives confirmed the last stop.
  int stops_confirmed() const {
    int n = 0;
    for (const VelocityDrive* d : drives_) n += d->stop_status() == StopStatus::confirmed ? 1 : 0;
    return n;
  }

  StreamPhase phase() const { return phase_; }
  StopReason reason() const { return reason_; }
  /// Latched fault bits (DriveFault) of the streamer and its drives.
  std::uint32_t faults() const { return faults_; }
  const StreamerCounters& counters() const { return counters_; }
  const CycleRecord<kAxes>& last_record() const { return last_; }
  const CycleStats& latency() const { return latency_; }   ///< wake-up − deadline
  const CycleStats& compute() const { return compute_; }   ///< step() duration
  const CycleStats& period() const { return period_stats_; }  ///< start-to-start
  /// Task-space position of the latest feedback (not limited to running).
  void position(std::int64_t now_us, double* x) const {
    for (int k = 0; k < kAxes; ++k) {
      x[k] = drives_[k]->feedback(now_us).pos_turns / config_.turns_per_unit[k] + config_.offset_units[k];
    }
  }

 private:
  bool arm_all(std::int64_t now_us) {
    phase_ = StreamPhase::arming;
    reason_ = StopReason::none;
    have_last_step_ = false;
    settling_ = false;
    stop_verdict_ = StopStatus::none;
    tx_refused_run_ = 0;
    tx_ok_us_ = now_us;
    passive_since_us_ = -1;
    tx_ok_seen_ = transport_.counters().tx_frames;
    tx_dropped_seen_ = transport_.counters().tx_dropped;
    bool ok = true;
    for (VelocityDrive* d : drives_) ok = d->arm(now_us) && ok;
    return ok;
  }

  void drain(std::int64_t now_us) {
    CanFrame f;
    int n = 0;
    for (; n < kMaxFramesPerCycle; ++n) {
      if (transport_.receive(&f, 0) != RxStatus::frame) break;
      ++counters_.frames;
      bool claimed = false;
      for (VelocityDrive* d : drives_) claimed = d->on_frame(f, now_us) || claimed;
      if (!claimed) ++counters_.unknown_frames;
    }
    if (n == kMaxFramesPerCycle) ++counters_.drain_limit_hits;
  }

  // Host-side causes (bus-off, stale feedback, ...) latch in every drive; a drive's own fault
  // is already latched there, and the other drives are stopped (zero, then idle).
  void latch(std::uint32_t fault, bool host_cause, std::int64_t now_us) {
    faults_ |= fault;
    for (VelocityDrive* d : drives_) {  // every drive's zero first, the disables after
      if (d->feedback(now_us).state != DriveState::fault) d->stop_zero(now_us);
    }
    for (VelocityDrive* d : drives_) {
      const DriveFeedback fb = d->feedback(now_us);
      if (fb.state == DriveState::fault) {
        faults_ |= fb.faults;
      } else if (host_cause) {
        d->latch_fault(fault, now_us);
      } else {
        d->disarm(now_us);
      }
    }
    phase_ = StreamPhase::faulted;
    reason_ = StopReason::fault;
    begin_settle(now_us);
  }

  // Sustained send refusal and error-passive (S12, S16). The refusals counted are the
  // transport's (tx_dropped) in the cycles since one frame was last accepted (tx_frames).
  void check_tx(const TransportCounters& tc, BusState bs, std::int64_t now_us) {
    if (tc.tx_frames != tx_ok_seen_) {
      tx_refused_run_ = 0;
      tx_ok_us_ = now_us;
    } else {
      tx_refused_run_ += tc.tx_dropped - tx_dropped_seen_;
    }
    if (tx_refused_run_ > 0 && (tx_refused_run_ >= config_.tx_failure_limit ||
                                now_us - tx_ok_us_ > config_.setpoint_timeout_us)) {
      latch(kDriveFaultTx, true, now_us);
    }
    if (bs != BusState::error_passive) {
      passive_since_us_ = -1;
    } else if (passive_since_us_ < 0) {
      passive_since_us_ = now_us;
    } else if (now_us - passive_since_us_ > config_.setpoint_timeout_us) {
      latch(kDriveFaultErrorPassive, true, now_us);
    }
  }

  void begin_settle(std::int64_t now_us) {
    if (settling_) return;
    settling_ = true;
    settle_started_us_ = now_us;
    last_resend_us_ = now_us;
    settle_cycles_ = 0;
  }
  // Refused stop frames again (every drive's zero first), the whole stop every
  // stop_resend_us; ends with the drives' confirmation or the stop timeout (in time, or in
  // cycles: a clock going back cannot extend it).
  void resend_stops(std::int64_t now_us) {
    if (stop_status() != StopStatus::pending) {
      settling_ = false;
      return;
    }
    ++counters_.stop_cycles;
    ++settle_cycles_;
    const std::int64_t max_cycles = config_.stop_timeout_us / config_.period_us + 1;
    // An interface that is down (not a bus-off, which the controller may recover from) can
    // neither carry a resent stop nor bring a confirmation: no use waiting out the timeout.
    if (now_us - settle_started_us_ > config_.stop_timeout_us || settle_cycles_ > max_cycles ||
        transport_.state() == BusState::stopped) {
      settling_ = false;
      stop_verdict_ = StopStatus::not_confirmed;
      return;
    }
    const bool restart = now_us - last_resend_us_ >= config_.stop_resend_us || now_us < last_resend_us_;
    if (restart) last_resend_us_ = now_us;
    for (VelocityDrive* d : drives_) d->resend_stop(true, restart);
    for (VelocityDrive* d : drives_) d->resend_stop(false, false);
  }

  void run_cycle(std::int64_t now_us, CycleRecord<kAxes>* rec) {
    const double dt_s = have_last_step_ ? double(now_us - last_step_us_) * 1e-6 : 0.0;
    bool stale = false;
    bool bad = false;
    double err2 = 0.0;
    for (int k = 0; k < kAxes; ++k) {
      const DriveFeedback fb = drives_[k]->feedback(now_us);
      if (fb.position_age_us > rec->max_position_age_us) rec->max_position_age_us = fb.position_age_us;
      if (fb.position_age_us > config_.stale_feedback_us) stale = true;
      rec->x[k] = fb.pos_turns / config_.turns_per_unit[k] + config_.offset_units[k];
      if (!std::isfinite(rec->x[k])) bad = true;
      const double e = rec->x[k] - config_.attractor[k];
      err2 += e * e;
    }
    if (bad) {
      ++counters_.non_finite;
      latch(kDriveFaultNonFinite, true, now_us);
      return;
    }
    double target[kAxes] = {};
    if (stale) {
      ++counters_.stale_feedback;
      if (stale_since_us_ < 0) stale_since_us_ = now_us;
      if (now_us - stale_since_us_ > config_.feedback_timeout_us) {
        latch(kDriveFaultStaleFeedback, true, now_us);
        return;
      }
    } else {
      stale_since_us_ = -1;
      if (config_.goal_tolerance_units > 0.0 &&
          err2 <= config_.goal_tolerance_units * config_.goal_tolerance_units) {
        stop(now_us, StopReason::goal_reached);
        return;
      }
      double v[kAxes] = {};
      const FieldVerdict verdict = detail::field_verdict(field_(rec->x, v));
      if (verdict.fault == kDriveFaultNone && verdict.goal) {
        stop(now_us, StopReason::goal_reached);
        return;
      }
      bool finite = true;
      for (int k = 0; k < kAxes; ++k) finite = finite && std::isfinite(v[k]);
      if (verdict.fault != kDriveFaultNone || !finite) {
        ++counters_.field_faults;
        if (!finite) ++counters_.non_finite;
        latch(verdict.fault != kDriveFaultNone ? verdict.fault : kDriveFaultNonFinite, true, now_us);
        return;
      }
      for (int k = 0; k < kAxes; ++k) {
        rec->field[k] = v[k];
        target[k] = v[k] * config_.turns_per_unit[k];
      }
    }
    for (int k = 0; k < kAxes; ++k) {
      bool fault = false;
      const double cmd = limiters_[k].limit(target[k], dt_s, &fault);
      if (fault) {  // a non-finite product (huge field × scale)
        ++counters_.non_finite;
        latch(kDriveFaultNonFinite, true, now_us);
        return;
      }
      rec->cmd_turns_per_s[k] = cmd;
      if (!drives_[k]->command(cmd, now_us)) ++counters_.commands_refused;
    }
  }

  Transport& transport_;
  VelocityDrive* drives_[kAxes] = {};
  Field& field_;
  StreamerConfig<kAxes> config_;
  VelocityLimiter<double> limiters_[kAxes];
  bool configured_ = false;
  StreamPhase phase_ = StreamPhase::idle;
  StopReason reason_ = StopReason::none;
  std::uint32_t faults_ = kDriveFaultNone;
  StreamerCounters counters_;
  std::uint64_t bus_off_seen_ = 0;
  std::uint64_t tx_ok_seen_ = 0;
  std::uint64_t tx_dropped_seen_ = 0;
  std::uint64_t tx_refused_run_ = 0;   // refused sends since a cycle with an accepted one
  std::int64_t tx_ok_us_ = 0;          // the step that saw the last accepted send
  std::int64_t passive_since_us_ = -1;
  bool settling_ = false;              // a stop is waiting for the drives' confirmation
  StopStatus stop_verdict_ = StopStatus::none;
  std::int64_t settle_started_us_ = 0;
  std::int64_t last_resend_us_ = 0;
  std::int64_t settle_cycles_ = 0;
  std::int64_t last_step_us_ = 0;
  bool have_last_step_ = false;
  std::int64_t stale_since_us_ = -1;
  CycleRecord<kAxes> last_;
  CycleHook hook_ = nullptr;
  void* hook_context_ = nullptr;
  CycleStats latency_;
  CycleStats compute_;
  CycleStats period_stats_;
};

inline const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::none: return "none";
    case StopReason::goal_reached: return "goal reached";
    case StopReason::duration: return "duration elapsed";
    case StopReason::stop_requested: return "stop requested (signal)";
    case StopReason::fault: return "fault";
  }
  return "?";
}

}  // namespace roam::port

#endif  // ROAM_PORT_STREAMER_HPP_INCLUDED
