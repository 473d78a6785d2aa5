// roam/port/feedback_reader.hpp — drives that are read, never commanded: encoder feedback from
// ODrive axes and CiA 402 drives that stay torque-free while a person moves the robot by hand
// (kinesthetic teaching, `roam record`; docs/can.md §1.1 and §1.2).
//
//   roam::port::OdriveFeedbackReader x(OdriveFeedbackConfig{0, 250'000});   // no transport at all
//   roam::port::Cia402FeedbackReader y(transport, cia_cfg);                   // SDO + NMT only
//   x.start(now);  y.start(now);               // ODrive: monitoring only; CiA 402: configure
//   each cycle: every frame → on_frame(f, now); master.service(now) (CiA 402: SYNC);  poll(now)
//   const FeedbackReading r = x.reading(now);  // r.ready, r.pos_turns, r.position_age_us, r.faults
//   y.stop(now);                               // CiA 402: NMT pre-operational
//
// What they guarantee:
//  - The ODrive reader has no transport: it cannot send a frame. It never asks for a state, so
//    an axis in IDLE stays there and its motor is free to turn by hand.
//  - The CiA 402 reader first reads the statusword (SDO upload of 0x6041, which works in any NMT
//    state): a drive holding torque is refused there, before any NMT command (leaving
//    operational would trigger its 0x6007 reaction). Otherwise it sends only NMT (pre-
//    operational to configure, start to get TPDOs, pre-operational at stop() — not if the drive
//    was found holding torque meanwhile) and the SDO writes of build_cia402_feedback_startup
//    (sdo_client.hpp): RPDO1 and RPDO2 disabled, TPDO1/TPDO2 mapped for SYNC, no master
//    heartbeat consumer, 0x1017. No RPDO, so no controlword ever: the 402 state machine stays
//    where it is (Switch on disabled after power-up, Ready to switch on / Switched on after a
//    `roam stream` stop). The SYNC that makes the TPDOs comes from the caller's CanopenMaster
//    (cia402_drive.hpp).
//  - A drive that holds torque is refused, not switched off: switching a holding drive off
//    would drop a gravity-loaded arm. A heartbeat (ODrive: any state but IDLE — closed loop or
//    a calibration) or TPDO1 (CiA 402: Operation enabled, Quick stop active, Fault reaction
//    active) reporting it latches kFeedbackFaultPowered.
//  - No heartbeat for heartbeat_timeout_us latches kFeedbackFaultHeartbeatLost (ODrive: from
//    start(); CiA 402: from the end of the configuration, when 0x1017 is set). CiA 402: a
//    boot-up message latches kFeedbackFaultRebooted (the TPDO maps are gone) — except before the
//    first write is acknowledged (just powered: the writes start over); a heartbeat other than
//    operational once listening latches kFeedbackFaultNotOperational (another master stopped the
//    TPDOs); a refused, unanswered or unsendable read or write, or no end of the configuration
//    within configure_timeout_us, latches kFeedbackFaultConfig (config_result() names the object).
//  - Faults latch until the next start(); positions are still decoded. Encoder estimates
//    (ODrive) and TPDO2 (CiA 402, in turns) are stamped with the frame's kernel time; their age
//    is the caller's to judge (stale feedback). The drive's own error (ODrive axis error, CiA 402
//    EMCY code) is reported, not latched: an unpowered drive's error does not stop the encoder.
// Header-only, no heap, no exceptions.
#ifndef ROAM_PORT_FEEDBACK_READER_HPP_INCLUDED
#define ROAM_PORT_FEEDBACK_READER_HPP_INCLUDED

#include <cmath>
#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/drive_base.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/sdo_client.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

/// Latched fault bits of a reader (FeedbackReading::faults).
enum FeedbackFault : std::uint32_t {
  kFeedbackFaultNone = 0,
  kFeedbackFaultHeartbeatLost = 1u << 0,   ///< no heartbeat within the timeout
  kFeedbackFaultPowered = 1u << 1,         ///< the drive reports a state that holds torque
  kFeedbackFaultRebooted = 1u << 2,        ///< CiA 402: boot-up, the configuration is gone
  kFeedbackFaultConfig = 1u << 3,          ///< CiA 402: the start-up writes failed
  kFeedbackFaultNotOperational = 1u << 4,  ///< CiA 402: left operational (no more TPDOs)
};

