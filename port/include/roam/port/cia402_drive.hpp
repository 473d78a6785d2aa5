// roam/port/cia402_drive.hpp — one CiA 402 drive (CANopen, PV or CSV mode) as a
// roam::port::VelocityDrive, and CanopenMaster, the master's own cyclic traffic (SYNC and its
// producer heartbeat, S5) shared by all drives of a bus.
//
//   roam::port::CanopenMaster master(transport, roam::port::CanopenMasterConfig{});  // node 1
//   roam::port::Cia402DriveConfig cfg;
//   cfg.node_id = 2;
//   cfg.counts_per_turn = 4096;            // 0x6064 position units per motor turn
//   cfg.vel_units_per_turn_per_s = 4096;   // 0x60FF/0x606C units per turn/s (inc/s here)
//   roam::port::Cia402Drive d(transport, master, cfg);
//   d.arm(now);  // NMT pre-op, SDO start-up writes, NMT start, 0x06 → 0x07 → 0x0F
//   ...          // armed once TPDO1 says Operation enabled in the configured mode
//
// How the streamer cycle drives it: drain → on_frame(); poll() services the master (SYNC when
// due, the master heartbeat when due: both come only from a live control loop, never from a
// background thread) and checks the timeouts; command() sends RPDO2 (target velocity).
// TPDOs answer the SYNC and are read in the next cycle's drain.
//
// Behaviour (the VelocityDrive contracts, plus):
//  - arm(): clears the faults, NMT pre-operational, then the start-up writes of sdo_client.hpp
//    (PDO maps, 0x1016 master heartbeat consumer, 0x1017 producer, 0x6060 mode, 0x6007 = 3,
//    RPDO2 event timer) one by one; an abort or time-out latches drive-error (abort code in
//    drive_error, the object in config_result()). Then NMT start, RPDO2 zero, and one
//    controlword per TPDO1 along the CiA 402 table (fault reset edge 0x80/0x00 included);
//    armed when TPDO1 shows Operation enabled and the configured mode, within arm_timeout_us.
//  - heartbeat consumer: monitoring starts when the configuration is written (the drive
//    produces no heartbeat before 0x1017 is set); no heartbeat for heartbeat_timeout_us
//    latches heartbeat-lost. A boot-up message (0x700+N, 00) while arming or armed latches
//    unexpected-state (the drive reset: its configuration is gone) — except before the first
//    start-up write is acknowledged (a drive just powered up: the writes start over); armed,
//    a heartbeat state
//    other than operational latches unexpected-state.
//  - EMCY with a non-zero code: armed, latches drive-error (code in drive_error); while
//    arming it is recorded only (the fault reset of the arm sequence deals with it).
//  - armed, a TPDO1 state other than Operation enabled latches drive-error (Fault) or
//    unexpected-state (anything else).
//  - command(): RPDO2 target = vel · vel_units_per_turn_per_s, rounded; while arming, from the
//    NMT start on, target 0 (before it, while the SDO writes run: nothing). A non-finite value
//    or one beyond max_vel_units never reaches the wire: non-finite is latched (the safe stop
//    sends zero instead).
//  - disarm(): RPDO2 zero, disable operation 0x07, shutdown 0x06, NMT pre-operational; then
//    (a clean stop: while arming or armed) the master heartbeat consumer is switched off with
//    an SDO write 0x1016:01 = 0 once the drive's heartbeat says pre-operational (at once if
//    stopped during the configuration: never started), so that the drive raises no
//    heartbeat-loss EMCY when this master goes away (consumer_cleared()). The fault safe stop:
//    RPDO2 zero, quick stop 0x02, NMT pre-operational (the consumer stays on). Frames of
//    either stop that the transport refuses are sent again by resend_stop() (drive_base.hpp);
//    a heartbeat in pre-operational/stopped or a TPDO1 statusword other than Operation
//    enabled received after the stop began confirms it; a stop during the first configuration
//    (this master never started the drive) of a drive not heard operational is confirmed at once.
//  - drive-side limits (when set in the config): 0x607F, 0x6083/0x6084, 0x6085 start-up writes.
//  - feedback: TPDO2 position/velocity in turns; drive_state = the statusword.
#ifndef ROAM_PORT_CIA402_DRIVE_HPP_INCLUDED
#define ROAM_PORT_CIA402_DRIVE_HPP_INCLUDED

