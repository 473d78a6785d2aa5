// roam/port/sim/cia402_sim.hpp — a simulated CiA 402 drive (CANopen slave) on any Transport:
// the drive side of the unit tests (loopback) and of `roam drive-sim --protocol cia402`
// (SocketCAN). No heap. Target roam::port_sim: a test and tool model, not part of the headers
// a firmware includes.
//
//   roam::port::Cia402SimConfig c;  c.node_id = 2;
//   roam::port::Cia402Sim sim;      sim.configure(c);   // boots: sends 702#00, pre-operational
//   sim.poll(transport, now_us);    // drain the bus, advance the physics, send what is due
//   roam::port::sim::poll_nodes(transport, sims, 2, now_us);   // several drives on one bus
//
// Model (CiA 301 + 402, the subset the master of cia402_drive.hpp uses):
//  - object dictionary of the objects used (PDO comm/mapping 0x1400/1401/1600/1601/1800/1801/
//    1A00/1A01, 0x1000, 0x1001, 0x1016, 0x1017, 0x603F, 0x6007, 0x6040, 0x6041, 0x605A,
//    0x6060, 0x6061, 0x6064, 0x606C, 0x607A, 0x607F, 0x6083, 0x6084, 0x6085, 0x60FF); at boot
//    the PDOs are disabled and unmapped and 0x1017 is 0 (no heartbeat): the master must configure them.
//  - expedited SDO server: unknown object 0x06020000, unknown sub 0x06090011, read-only
//    0x06010002, wrong size 0x06070010, mapping count > 2 0x06040042, mapping a PDO that is
//    enabled 0x06010000 (PDO maps are written with the PDO disabled, as on real drives).
//  - NMT: boot-up → pre-operational; start/stop/pre-op; reset node/communication = reboot.
//    PDOs work only in operational, and only when their COB-ID is enabled and their mapping
//    is the note's layout (other layouts are not modelled: RPDOs ignored, TPDOs not sent).
//  - TPDO1/TPDO2 on every SYNC (transmission type 1); RPDOs act on reception.
//  - the 402 state machine of cia402.hpp; PV (3) and CSV (9): the velocity follows 0x60FF
//    clamped to ±0x607F (max profile velocity), with a first-order lag and the 0x6083
//    acceleration / 0x6084 deceleration limits, the position integrates it (the motor of
//    plant.hpp);
//    quick-stop active ramps to zero at 0x6085, then → switch-on disabled (0x605A = 2).
//  - producer heartbeat every 0x1017 ms; consumer heartbeat of 0x1016:01 (starts with the
//    first heartbeat seen) and the RPDO2 event timer 0x1401:05 (starts with the first RPDO2
//    in operational): on expiry EMCY 0x8130 / 0x8250 (error register 0x11) and, when
//    operation is enabled, the 0x6007 reaction: 1 fault, 2 disable voltage, 3 quick stop.
//    Leaving operational while operation is enabled triggers the same reaction.
//  - a hand (kinesthetic teaching, `roam drive-sim --play`): move_by_hand() sets the position
//    and velocity of a drive whose power stage holds no torque (any state but Operation enabled
//    and Quick stop active); TPDO2 reports them. Powered, the motor holds: nothing changes.
//    limit_position(): end stops.
//  - fault injection: stop the heartbeat, go silent (send nothing, SDO replies included), reboot (boot-up message), an SDO abort
//    on a chosen object, a drive fault with its EMCY; slow SDO replies (set_sdo_reply_delay_us).
#ifndef ROAM_PORT_SIM_CIA402_SIM_HPP_INCLUDED
#define ROAM_PORT_SIM_CIA402_SIM_HPP_INCLUDED

#include <cmath>
#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/schedule.hpp"
#include "roam/port/sim/drain.hpp"
#include "roam/port/sim/plant.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