struct FeedbackReading {
  double pos_turns = 0.0;
  double vel_turns_per_s = 0.0;
  std::int64_t position_age_us = kAgeNever;   ///< now − reception of the last position
  std::int64_t heartbeat_age_us = kAgeNever;  ///< now − reception of the last heartbeat
  std::uint32_t faults = kFeedbackFaultNone;  ///< latched FeedbackFault bits
  std::uint32_t drive_state = 0;              ///< ODrive axis state; CiA 402 statusword
  std::uint32_t drive_error = 0;              ///< ODrive axis error; CiA 402 last EMCY code
  /// Heard since start() (CiA 402: configured and started): a heartbeat (CiA 402: a TPDO1) and a
  /// position. Before that, pos_turns means nothing.
  bool ready = false;
};

/// The fault bits as words ("heartbeat-lost powered"), written into buf (always terminated).
inline const char* feedback_fault_names(std::uint32_t faults, char* buf, int size) {
  static constexpr const char* kNames[] = {"heartbeat-lost", "powered", "rebooted", "configuration-failed",
                                           "not-operational"};
  return detail::bit_names(faults, kNames, int(sizeof kNames / sizeof kNames[0]), buf, size);
}

namespace detail {

/// What both readers keep: the last position and heartbeat, the latched faults.
class FeedbackState {
 public:
  FeedbackReading reading(std::int64_t now_us, bool ready) const {
    FeedbackReading r;
    r.pos_turns = pos_turns_;
    r.vel_turns_per_s = vel_turns_per_s_;
    r.position_age_us = has_position_ ? now_us - position_stamp_us_ : kAgeNever;
    r.heartbeat_age_us = has_heartbeat_ ? now_us - heartbeat_stamp_us_ : kAgeNever;
    r.faults = faults_;
    r.drive_state = drive_state_;
    r.drive_error = drive_error_;
    r.ready = ready;
    return r;
  }

 protected:
  void reset(std::int64_t now_us) {
    faults_ = kFeedbackFaultNone;
    started_us_ = now_us;
    monitor_from_us_ = now_us;
    has_position_ = false;
    has_heartbeat_ = false;
  }
  void on_position(double pos_turns, double vel_turns_per_s, std::int64_t stamp_us) {
    pos_turns_ = pos_turns;
    vel_turns_per_s_ = vel_turns_per_s;
    position_stamp_us_ = stamp_us;
    has_position_ = true;
  }
  void on_heartbeat_at(std::int64_t stamp_us) {
    heartbeat_stamp_us_ = stamp_us;
    has_heartbeat_ = true;
  }
  /// No heartbeat for timeout_us since the last one (or since monitoring began): latched.
  void check_heartbeat(std::int64_t now_us, std::int64_t timeout_us) {
    const std::int64_t since = now_us - (has_heartbeat_ && heartbeat_stamp_us_ > monitor_from_us_
                                             ? heartbeat_stamp_us_
                                             : monitor_from_us_);
    if (since > timeout_us) faults_ |= kFeedbackFaultHeartbeatLost;
  }

  std::uint32_t faults_ = kFeedbackFaultNone;
  std::uint32_t drive_state_ = 0;
  std::uint32_t drive_error_ = 0;
  std::int64_t started_us_ = 0;
  std::int64_t monitor_from_us_ = 0;
  bool has_position_ = false;
  bool has_heartbeat_ = false;

 private:
  double pos_turns_ = 0.0;
  double vel_turns_per_s_ = 0.0;
  std::int64_t position_stamp_us_ = 0;
  std::int64_t heartbeat_stamp_us_ = 0;
};

}  // namespace detail

// ---- ODrive CAN Simple ------------------------------------------------------------------------

struct OdriveFeedbackConfig {
  std::uint8_t node_id = 0;
  std::int64_t heartbeat_timeout_us = 250'000;  ///< 2.5 × the ODrive default 100 ms period
};

/// One ODrive axis, listened to: its cyclic Heartbeat and Encoder_Estimates
/// (axis.config.can.heartbeat_rate_ms, encoder_rate_ms). Frames received (kernel timestamp)
/// before start() are not counted as heard since start().
class OdriveFeedbackReader : public detail::FeedbackState {
 public:
  explicit OdriveFeedbackReader(const OdriveFeedbackConfig& config) : config_(config) {}

  void start(std::int64_t now_us) {
    reset(now_us);
    heartbeat_heard_ = false;
    started_ = true;
  }