#include <cmath>
#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/drive.hpp"
#include "roam/port/drive_base.hpp"
#include "roam/port/schedule.hpp"
#include "roam/port/sdo_client.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

struct CanopenMasterConfig {
  std::uint8_t node_id = 1;
  /// SYNC period; 0: one SYNC per service() call with a new time (= once per cycle).
  std::int64_t sync_period_us = 0;
  std::int64_t heartbeat_period_us = 100'000;  ///< well below the drives' 0x1016 time
};

struct CanopenMasterCounters {
  std::uint64_t syncs = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t tx_failures = 0;
};

/// The master's cyclic frames. service() may be called by every drive each cycle: it sends
/// at most one SYNC and one heartbeat per due time.
class CanopenMaster {
 public:
  static constexpr int kMaxBurstFrames = 2;  ///< per cycle: SYNC and the heartbeat
  CanopenMaster(Transport& transport, const CanopenMasterConfig& config)
      : transport_(transport), config_(config) {}

  void service(std::int64_t now_us) {
    if (!started_) {
      started_ = true;
      next_hb_us_ = now_us;
      next_sync_us_ = now_us;
      last_sync_us_ = now_us - 1;
    }
    const bool sync_due = config_.sync_period_us > 0 ? now_us >= next_sync_us_ : now_us != last_sync_us_;
    if (sync_due) {
      CanFrame f;
      canopen::encode_sync(&f);
      send(f, &counters_.syncs);
      last_sync_us_ = now_us;
      next_sync_us_ = next_due(next_sync_us_, config_.sync_period_us, now_us);
    }
    if (now_us >= next_hb_us_) {
      CanFrame f;
      if (canopen::encode_heartbeat(config_.node_id, canopen::kNmtOperational, &f)) {
        send(f, &counters_.heartbeats);
      }
      next_hb_us_ = next_due(next_hb_us_, config_.heartbeat_period_us, now_us);
    }
  }
  const CanopenMasterConfig& config() const { return config_; }
  const CanopenMasterCounters& counters() const { return counters_; }

 private:
  void send(const CanFrame& f, std::uint64_t* sent) {
    if (transport_.send(f) == TxStatus::ok) {
      ++*sent;
    } else {
      ++counters_.tx_failures;
    }
  }

  Transport& transport_;
  CanopenMasterConfig config_;
  bool started_ = false;
  std::int64_t next_hb_us_ = 0;
  std::int64_t next_sync_us_ = 0;
  std::int64_t last_sync_us_ = 0;
  CanopenMasterCounters counters_;
};

struct Cia402DriveConfig {
  std::uint8_t node_id = 2;
  std::int8_t mode = cia402::kModeProfileVelocity;   ///< 3 PV or 9 CSV
  double counts_per_turn = 4096.0;                   ///< position units (0x6064) per turn
  double vel_units_per_turn_per_s = 4096.0;          ///< velocity units (0x60FF, 0x606C) per turn/s
  double max_vel_units = 2147483647.0;               ///< |target| beyond this: refused
  std::uint16_t producer_heartbeat_ms = 100;         ///< written to 0x1017
  std::int64_t heartbeat_timeout_us = 250'000;       ///< master side: 2.5 × the period
  std::uint16_t master_heartbeat_timeout_ms = 300;   ///< written to 0x1016:01 (drive side)
  std::uint16_t rpdo_timeout_ms = 100;               ///< RPDO2 event timer (0x1401:05)
  std::int16_t abort_connection_option = 3;          ///< 0x6007: quick stop
  std::int64_t sdo_timeout_us = 100'000;
  std::int64_t arm_timeout_us = 2'000'000;           ///< whole arm sequence
  bool map_pdos = true;
  /// Drive-side limits written at start-up (0: not written, the drive keeps its own):
  /// 0x607F max profile velocity, 0x6083/0x6084 profile acceleration/deceleration, 0x6085
  /// quick stop deceleration, in the drive's velocity units (× vel_units_per_turn_per_s).
  double max_profile_vel_turns_per_s = 0.0;
  double profile_accel_turns_per_s2 = 0.0;
  double quick_stop_decel_turns_per_s2 = 0.0;
};