struct Cia402SimConfig {
  std::uint8_t node_id = 2;
  double counts_per_turn = 4096.0;            ///< position units per turn
  double vel_units_per_turn_per_s = 4096.0;   ///< velocity units per turn/s
  double vel_time_constant_s = 0.01;
  std::uint32_t profile_accel_units = 4096u * 100u;   ///< 0x6083 default, units/s
  std::uint32_t quick_stop_decel_units = 4096u * 200u;  ///< 0x6085 default, units/s
  std::uint32_t profile_decel_units = 0;                ///< 0x6084 default, units/s; 0: = 0x6083
  std::uint32_t max_profile_vel_units = 0xFFFFFFFFu;    ///< 0x607F default, units
  double initial_pos_turns = 0.0;
};

struct Cia402SimCounters {
  std::uint64_t sdo_requests = 0;
  std::uint64_t sdo_aborts = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t rpdos_ignored = 0;   ///< not operational, disabled or unmapped PDO
  std::uint64_t syncs = 0;
  std::uint64_t tpdos_sent = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t emcys_sent = 0;
  std::uint64_t consumer_timeouts = 0;
  std::uint64_t rpdo_timeouts = 0;
  std::uint64_t malformed = 0;
  std::uint64_t tx_failures = 0;
  std::uint64_t boots = 0;
};

class Cia402Sim {
 public:
  static constexpr int kMaxEntries = 52;
  static constexpr int kMaxFramesPerPoll = sim::kMaxFramesPerPoll;

  /// (Re)boots the drive with this configuration.
  void configure(const Cia402SimConfig& c) {
    config_ = c;
    plant_.reset(std::isfinite(c.initial_pos_turns) ? c.initial_pos_turns * c.counts_per_turn : 0.0);
    boot();
  }
  const Cia402SimConfig& config() const { return config_; }

  /// Drains the transport (frames for others are ignored), then advances and sends what is due.
  void poll(Transport& transport, std::int64_t now_us) { sim::poll_nodes(transport, this, 1, now_us); }

  void on_frame(const CanFrame& f, std::int64_t now_us, Transport& tx) {
    if ((f.flags & kFlagExtended) || f.id > kCanStandardIdMask) return;
    advance(now_us);
    const std::uint8_t n = config_.node_id;
    if (f.id == canopen::kCobNmt) {
      std::uint8_t cs = 0, node = 0;
      if (canopen::decode_nmt(f, &cs, &node) != canopen::Decode::ok) {
        ++counters_.malformed;
      } else if (node == 0 || node == n) {
        on_nmt(cs, now_us);
      }
    } else if (f.id == canopen::kCobSync) {
      if (canopen::decode_sync(f) == canopen::Decode::ok) on_sync(tx);
    } else if (f.id == canopen::kCobSdoRx + n) {
      on_sdo(f, tx, now_us);
    } else if (f.id == canopen::kCobRpdo1 + n) {
      canopen::Rpdo1 p;
      if (canopen::decode_rpdo1(f, &p) != canopen::Decode::ok) {
        ++counters_.malformed;
      } else if (!pdo_active(0x1400, 0x1600, kRpdo1Map)) {
        ++counters_.rpdos_ignored;
      } else {
        ++counters_.rpdos;
        set(0x6060, 0, std::uint32_t(std::uint8_t(p.mode)));
        on_controlword(p.controlword);
      }
    } else if (f.id == canopen::kCobRpdo2 + n) {
      canopen::Rpdo2 p;
      if (canopen::decode_rpdo2(f, &p) != canopen::Decode::ok) {
        ++counters_.malformed;
      } else if (!pdo_active(0x1401, 0x1601, kRpdo2Map)) {
        ++counters_.rpdos_ignored;
      } else {
        ++counters_.rpdos;
        set(0x607A, 0, std::uint32_t(p.target_position));
        set(0x60FF, 0, std::uint32_t(p.target_velocity));
        rpdo2_seen_ = true;
        last_rpdo2_us_ = now_us;
      }
    } else if (master_consumed() != 0 && f.id == canopen::kCobHeartbeat + master_consumed()) {
      canopen::Heartbeat hb;
      if (canopen::decode_heartbeat(f, &hb) == canopen::Decode::ok) {
        master_hb_seen_ = true;
        last_master_hb_us_ = now_us;
      }
    }
  }