  /// True if the frame was this axis's (consumed, even if malformed).
  bool on_frame(const CanFrame& frame, std::int64_t now_us) {
    if ((frame.flags & kFlagExtended) || frame.id > kCanStandardIdMask ||
        odrive::node_of(frame.id) != config_.node_id) {
      return false;
    }
    if (!is_classic_standard_data(frame)) {
      ++malformed_;
      return true;
    }
    const std::int64_t stamp = reception_time_us(frame, now_us);
    const std::uint8_t cmd = odrive::command_of(frame.id);
    if (cmd == odrive::kHeartbeat) {
      odrive::Heartbeat hb;
      if (odrive::decode_heartbeat(frame, &hb) != odrive::Decode::ok) {
        ++malformed_;
        return true;
      }
      drive_state_ = hb.axis_state;
      drive_error_ = hb.axis_error;
      if (!started_ || stamp < started_us_) return true;  // sent before we listened
      on_heartbeat_at(stamp);
      heartbeat_heard_ = true;
      if (hb.axis_state != odrive::kStateIdle) faults_ |= kFeedbackFaultPowered;
    } else if (cmd == odrive::kEncoderEstimates) {
      odrive::EncoderEstimates e;
      if (odrive::decode_encoder_estimates(frame, &e) != odrive::Decode::ok) {
        ++malformed_;
        return true;
      }
      if (!started_ || stamp < started_us_) return true;
      on_position(double(e.pos_turns), double(e.vel_turns_per_s), stamp);
    }
    return true;
  }

  void poll(std::int64_t now_us) {
    if (started_) check_heartbeat(now_us, config_.heartbeat_timeout_us);
  }

  FeedbackReading reading(std::int64_t now_us) const {
    return FeedbackState::reading(now_us, started_ && heartbeat_heard_ && has_position_);
  }
  std::uint8_t node_id() const { return config_.node_id; }
  std::uint64_t malformed_frames() const { return malformed_; }

 private:
  OdriveFeedbackConfig config_;
  bool started_ = false;
  bool heartbeat_heard_ = false;
  std::uint64_t malformed_ = 0;
};

// ---- CiA 402 ---------------------------------------------------------------------------------

struct Cia402FeedbackConfig {
  std::uint8_t node_id = 2;
  double counts_per_turn = 4096.0;              ///< position units (0x6064) per turn
  double vel_units_per_turn_per_s = 4096.0;     ///< velocity units (0x606C) per turn/s
  std::uint16_t producer_heartbeat_ms = 100;    ///< written to 0x1017
  std::int64_t heartbeat_timeout_us = 250'000;  ///< 2.5 × the period
  std::int64_t sdo_timeout_us = 100'000;
  std::int64_t configure_timeout_us = 2'000'000;  ///< start() to listening (the writes, NMT start)
};

class Cia402FeedbackReader : public detail::FeedbackState {
 public:
  static constexpr int kMaxWrites = kCia402FeedbackStartupWrites;
  enum class Phase : std::uint8_t { idle, probing, configuring, listening, stopped };

  Cia402FeedbackReader(Transport& transport, const Cia402FeedbackConfig& config)
      : transport_(transport), config_(config), sdo_(transport, config.sdo_timeout_us) {
    configured_ = build_cia402_feedback_startup(config.node_id, config.producer_heartbeat_ms, &writes_) &&
                  usable_scale(config.counts_per_turn) && usable_scale(config.vel_units_per_turn_per_s);
  }

  /// The config is valid (node ID, scales); start() of an invalid one latches
  /// kFeedbackFaultConfig and sends nothing.
  bool configured() const { return configured_; }

  /// The statusword first (SDO upload of 0x6041); if the drive holds no torque, NMT
  /// pre-operational (PDO maps are writable only there), then the start-up writes; NMT start
  /// once the last is acknowledged.
  void start(std::int64_t now_us) {
    reset(now_us);
    status_seen_ = false;
    operational_seen_ = false;
    acks_at_start_ = sdo_.counters().acks;
    probe_ = SdoResult{SdoStatus::busy, 0, 0x6041, 0, 0};
    phase_ = Phase::probing;
    if (!configured_) {
      faults_ |= kFeedbackFaultConfig;
      probe_.status = SdoStatus::tx_failed;
      phase_ = Phase::stopped;
      return;
    }
    probe_sent_us_ = now_us;
    CanFrame f;
    if (!canopen::encode_sdo_upload_request(config_.node_id, 0x6041, 0, &f) || !send(f)) {
      probe_.status = SdoStatus::tx_failed;
      faults_ |= kFeedbackFaultConfig;
    }
  }