class Cia402Drive final : public DriveBase<Cia402Drive> {
 public:
  /// The most frames one cycle sends to one drive: its RPDO2, then a stop (RPDO2 zero, 0x07,
  /// 0x06, NMT pre-operational); arming sends fewer (send-buffer sizing).
  static constexpr int kMaxBurstFrames = 5;
  static constexpr int kMaxWrites = 40;
  enum class Phase : std::uint8_t { idle, configuring, enabling, running };

  Cia402Drive(Transport& transport, CanopenMaster& master, const Cia402DriveConfig& config)
      : DriveBase(transport),
        master_(master),
        config_(config),
        sdo_(transport, config.sdo_timeout_us),
        clear_sdo_(transport, config.sdo_timeout_us) {
    Cia402Startup st;
    st.node_id = config.node_id;
    st.master_node_id = master.config().node_id;
    st.master_heartbeat_timeout_ms = config.master_heartbeat_timeout_ms;
    st.producer_heartbeat_ms = config.producer_heartbeat_ms;
    st.mode = config.mode;
    st.abort_connection_option = config.abort_connection_option;
    st.rpdo_timeout_ms = config.rpdo_timeout_ms;
    st.map_pdos = config.map_pdos;
    const double scale = std::fabs(config.vel_units_per_turn_per_s);
    const bool limits_ok = drive_units(config.max_profile_vel_turns_per_s, scale, &st.max_profile_velocity) &&
                           drive_units(config.profile_accel_turns_per_s2, scale, &st.profile_acceleration) &&
                           drive_units(config.quick_stop_decel_turns_per_s2, scale, &st.quick_stop_deceleration);
    st.profile_deceleration = st.profile_acceleration;
    // A scale must turn every I32 reading into a finite value: non-zero is not enough (a
    // subnormal or 1e-300 counts_per_turn makes 2^31 / scale overflow to Inf).
    configured_ = limits_ok && build_cia402_startup(st, &writes_) && usable_scale(config.counts_per_turn) &&
                  usable_scale(config.vel_units_per_turn_per_s) && config.max_vel_units > 0.0 &&
                  config.max_vel_units <= 2147483647.0;
    clear_consumer_.add(0x1016, 1, 0, 4);
  }

  /// The config is valid (node IDs, scales); arm() of an invalid one returns false and
  /// latches drive-error.
  bool configured() const { return configured_; }

  bool on_frame(const CanFrame& frame, std::int64_t now_us) override {
    if (!canopen::is_from_drive(frame, config_.node_id)) return false;
    const std::uint8_t n = config_.node_id;
    const std::uint32_t id = frame.id;
    if (!is_classic_standard_data(frame)) {
      ++counters_.malformed_frames;
      return true;
    }
    const std::int64_t stamp = reception_time_us(frame, now_us);
    if (id == canopen::kCobSdoTx + n) {
      if (closing_ == Closing::writing) {
        clear_sdo_.on_frame(frame, now_us);
        after_consumer_clear();
        return true;
      }
      sdo_.on_frame(frame, now_us);
      after_sdo(now_us);
    } else if (id == canopen::kCobHeartbeat + n) {
      canopen::Heartbeat hb;
      if (canopen::decode_heartbeat(frame, &hb) != canopen::Decode::ok) {
        ++counters_.malformed_frames;
      } else {
        on_heartbeat(hb, stamp, now_us);
      }
    } else if (id == canopen::kCobEmcy + n) {
      canopen::Emcy e;
      if (canopen::decode_emcy(frame, &e) != canopen::Decode::ok) {
        ++counters_.malformed_frames;
      } else if (e.error_code != canopen::kEmcyNoError) {
        ++emcy_count_;
        drive_error_ = e.error_code;
        if (state_ == DriveState::armed) latch_fault(kDriveFaultDriveError, now_us);
      }
    } else if (id == canopen::kCobTpdo1 + n) {
      canopen::Tpdo1 p;
      if (canopen::decode_tpdo1(frame, &p) != canopen::Decode::ok) {
        ++counters_.malformed_frames;
      } else {
        on_status(p, stamp, now_us);
      }
    } else {
      canopen::Tpdo2 p;
      if (canopen::decode_tpdo2(frame, &p) != canopen::Decode::ok) {
        ++counters_.malformed_frames;
      } else {
        on_position(double(p.position_actual) / config_.counts_per_turn,
                    double(p.velocity_actual) / config_.vel_units_per_turn_per_s, stamp);
      }
    }
    return true;
  }