  /// Advances the physics, checks the consumer heartbeat and the RPDO timer, sends the
  /// producer heartbeat when due.
  void step(std::int64_t now_us, Transport& tx) {
    advance(now_us);
    if (reply_pending_ && now_us >= reply_due_us_) {
      reply_pending_ = false;
      std::uint64_t dummy = 0;
      send(tx, pending_reply_, pending_is_abort_ ? &counters_.sdo_aborts : &dummy);
    }
    if (boot_pending_) {
      boot_pending_ = false;
      if (!silent_) {
        CanFrame f;
        if (canopen::encode_heartbeat(config_.node_id, canopen::kNmtBootUp, &f)) {
          send(tx, f, &counters_.heartbeats_sent);
        }
      }
      next_hb_us_ = now_us;
    }
    const std::uint32_t consumer = get(0x1016, 1);
    const std::int64_t consumer_us = std::int64_t(consumer & 0xFFFFu) * 1000;
    if (consumer_us > 0 && master_hb_seen_ && now_us - last_master_hb_us_ > consumer_us) {
      master_hb_seen_ = false;  // one event per loss; monitoring restarts with the next heartbeat
      ++counters_.consumer_timeouts;
      emcy(tx, canopen::kEmcyHeartbeat, 0x11);
      connection_lost();
    }
    const std::int64_t rpdo_us = std::int64_t(get(0x1401, 5)) * 1000;
    if (rpdo_us > 0 && rpdo2_seen_ && nmt_ == canopen::kNmtOperational &&
        now_us - last_rpdo2_us_ > rpdo_us) {
      rpdo2_seen_ = false;
      ++counters_.rpdo_timeouts;
      emcy(tx, canopen::kEmcyRpdoTimeout, 0x11);
      connection_lost();
    }
    const std::int64_t hb_us = std::int64_t(get(0x1017, 0)) * 1000;
    if (hb_us > 0 && now_us >= next_hb_us_) {
      if (heartbeats_ && !silent_) {
        CanFrame f;
        if (canopen::encode_heartbeat(config_.node_id, nmt_, &f)) send(tx, f, &counters_.heartbeats_sent);
      }
      next_hb_us_ = next_due(next_hb_us_, hb_us, now_us);
    }
  }

  /// A hand moves the unpowered motor to pos_turns at vel_turns_per_s (after advancing to
  /// now_us). False, and nothing changes, while powered (the motor holds) or for a non-finite
  /// value.
  bool move_by_hand(double pos_turns, double vel_turns_per_s, std::int64_t now_us) {
    advance(now_us);
    if (state_ == cia402::State::operation_enabled || state_ == cia402::State::quick_stop_active ||
        !std::isfinite(pos_turns) || !std::isfinite(vel_turns_per_s)) {
      return false;
    }
    plant_.set_state(pos_turns * config_.counts_per_turn, vel_turns_per_s * config_.vel_units_per_turn_per_s);
    return true;
  }

  /// End stops (a joint's hard limits, `roam drive-sim --robot`): after advancing to now_us,
  /// a position beyond [lo_turns, hi_turns] is put back on the stop and the velocity into it
  /// zeroed. True if it was beyond.
  bool limit_position(double lo_turns, double hi_turns, std::int64_t now_us) {
    advance(now_us);
    const double lo = lo_turns * config_.counts_per_turn, hi = hi_turns * config_.counts_per_turn;
    const double p = plant_.pos(), v = plant_.vel();
    if (p < lo) plant_.set_state(lo, v > 0.0 ? v : 0.0);
    else if (p > hi) plant_.set_state(hi, v < 0.0 ? v : 0.0);
    else return false;
    return true;
  }