  /// NMT pre-operational: the drive stops its TPDOs (nothing else changes). Not sent to a drive
  /// found holding torque: leaving operational would trigger its 0x6007 reaction.
  void stop(std::int64_t /*now_us*/) {
    if (phase_ == Phase::idle || phase_ == Phase::stopped) return;
    const bool was_started = phase_ != Phase::probing;
    sdo_.cancel();
    phase_ = Phase::stopped;
    if (!was_started || (faults_ & kFeedbackFaultPowered)) return;
    CanFrame f;
    if (canopen::encode_nmt(canopen::kNmtPreOperational, config_.node_id, &f)) send(f);
  }

  bool on_frame(const CanFrame& frame, std::int64_t now_us) {
    if (!canopen::is_from_drive(frame, config_.node_id)) return false;
    const std::uint8_t n = config_.node_id;
    const std::uint32_t id = frame.id;
    if (!is_classic_standard_data(frame)) {
      ++malformed_;
      return true;
    }
    const std::int64_t stamp = reception_time_us(frame, now_us);
    if (id == canopen::kCobSdoTx + n) {
      if (phase_ == Phase::probing) {
        on_probe_reply(frame, now_us);
      } else {
        sdo_.on_frame(frame, now_us);
        after_sdo(now_us);
      }
    } else if (id == canopen::kCobHeartbeat + n) {
      canopen::Heartbeat hb;
      if (canopen::decode_heartbeat(frame, &hb) != canopen::Decode::ok) {
        ++malformed_;
      } else {
        on_heartbeat(hb, stamp, now_us);
      }
    } else if (id == canopen::kCobEmcy + n) {
      canopen::Emcy e;
      if (canopen::decode_emcy(frame, &e) != canopen::Decode::ok) {
        ++malformed_;
      } else if (e.error_code != canopen::kEmcyNoError) {
        ++emcy_count_;
        drive_error_ = e.error_code;
      }
    } else if (id == canopen::kCobTpdo1 + n) {
      canopen::Tpdo1 p;
      if (canopen::decode_tpdo1(frame, &p) != canopen::Decode::ok) {
        ++malformed_;
      } else if (phase_ == Phase::listening && stamp >= listening_us_) {
        drive_state_ = p.statusword;
        status_seen_ = true;
        if (powered(p.statusword)) faults_ |= kFeedbackFaultPowered;
      }
    } else {
      canopen::Tpdo2 p;
      if (canopen::decode_tpdo2(frame, &p) != canopen::Decode::ok) {
        ++malformed_;
      } else if (phase_ == Phase::listening && stamp >= listening_us_) {
        on_position(double(p.position_actual) / config_.counts_per_turn,
                    double(p.velocity_actual) / config_.vel_units_per_turn_per_s, stamp);
      }
    }
    return true;
  }

  void poll(std::int64_t now_us) {
    if (phase_ == Phase::probing && probe_.status == SdoStatus::busy && now_us - probe_sent_us_ > config_.sdo_timeout_us) {
      probe_.status = SdoStatus::timed_out;
      probe_.code = canopen::kSdoAbortTimeout;
      faults_ |= kFeedbackFaultConfig;
    }
    if (phase_ == Phase::configuring || phase_ == Phase::probing) {
      if (phase_ == Phase::configuring) {
        sdo_.poll(now_us);
        after_sdo(now_us);
      }
      if ((phase_ == Phase::configuring || phase_ == Phase::probing) && now_us - started_us_ > config_.configure_timeout_us) {
        faults_ |= kFeedbackFaultConfig;
      }
    }
    if (phase_ == Phase::listening) check_heartbeat(now_us, config_.heartbeat_timeout_us);
  }

  FeedbackReading reading(std::int64_t now_us) const {
    return FeedbackState::reading(now_us, phase_ == Phase::listening && status_seen_ && has_position_);
  }
  Phase phase() const { return phase_; }
  std::uint8_t node_id() const { return config_.node_id; }
  /// The statusword read's, then the start-up writes' progress or failure (which object, which
  /// abort code).
  const SdoResult& config_result() const { return phase_ == Phase::probing || sdo_.result().status == SdoStatus::idle ? probe_ : sdo_.result(); }
  const SdoWriteList<kMaxWrites>& startup_writes() const { return writes_; }
  /// The NMT state of the drive's last heartbeat (nmt_heard(): one came at all).
  std::uint8_t nmt_state() const { return nmt_state_; }
  bool nmt_heard() const { return nmt_heard_; }
  std::uint64_t emcy_count() const { return emcy_count_; }
  std::uint64_t malformed_frames() const { return malformed_; }
  std::uint64_t tx_failures() const { return tx_failures_; }