  void poll(std::int64_t now_us) override {
    master_.service(now_us);
    if (closing_ == Closing::writing) {
      clear_sdo_.poll(now_us);
      after_consumer_clear();
    }
    if (state_ != DriveState::arming && state_ != DriveState::armed) return;
    if (phase_ == Phase::configuring) {
      sdo_.poll(now_us);
      after_sdo(now_us);
    }
    if (state_ == DriveState::arming && now_us - arm_started_us_ > config_.arm_timeout_us) {
      latch_fault(kDriveFaultArmTimeout, now_us);
      return;
    }
    if (monitoring_ && now_us - heartbeat_stamp_us_ > config_.heartbeat_timeout_us) {
      ++counters_.heartbeat_misses;
      latch_fault(kDriveFaultHeartbeatLost, now_us);
    }
  }

  bool arm(std::int64_t now_us) override {
    begin_arm(now_us);
    drive_error_ = 0;
    monitoring_ = false;
    last_cw_ = cia402::kCwShutdown;
    if (!configured_) {
      latch_fault(kDriveFaultDriveError, now_us);
      return false;
    }
    phase_ = Phase::configuring;
    closing_ = Closing::none;  // the start-up writes set 0x1016 anew
    clear_sdo_.cancel();
    consumer_may_be_set_ = true;
    nmt_started_ = false;
    CanFrame f;
    // PDO mapping is only writable in pre-operational (the drive may still be operational).
    if (!canopen::encode_nmt(canopen::kNmtPreOperational, config_.node_id, &f) || !send(f) ||
        !sdo_.start(config_.node_id, writes_, now_us)) {
      latch_fault(kDriveFaultTx, now_us);
      return false;
    }
    acks_at_arm_ = sdo_.counters().acks;
    return true;
  }

  void disarm(std::int64_t now_us) override {
    sdo_.cancel();
    const bool clean = state_ == DriveState::arming || state_ == DriveState::armed;
    const bool started = nmt_started_;
    begin_stop(now_us);
    if (state_ != DriveState::disarmed) stop(false, now_us);
    monitoring_ = false;
    phase_ = Phase::idle;
    end_disarm();
    // A clean stop leaves no armed master heartbeat consumer behind: when this program ends,
    // the drive would raise a heartbeat-loss EMCY (0x8130) and keep it pending. Switched off
    // once the drive is pre-operational (its heartbeat says so: the disable went first); while
    // configuring the drive was never started, so at once.
    if (clean && config_.master_heartbeat_timeout_ms != 0) {
      closing_ = started ? Closing::await_preop : Closing::none;
      if (!started) start_consumer_clear(now_us);
    }
  }

  std::uint8_t node_id() const { return config_.node_id; }
  Phase phase() const { return phase_; }
  /// The start-up configuration's progress or failure (which object, which abort code).
  const SdoResult& config_result() const { return sdo_.result(); }
  const SdoClient<kMaxWrites>& sdo() const { return sdo_; }
  const SdoWriteList<kMaxWrites>& startup_writes() const { return writes_; }
  cia402::State drive_402_state() const { return cia402::decode_state(std::uint16_t(drive_state_)); }
  std::uint8_t nmt_state() const { return nmt_state_; }
  std::uint64_t emcy_count() const { return emcy_count_; }
  std::uint64_t boot_ups() const { return boot_ups_; }
  /// The drive's master heartbeat consumer is off: never written (not armed since
  /// construction, or master_heartbeat_timeout_ms 0) or, after a clean stop (disarm() while
  /// arming or armed), 0x1016:01 = 0 acknowledged. False until then, and if the write failed.
  bool consumer_cleared() const {
    return config_.master_heartbeat_timeout_ms == 0 || !consumer_may_be_set_;
  }
  /// NMT start was sent since the last arm() (false: stopped during the configuration, the
  /// drive stayed pre-operational).
  bool nmt_started() const { return nmt_started_; }
  /// The 0x1016:01 = 0 write of the clean stop: its progress or failure.
  const SdoResult& consumer_clear_result() const { return clear_sdo_.result(); }