  // ---- fault injection ----
  void set_heartbeats(bool on) { heartbeats_ = on; }
  void set_silent(bool on) { silent_ = on; }
  /// A slow drive: each SDO reply goes out `us` after the request (applied at once; at most one
  /// reply waits, a newer request sends the waiting one first). 0: at once.
  void set_sdo_reply_delay_us(std::int64_t us) { sdo_delay_us_ = us > 0 ? us : 0; }
  /// The drive resets (power glitch): defaults restored, boot-up message at the next step.
  void reboot() { boot(); }
  /// The next SDO access to index:sub is aborted with `code` (0: no injection).
  void inject_sdo_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
    abort_index_ = index;
    abort_sub_ = sub;
    abort_code_ = code;
  }
  /// A drive fault (e.g. 0x2310 overcurrent): Fault state, 0x603F set, EMCY sent now.
  void inject_fault(std::uint16_t error_code, Transport& tx) {
    state_ = cia402::State::fault;
    set(0x603F, 0, error_code);
    emcy(tx, error_code, 0x01);
  }

  // ---- observation ----
  cia402::State state() const { return state_; }
  std::uint8_t nmt_state() const { return nmt_; }
  std::uint16_t statusword() const { return statusword_now(); }
  double pos_turns() const { return plant_.pos() / config_.counts_per_turn; }
  double vel_turns_per_s() const { return plant_.vel() / config_.vel_units_per_turn_per_s; }
  std::int32_t target_velocity() const { return std::int32_t(get(0x60FF, 0)); }
  std::int8_t mode() const { return std::int8_t(std::uint8_t(get(0x6060, 0))); }
  std::uint16_t last_emcy() const { return last_emcy_; }
  /// An object's value (0 if absent), for tests.
  std::uint32_t object(std::uint16_t index, std::uint8_t sub) const { return get(index, sub); }
  const Cia402SimCounters& counters() const { return counters_; }

 private:
  struct Entry {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint8_t size;
    bool writable;
    std::uint32_t value;
  };
  struct Map {
    std::uint32_t entry[2];
  };
  static constexpr Map kRpdo1Map{{0x60400010u, 0x60600008u}};
  static constexpr Map kRpdo2Map{{0x607A0020u, 0x60FF0020u}};
  static constexpr Map kTpdo1Map{{0x60410010u, 0x60610008u}};
  static constexpr Map kTpdo2Map{{0x60640020u, 0x606C0020u}};

  void boot() {
    ++counters_.boots;
    count_ = 0;
    const std::uint8_t n = config_.node_id;
    add(0x1000, 0, 4, false, 0x00020192u);  // device type: CiA 402 drive
    add(0x1001, 0, 1, false, 0);
    add(0x1016, 0, 1, false, 1);
    add(0x1016, 1, 4, true, 0);
    add(0x1017, 0, 2, true, 0);
    const std::uint16_t comm[4] = {0x1400, 0x1401, 0x1800, 0x1801};
    const std::uint16_t map[4] = {0x1600, 0x1601, 0x1A00, 0x1A01};
    const std::uint32_t cob[4] = {canopen::kCobRpdo1 + n, canopen::kCobRpdo2 + n,
                                  canopen::kCobTpdo1 + n, canopen::kCobTpdo2 + n};
    for (int k = 0; k < 4; ++k) {
      add(comm[k], 0, 1, false, 5);
      add(comm[k], 1, 4, true, 0x80000000u | cob[k]);  // disabled
      add(comm[k], 2, 1, true, 0xFF);
      add(comm[k], 5, 2, true, 0);
      add(map[k], 0, 1, true, 0);
      add(map[k], 1, 4, true, 0);
      add(map[k], 2, 4, true, 0);
    }
    add(0x603F, 0, 2, false, 0);
    add(0x6007, 0, 2, true, 1);
    add(0x6040, 0, 2, true, 0);
    add(0x6041, 0, 2, false, 0);
    add(0x605A, 0, 2, true, 2);
    add(0x6060, 0, 1, true, 0);
    add(0x6061, 0, 1, false, 0);
    add(0x6064, 0, 4, false, 0);
    add(0x606C, 0, 4, false, 0);
    add(0x607A, 0, 4, true, 0);
    add(0x607F, 0, 4, true, config_.max_profile_vel_units);
    add(0x6083, 0, 4, true, config_.profile_accel_units);
    add(0x6084, 0, 4, true, config_.profile_decel_units != 0 ? config_.profile_decel_units : config_.profile_accel_units);
    add(0x6085, 0, 4, true, config_.quick_stop_decel_units);
    add(0x60FF, 0, 4, true, 0);
    nmt_ = canopen::kNmtPreOp;
    state_ = cia402::State::switch_on_disabled;  // "not ready" passes at once
    last_cw_ = 0;
    master_hb_seen_ = false;
    rpdo2_seen_ = false;
    reply_pending_ = false;
    boot_pending_ = true;
  }

  void add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, bool writable, std::uint32_t v) {
    if (count_ < kMaxEntries) od_[count_++] = Entry{index, sub, size, writable, v};
  }
  Entry* find(std::uint16_t index, std::uint8_t sub) {
    for (int i = 0; i < count_; ++i) {
      if (od_[i].index == index && od_[i].sub == sub) return &od_[i];
    }
    return nullptr;
  }
  bool has_index(std::uint16_t index) const {
    for (int i = 0; i < count_; ++i) {
      if (od_[i].index == index) return true;
    }
    return false;
  }
  std::uint32_t get(std::uint16_t index, std::uint8_t sub) const {
    for (int i = 0; i < count_; ++i) {
      if (od_[i].index == index && od_[i].sub == sub) return od_[i].value;
    }
    return 0;
  }
  void set(std::uint16_t index, std::uint8_t sub, std::uint32_t v) {
    if (Entry* e = find(index, sub)) e->value = v;
  }

  std::uint8_t master_consumed() const {
    const std::uint32_t c = get(0x1016, 1);
    return (c & 0xFFFFu) != 0 ? std::uint8_t((c >> 16) & 0x7F) : 0;
  }
  bool pdo_active(std::uint16_t comm, std::uint16_t map, const Map& layout) const {
    if (nmt_ != canopen::kNmtOperational) return false;
    if (get(comm, 1) & 0x80000000u) return false;
    return get(map, 0) == 2 && get(map, 1) == layout.entry[0] && get(map, 2) == layout.entry[1];
  }

  std::uint16_t statusword_now() const {
    std::uint16_t sw = std::uint16_t(cia402::statusword_of(state_) | cia402::kSwVoltageEnabled |
                                      cia402::kSwRemote);
    const double target = double(std::int32_t(get(0x60FF, 0)));
    if (state_ == cia402::State::operation_enabled &&
        std::fabs(plant_.vel() - target) <= 0.01 * config_.vel_units_per_turn_per_s) {
      sw = std::uint16_t(sw | cia402::kSwTargetReached);
    }
    return sw;
  }

  void on_nmt(std::uint8_t cs, std::int64_t /*now_us*/) {
    const std::uint8_t before = nmt_;
    switch (cs) {
      case canopen::kNmtStart: nmt_ = canopen::kNmtOperational; break;
      case canopen::kNmtStop: nmt_ = canopen::kNmtStopped; break;
      case canopen::kNmtPreOperational: nmt_ = canopen::kNmtPreOp; break;
      case canopen::kNmtResetNode:
      case canopen::kNmtResetCommunication: boot(); return;
      default: return;
    }
    if (before == canopen::kNmtOperational && nmt_ != canopen::kNmtOperational) connection_lost();
  }

  void on_sync(Transport& tx) {
    ++counters_.syncs;
    if (nmt_ != canopen::kNmtOperational || silent_) return;
    CanFrame f;
    if (pdo_active(0x1800, 0x1A00, kTpdo1Map) && get(0x1800, 2) == 1 &&
        canopen::encode_tpdo1(config_.node_id, statusword_now(), mode(), &f)) {
      send(tx, f, &counters_.tpdos_sent);
    }
    if (pdo_active(0x1801, 0x1A01, kTpdo2Map) && get(0x1801, 2) == 1 &&
        canopen::encode_tpdo2(config_.node_id, std::int32_t(std::lround(clamp_i32(plant_.pos()))),
                              std::int32_t(std::lround(clamp_i32(plant_.vel()))), &f)) {
      send(tx, f, &counters_.tpdos_sent);
    }
  }

  static double clamp_i32(double v) {
    return v > 2147483647.0 ? 2147483647.0 : (v < -2147483648.0 ? -2147483648.0 : v);
  }

  void on_controlword(std::uint16_t cw) {
    set(0x6040, 0, cw);
    const bool reset_edge = (cw & cia402::kCwFaultResetBit) && !(last_cw_ & cia402::kCwFaultResetBit);
    last_cw_ = cw;
    if (state_ == cia402::State::fault) {
      if (reset_edge) {
        state_ = cia402::State::switch_on_disabled;
        set(0x603F, 0, 0);
      }
      return;
    }
    state_ = cia402::transition(state_, cia402::decode_command(cw));
  }

  // The 0x6007 reaction (only matters while operation is enabled).
  void connection_lost() {
    if (state_ != cia402::State::operation_enabled) return;
    switch (std::int16_t(std::uint16_t(get(0x6007, 0)))) {
      case 1: state_ = cia402::State::fault; break;
      case 2: state_ = cia402::State::switch_on_disabled; break;
      case 3: state_ = cia402::State::quick_stop_active; break;
      default: break;
    }
  }

  void reply(Transport& tx, const CanFrame& f, bool is_abort, std::int64_t now_us) {
    if (sdo_delay_us_ == 0) {
      std::uint64_t dummy = 0;
      send(tx, f, is_abort ? &counters_.sdo_aborts : &dummy);
      return;
    }
    if (reply_pending_) {
      std::uint64_t dummy = 0;
      send(tx, pending_reply_, pending_is_abort_ ? &counters_.sdo_aborts : &dummy);
    }
    pending_reply_ = f;
    pending_is_abort_ = is_abort;
    reply_due_us_ = now_us + sdo_delay_us_;
    reply_pending_ = true;
  }

  void on_sdo(const CanFrame& f, Transport& tx, std::int64_t now_us) {
    canopen::Sdo r;
    const std::uint8_t n = config_.node_id;
    CanFrame out;
    if (canopen::decode_sdo_request(f, &r) != canopen::Decode::ok) {
      ++counters_.malformed;
      if (f.len == 8 && is_classic_standard_data(f)) {
        const std::uint16_t index = std::uint16_t(f.data[1] | (f.data[2] << 8));
        if (canopen::encode_sdo_abort(n, index, f.data[3], canopen::kSdoAbortBadCommand, false, &out)) {
          reply(tx, out, true, now_us);
        }
      }
      return;
    }
    if (r.kind == canopen::SdoKind::abort) return;  // the client gave up: nothing pending here
    ++counters_.sdo_requests;
    const std::uint32_t code = sdo_access(r);
    if (code != 0) {
      if (canopen::encode_sdo_abort(n, r.index, r.sub, code, false, &out)) reply(tx, out, true, now_us);
      return;
    }
    bool ok = false;
    if (r.kind == canopen::SdoKind::download) {
      ok = canopen::encode_sdo_download_ack(n, r.index, r.sub, &out);
    } else {
      ok = canopen::encode_sdo_upload_reply(n, r.index, r.sub, read(r.index, r.sub),
                                            find(r.index, r.sub)->size, &out);
    }
    if (ok) reply(tx, out, false, now_us);
  }

  // 0: done; else the abort code.
  std::uint32_t sdo_access(const canopen::Sdo& r) {
    if (abort_code_ != 0 && r.index == abort_index_ && r.sub == abort_sub_) {
      const std::uint32_t c = abort_code_;
      abort_code_ = 0;
      return c;
    }
    Entry* e = find(r.index, r.sub);
    if (e == nullptr) return has_index(r.index) ? canopen::kSdoAbortNoSub : canopen::kSdoAbortNoObject;
    if (r.kind == canopen::SdoKind::upload) return 0;
    if (!e->writable) return canopen::kSdoAbortReadOnly;
    if (r.size != e->size) return canopen::kSdoAbortLength;
    const bool is_map = (r.index >= 0x1600 && r.index <= 0x1601) || (r.index >= 0x1A00 && r.index <= 0x1A01);
    if (is_map) {
      const std::uint16_t comm = std::uint16_t(r.index >= 0x1A00 ? r.index - 0x1A00 + 0x1800 : r.index - 0x1600 + 0x1400);
      if (!(get(comm, 1) & 0x80000000u)) return canopen::kSdoAbortUnsupported;
      if (r.sub == 0 && r.value > 2) return canopen::kSdoAbortPdoLength;
    }
    e->value = r.value;
    if (r.index == 0x1016) master_hb_seen_ = false;  // new consumer setting: restart
    if (r.index == 0x6040) on_controlword(std::uint16_t(r.value));
    return 0;
  }

  std::uint32_t read(std::uint16_t index, std::uint8_t sub) const {
    switch (index) {
      case 0x6041: return statusword_now();
      case 0x6061: return get(0x6060, 0);
      case 0x6064: return std::uint32_t(std::int32_t(std::lround(clamp_i32(plant_.pos()))));
      case 0x606C: return std::uint32_t(std::int32_t(std::lround(clamp_i32(plant_.vel()))));
      default: return get(index, sub);
    }
  }

  void emcy(Transport& tx, std::uint16_t code, std::uint8_t reg) {
    last_emcy_ = code;
    set(0x1001, 0, reg);
    if (silent_) return;
    canopen::Emcy e;
    e.error_code = code;
    e.error_register = reg;
    CanFrame f;
    if (canopen::encode_emcy(config_.node_id, e, &f)) send(tx, f, &counters_.emcys_sent);
  }

  void advance(std::int64_t now_us) {
    plant_.advance(now_us, [this](double h) { substep(h); });
  }
  void substep(double h) {
    const std::int8_t m = mode();
    const bool velocity_mode = m == cia402::kModeProfileVelocity || m == cia402::kModeCyclicSyncVelocity;
    sim::PlantInput in;
    in.tau_s = sim::VelocityPlant::kCoastTimeConstantS;
    in.accel = double(get(0x6083, 0));
    in.pos_per_vel = config_.counts_per_turn / config_.vel_units_per_turn_per_s;
    if (state_ == cia402::State::operation_enabled && velocity_mode) {
      // the target clamped to ±0x607F; speeding up at 0x6083, slowing down at 0x6084
      const double vmax = double(get(0x607F, 0));
      const double target = double(std::int32_t(get(0x60FF, 0)));
      in.target = target > vmax ? vmax : (target < -vmax ? -vmax : target);
      const double v = plant_.vel();
      if (in.target * v < 0.0 || std::fabs(in.target) < std::fabs(v)) in.accel = double(get(0x6084, 0));
      in.tau_s = config_.vel_time_constant_s;
      in.limited = true;
    } else if (state_ == cia402::State::quick_stop_active) {
      in.accel = double(get(0x6085, 0));
      in.tau_s = 0.0;
      in.limited = true;
    }
    plant_.integrate(h, in);
    if (state_ == cia402::State::quick_stop_active && plant_.vel() == 0.0) {
      state_ = cia402::State::switch_on_disabled;  // 0x605A = 2: ramp, then switch-on disabled
    }
  }

  void send(Transport& tx, const CanFrame& f, std::uint64_t* sent) {
    if (silent_) return;  // fault injection: the drive sends nothing at all
    if (tx.send(f) == TxStatus::ok) {
      ++*sent;
    } else {
      ++counters_.tx_failures;
    }
  }

  Cia402SimConfig config_;
  Entry od_[kMaxEntries] = {};
  int count_ = 0;
  std::uint8_t nmt_ = canopen::kNmtPreOp;
  cia402::State state_ = cia402::State::switch_on_disabled;
  std::uint16_t last_cw_ = 0;
  sim::VelocityPlant plant_;  // position and velocity units
  bool boot_pending_ = false;
  std::int64_t next_hb_us_ = 0;
  bool master_hb_seen_ = false;
  std::int64_t last_master_hb_us_ = 0;
  bool rpdo2_seen_ = false;
  std::int64_t last_rpdo2_us_ = 0;
  bool heartbeats_ = true;
  bool silent_ = false;
  std::uint16_t abort_index_ = 0;
  std::uint8_t abort_sub_ = 0;
  std::uint32_t abort_code_ = 0;
  std::uint16_t last_emcy_ = 0;
  std::int64_t sdo_delay_us_ = 0;
  bool reply_pending_ = false;
  bool pending_is_abort_ = false;
  CanFrame pending_reply_;
  std::int64_t reply_due_us_ = 0;
  Cia402SimCounters counters_;
};

}  // namespace roam::port

#endif  // ROAM_PORT_SIM_CIA402_SIM_HPP_INCLUDED