 private:
  static bool usable_scale(double units_per_turn) {
    return units_per_turn != 0.0 && std::isfinite(units_per_turn) && std::isfinite(2147483648.0 / units_per_turn);
  }
  bool send(const CanFrame& f) {
    if (transport_.send(f) == TxStatus::ok) return true;
    ++tx_failures_;
    return false;
  }

  /// The reply to the statusword read: torque held → refused (no NMT command at all); else on
  /// to NMT pre-operational and the start-up writes.
  void on_probe_reply(const CanFrame& frame, std::int64_t now_us) {
    canopen::Sdo r;
    if (canopen::decode_sdo_response(frame, &r) != canopen::Decode::ok) {
      ++malformed_;
      return;
    }
    if (probe_.status != SdoStatus::busy || r.index != 0x6041 || r.sub != 0) return;  // stale
    if (r.kind == canopen::SdoKind::abort) {
      probe_.status = SdoStatus::aborted;
      probe_.code = r.value;
      faults_ |= kFeedbackFaultConfig;
      return;
    }
    if (r.kind != canopen::SdoKind::upload_reply) return;
    probe_.status = SdoStatus::done;
    drive_state_ = r.value & 0xFFFFu;
    if (powered(std::uint16_t(r.value))) {
      faults_ |= kFeedbackFaultPowered;  // left exactly as it is
      return;
    }
    phase_ = Phase::configuring;
    CanFrame f;
    if (!canopen::encode_nmt(canopen::kNmtPreOperational, config_.node_id, &f) || !send(f) ||
        !sdo_.start(config_.node_id, writes_, now_us)) {
      faults_ |= kFeedbackFaultConfig;
    }
  }
  static bool powered(std::uint16_t statusword) {
    const cia402::State s = cia402::decode_state(statusword);
    return s == cia402::State::operation_enabled || s == cia402::State::quick_stop_active ||
           s == cia402::State::fault_reaction_active;
  }

  void after_sdo(std::int64_t now_us) {
    if (phase_ != Phase::configuring) return;
    if (sdo_.failed()) {
      faults_ |= kFeedbackFaultConfig;
      return;
    }
    if (!sdo_.done()) return;
    CanFrame f;
    if (!canopen::encode_nmt(canopen::kNmtStart, config_.node_id, &f) || !send(f)) {
      faults_ |= kFeedbackFaultConfig;
      return;
    }
    phase_ = Phase::listening;  // the drive now produces heartbeats (0x1017) and TPDOs on SYNC
    listening_us_ = now_us;
    monitor_from_us_ = now_us;
  }

  void on_heartbeat(const canopen::Heartbeat& hb, std::int64_t stamp_us, std::int64_t now_us) {
    nmt_state_ = hb.state;
    nmt_heard_ = true;
    if (hb.state == canopen::kNmtBootUp) {
      if (phase_ == Phase::configuring && sdo_.busy() && sdo_.counters().acks == acks_at_start_) {
        // Booted before anything was written (just powered up): nothing is lost, start over.
        if (!sdo_.start(config_.node_id, writes_, now_us)) faults_ |= kFeedbackFaultConfig;
        return;
      }
      if (phase_ == Phase::configuring || phase_ == Phase::listening) faults_ |= kFeedbackFaultRebooted;
      return;
    }
    if (phase_ != Phase::listening || stamp_us < listening_us_) return;
    on_heartbeat_at(stamp_us);
    // NMT start went out when listening began; a heartbeat sent just before the drive saw it
    // may still say pre-operational: only a later one counts.
    if (hb.state == canopen::kNmtOperational) {
      operational_seen_ = true;
    } else if (operational_seen_ || stamp_us - listening_us_ > config_.heartbeat_timeout_us) {
      faults_ |= kFeedbackFaultNotOperational;
    }
  }

  Transport& transport_;
  Cia402FeedbackConfig config_;
  SdoWriteList<kMaxWrites> writes_;
  SdoClient<kMaxWrites> sdo_;
  bool configured_ = false;
  Phase phase_ = Phase::idle;
  SdoResult probe_;  // the statusword read before anything else
  std::int64_t probe_sent_us_ = 0;
  std::int64_t listening_us_ = 0;
  bool status_seen_ = false;
  bool operational_seen_ = false;
  std::uint8_t nmt_state_ = canopen::kNmtBootUp;
  bool nmt_heard_ = false;
  std::uint64_t acks_at_start_ = 0;
  std::uint64_t emcy_count_ = 0;
  std::uint64_t malformed_ = 0;
  std::uint64_t tx_failures_ = 0;
};

}  // namespace roam::port

#endif  // ROAM_PORT_FEEDBACK_READER_HPP_INCLUDED