 private:
  friend class DriveBase<Cia402Drive>;

  // ---- DriveBase ----
  /// RPDOs mean something only once configured and started (NMT start sent).
  bool ready_for_setpoints() const { return phase_ == Phase::enabling; }
  bool can_carry(double vel_turns_per_s) const {
    const double units = vel_turns_per_s * config_.vel_units_per_turn_per_s;
    return std::isfinite(units) && std::fabs(units) <= config_.max_vel_units;
  }
  bool send_velocity(double vel_turns_per_s) {
    return send_target(std::int32_t(std::lround(vel_turns_per_s * config_.vel_units_per_turn_per_s)));
  }
  void safe_stop(std::int64_t now_us) {
    sdo_.cancel();
    // A fault keeps the master heartbeat consumer on (the drive then sees this master go):
    // a consumer clear still pending from an earlier clean stop is dropped.
    if (closing_ != Closing::none) {
      closing_ = Closing::none;
      clear_sdo_.cancel();
    }
    stop(true, now_us);
    monitoring_ = false;
    phase_ = Phase::idle;
  }

  /// A drive-side limit in drive units: 0 stays 0 (not written); else finite, > 0, and
  /// 1..UINT32_MAX once scaled and rounded.
  static bool drive_units(double turns, double scale, std::uint32_t* units) {
    *units = 0;
    if (turns == 0.0) return true;
    if (!(std::isfinite(turns) && turns > 0.0)) return false;
    const double u = std::round(turns * scale);
    if (!(u >= 1.0 && u <= 4294967295.0)) return false;
    *units = std::uint32_t(u);
    return true;
  }

  static bool usable_scale(double units_per_turn) {
    return units_per_turn != 0.0 && std::isfinite(units_per_turn) &&
           std::isfinite(2147483648.0 / units_per_turn);
  }

  void after_sdo(std::int64_t now_us) {
    if (phase_ != Phase::configuring) return;
    if (sdo_.failed()) {
      drive_error_ = sdo_.result().code;
      latch_fault(sdo_.result().status == SdoStatus::tx_failed ? kDriveFaultTx : kDriveFaultDriveError,
                  now_us);
      return;
    }
    if (!sdo_.done()) return;
    // Configured: the drive now produces heartbeats; start watching them.
    phase_ = Phase::enabling;
    monitoring_ = true;
    heartbeat_stamp_us_ = now_us;
    CanFrame f;
    nmt_started_ = true;
    ever_started_ = true;
    bool ok = canopen::encode_nmt(canopen::kNmtStart, config_.node_id, &f) && send(f);
    ok = send_target(0) && ok;
    if (!ok) latch_fault(kDriveFaultTx, now_us);
  }

  void on_heartbeat(const canopen::Heartbeat& hb, std::int64_t stamp_us, std::int64_t now_us) {
    on_heartbeat_at(stamp_us);
    nmt_state_ = hb.state;
    if (hb.state == canopen::kNmtPreOp || hb.state == canopen::kNmtStopped) {
      confirm_stop(stamp_us);  // out of operational: no PDO moves it
    }
    if (closing_ == Closing::await_preop && hb.state == canopen::kNmtPreOp) start_consumer_clear(now_us);
    if (hb.state == canopen::kNmtBootUp) {
      ++boot_ups_;
      if (phase_ == Phase::configuring && sdo_.busy() && sdo_.counters().acks == acks_at_arm_) {
        // Booted before anything was written (just powered up): nothing is lost, start over.
        if (!sdo_.start(config_.node_id, writes_, now_us)) latch_fault(kDriveFaultTx, now_us);
        acks_at_arm_ = sdo_.counters().acks;
        return;
      }
      if (state_ == DriveState::arming || state_ == DriveState::armed) {
        latch_fault(kDriveFaultUnexpectedState, now_us);
      }
      return;
    }
    if (state_ == DriveState::armed && hb.state != canopen::kNmtOperational) {
      latch_fault(kDriveFaultUnexpectedState, now_us);
    }
  }

  void on_status(const canopen::Tpdo1& p, std::int64_t stamp_us, std::int64_t now_us) {
    drive_state_ = p.statusword;
    mode_display_ = p.mode_display;
    const cia402::State s = cia402::decode_state(p.statusword);
    if (s != cia402::State::operation_enabled) confirm_stop(stamp_us);  // power stage stopping/off
    if (state_ == DriveState::armed) {
      if (s == cia402::State::fault || s == cia402::State::fault_reaction_active) {
        latch_fault(kDriveFaultDriveError, now_us);
      } else if (s != cia402::State::operation_enabled || p.mode_display != config_.mode) {
        latch_fault(kDriveFaultUnexpectedState, now_us);
      }
      return;
    }
    if (state_ != DriveState::arming || phase_ != Phase::enabling) return;
    const cia402::EnableStep e = cia402::enable_step(s, last_cw_);
    if (e.done && p.mode_display == config_.mode) {
      state_ = DriveState::armed;
      phase_ = Phase::running;
      return;
    }
    if (e.send) {
      if (send_controlword(e.controlword)) {
        last_cw_ = e.controlword;
      } else {
        latch_fault(kDriveFaultTx, now_us);
      }
    }
  }

  // Safe stop (quick) or disarm: zero first, then the 402 command, then leave operational.
  void stop(bool quick, std::int64_t now_us) {
    run_stop(quick);
    // Stopped during the first configuration, before this master ever started the drive, and
    // not heard operational: it is still pre-operational, where it acts on no PDO, and it may
    // not produce a heartbeat yet (0x1017 is among the writes), so nothing more would confirm
    // it. A drive this master started before (a re-arm: its NMT pre-operational may have been
    // lost, and a heartbeat saying pre-operational may be older than that start) must confirm
    // with a fresh heartbeat, as any other.
    if (!ever_started_ && nmt_state_ != canopen::kNmtOperational) confirm_stop(now_us);
  }
  int stop_frame_count() const { return stop_quick_ ? 3 : 4; }
  bool send_stop_frame(int i) {
    if (i == 0) return send_target(0);
    if (i == stop_frame_count() - 1) {
      CanFrame f;
      return canopen::encode_nmt(canopen::kNmtPreOperational, config_.node_id, &f) && send(f);
    }
    if (stop_quick_) return send_controlword(cia402::kCwQuickStop);
    return send_controlword(i == 1 ? cia402::kCwDisableOperation : cia402::kCwShutdown);
  }

  void start_consumer_clear(std::int64_t now_us) {
    closing_ = clear_sdo_.start(config_.node_id, clear_consumer_, now_us) ? Closing::writing : Closing::none;
  }
  void after_consumer_clear() {
    if (clear_sdo_.busy()) return;
    closing_ = Closing::none;
    if (clear_sdo_.done()) consumer_may_be_set_ = false;
  }

  bool send_target(std::int32_t target_units) {
    CanFrame f;
    return canopen::encode_rpdo2(config_.node_id, 0, target_units, &f) && send(f);
  }
  bool send_controlword(std::uint16_t cw) {
    CanFrame f;
    return canopen::encode_rpdo1(config_.node_id, cw, config_.mode, &f) && send(f);
  }
  CanopenMaster& master_;
  Cia402DriveConfig config_;
  SdoWriteList<kMaxWrites> writes_;
  SdoClient<kMaxWrites> sdo_;
  bool configured_ = false;
  Phase phase_ = Phase::idle;
  std::uint16_t last_cw_ = 0;
  bool monitoring_ = false;
  std::uint8_t nmt_state_ = canopen::kNmtBootUp;   // drive_state_ holds the statusword
  std::int8_t mode_display_ = 0;
  std::uint64_t emcy_count_ = 0;
  std::uint64_t boot_ups_ = 0;
  std::uint64_t acks_at_arm_ = 0;
  // The clean stop's 0x1016:01 = 0 (its own client: config_result() keeps the start-up's).
  enum class Closing : std::uint8_t { none, await_preop, writing };
  Closing closing_ = Closing::none;
  bool consumer_may_be_set_ = false;  // from arm() until the clear is acknowledged
  bool nmt_started_ = false;
  bool ever_started_ = false;  // NMT start sent since construction (never cleared)
  SdoWriteList<1> clear_consumer_;
  SdoClient<1> clear_sdo_;
};

}  // namespace roam::port

#endif  // ROAM_PORT_CIA402_DRIVE_HPP_INCLUDED
