// roam/port/sdo_client.hpp — a tiny expedited SDO client: a fixed-capacity list of writes
// issued one at a time, each waiting for its ack under a timeout; and the CiA 402 start-up
// configuration of the note as such a list. No heap, no exceptions, no sleeping (clock-driven).
//
//   roam::port::SdoWriteList<48> list;
//   roam::port::Cia402Startup st;  st.node_id = 2;                 // the note's values
//   roam::port::build_cia402_startup(st, &list);                    // false: list too small
//   roam::port::SdoClient<48> sdo(transport);
//   sdo.start(2, list, now_us);                                     // sends the first write
//   for (each received frame) sdo.on_frame(frame, now_us);         // the ack sends the next
//   sdo.poll(now_us);                                               // timeout
//   if (sdo.result().status == SdoStatus::aborted) ... result().index/sub/code name the failure
//
// Contracts:
//  - exactly one request outstanding; the next write goes out on the ack of the previous.
//  - a reply counts only if it echoes the outstanding index:sub; other replies on 0x580+N are
//    counted (stale) and ignored. An abort of the outstanding object ends the list (aborted,
//    with the code); no reply within timeout_us ends it (timed_out, code 0x05040000) and the
//    client sends an abort to the server so a late reply cannot be mistaken for the next one.
//  - a write that cannot be sent ends the list (tx_failed). Nothing is retried.
#ifndef ROAM_PORT_SDO_CLIENT_HPP_INCLUDED
#define ROAM_PORT_SDO_CLIENT_HPP_INCLUDED

#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

struct SdoWrite {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 4;  ///< bytes on the wire: 1, 2, 3 or 4 (the object's type size)
  std::uint32_t value = 0;
};

template <int kCapacity>
class SdoWriteList {
  static_assert(kCapacity >= 1, "capacity must be positive");

 public:
  /// False (and nothing added) when full or the size is not 1..4.
  bool add(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    if (count_ >= kCapacity || size < 1 || size > 4) return false;
    items_[count_++] = SdoWrite{index, sub, size, value};
    return true;
  }
  void clear() { count_ = 0; }
  int size() const { return count_; }
  const SdoWrite& operator[](int i) const { return items_[i]; }

 private:
  SdoWrite items_[kCapacity];
  int count_ = 0;
};

enum class SdoStatus : std::uint8_t { idle, busy, done, aborted, timed_out, tx_failed };

/// Where a write list stands, or why it stopped: step = the write (0-based), index:sub its
/// object, code the abort code (aborted; 0x05040000 for timed_out).
struct SdoResult {
  SdoStatus status = SdoStatus::idle;
  int step = 0;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t code = 0;
};

struct SdoCounters {
  std::uint64_t requests = 0;
  std::uint64_t acks = 0;
  std::uint64_t aborts = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t stale_replies = 0;   ///< replies that did not match the outstanding request
  std::uint64_t malformed = 0;
  std::uint64_t tx_failures = 0;
};

template <int kCapacity>
class SdoClient {
 public:
  explicit SdoClient(Transport& transport, std::int64_t timeout_us = 100'000)
      : transport_(transport), timeout_us_(timeout_us) {}

  void set_timeout_us(std::int64_t t) { timeout_us_ = t; }

  /// Starts the list on `node_id` (copied); false if the node is invalid or the first
  /// request can't be sent (result says which).
  bool start(std::uint8_t node_id, const SdoWriteList<kCapacity>& list, std::int64_t now_us) {
    list_ = list;
    node_ = node_id;
    result_ = SdoResult{};
    if (!canopen::valid_node(node_id)) {
      result_.status = SdoStatus::tx_failed;
      return false;
    }
    if (list_.size() == 0) {
      result_.status = SdoStatus::done;
      return true;
    }
    result_.status = SdoStatus::busy;
    return issue(0, now_us);
  }
  /// Stops waiting (a disarm): status back to idle; a late reply is then stale.
  void cancel() {
    if (result_.status == SdoStatus::busy) result_.status = SdoStatus::idle;
  }

  /// True if the frame is an SDO reply of our node (consumed, even if stale or malformed).
  bool on_frame(const CanFrame& f, std::int64_t now_us) {
    if (node_ == 0 || (f.flags & kFlagExtended) || f.id != canopen::kCobSdoTx + node_) return false;
    canopen::Sdo r;
    if (canopen::decode_sdo_response(f, &r) != canopen::Decode::ok) {
      ++counters_.malformed;
      return true;
    }
    if (result_.status != SdoStatus::busy || r.index != result_.index || r.sub != result_.sub) {
      ++counters_.stale_replies;
      return true;
    }
    if (r.kind == canopen::SdoKind::abort) {
      ++counters_.aborts;
      result_.status = SdoStatus::aborted;
      result_.code = r.value;
      return true;
    }
    if (r.kind != canopen::SdoKind::download_ack) {
      ++counters_.stale_replies;  // an upload reply to a write: not ours
      return true;
    }
    ++counters_.acks;
    const int next = result_.step + 1;
    if (next >= list_.size()) {
      result_.status = SdoStatus::done;
    } else {
      issue(next, now_us);
    }
    return true;
  }

  void poll(std::int64_t now_us) {
    if (result_.status != SdoStatus::busy || now_us - sent_us_ <= timeout_us_) return;
    ++counters_.timeouts;
    result_.status = SdoStatus::timed_out;
    result_.code = canopen::kSdoAbortTimeout;
    CanFrame f;  // tell the server (CiA 301: the client aborts a transfer it gives up)
    if (!canopen::encode_sdo_abort(node_, result_.index, result_.sub, canopen::kSdoAbortTimeout,
                                   true, &f) ||
        transport_.send(f) != TxStatus::ok) {
      ++counters_.tx_failures;  // the result stays timed_out: the abort is only a courtesy
    }
  }

  const SdoResult& result() const { return result_; }
  bool busy() const { return result_.status == SdoStatus::busy; }
  bool done() const { return result_.status == SdoStatus::done; }
  bool failed() const {
    return result_.status == SdoStatus::aborted || result_.status == SdoStatus::timed_out ||
           result_.status == SdoStatus::tx_failed;
  }
  const SdoCounters& counters() const { return counters_; }

 private:
  bool issue(int step, std::int64_t now_us) {
    const SdoWrite& w = list_[step];
    result_.step = step;
    result_.index = w.index;
    result_.sub = w.sub;
    sent_us_ = now_us;
    CanFrame f;
    if (!canopen::encode_sdo_download(node_, w.index, w.sub, w.value, w.size, &f) ||
        transport_.send(f) != TxStatus::ok) {
      ++counters_.tx_failures;
      result_.status = SdoStatus::tx_failed;
      return false;
    }
    ++counters_.requests;
    return true;
  }

  Transport& transport_;
  std::int64_t timeout_us_;
  SdoWriteList<kCapacity> list_;
  std::uint8_t node_ = 0;
  SdoResult result_;
  std::int64_t sent_us_ = 0;
  SdoCounters counters_;
};

// ---- the CiA 402 start-up configuration (docs/can.md §1.1) ------------------------------

/// What the master writes into a drive in pre-operational before NMT start.
struct Cia402Startup {
  std::uint8_t node_id = 2;
  std::uint8_t master_node_id = 1;          ///< the producer the drive consumes (0x1016)
  std::uint16_t master_heartbeat_timeout_ms = 300;  ///< 0x1016:01 time; 0: don't consume
  std::uint16_t producer_heartbeat_ms = 100;        ///< 0x1017: the drive's heartbeat
  std::int8_t mode = 3;                      ///< 0x6060: 3 PV, 9 CSV
  std::int16_t abort_connection_option = 3;  ///< 0x6007: 3 = quick stop on connection loss
  std::uint16_t rpdo_timeout_ms = 100;       ///< 0x1401:05 RPDO2 event timer (drive-side watchdog); 0: off
  bool map_pdos = true;                      ///< write the four PDO maps (else: the drive's own)
  /// Drive-side limits in the drive's units (velocity units, velocity units/s); 0: not
  /// written (the drive keeps its own). 0x607F max profile velocity, 0x6083 profile
  /// acceleration, 0x6084 profile deceleration, 0x6085 quick stop deceleration (UNSIGNED32).
  std::uint32_t max_profile_velocity = 0;
  std::uint32_t profile_acceleration = 0;
  std::uint32_t profile_deceleration = 0;
  std::uint32_t quick_stop_deceleration = 0;
};

/// The number of writes build_cia402_startup() produces with map_pdos.
inline constexpr int kCia402StartupWrites = 33;
/// The drive-side limit writes (0x607F, 0x6083, 0x6084, 0x6085) added when they are set.
inline constexpr int kCia402LimitWrites = 4;

/// Appends the start-up writes to *list, in this order: for each of RPDO1, RPDO2, TPDO1,
/// TPDO2: disable (COB-ID bit 31), clear the mapping count, the entries, the count, the
/// transmission type (RPDO 255 = act on reception; TPDO 1 = every SYNC), [RPDO2: event timer],
/// enable; then 0x1016:01, 0x1017:00, 0x6060:00, 0x6007:00; then the drive-side limits that
/// are set (non-zero): 0x607F, 0x6083, 0x6084, 0x6085. False if the list is too small or the
/// node IDs are invalid (the list is then incomplete: don't use it).
template <int kCapacity>
bool build_cia402_startup(const Cia402Startup& s, SdoWriteList<kCapacity>* list) {
  using canopen::mapping_entry;
  if (!canopen::valid_node(s.node_id) || !canopen::valid_node(s.master_node_id)) return false;
  bool ok = true;
  struct Pdo {
    std::uint16_t comm;
    std::uint16_t map;
    std::uint32_t cob;
    std::uint32_t entry[2];
    std::uint8_t type;
    bool watchdog;
  };
  const Pdo pdos[4] = {
      {0x1400, 0x1600, canopen::kCobRpdo1 + s.node_id,
       {mapping_entry(0x6040, 0, 16), mapping_entry(0x6060, 0, 8)}, 0xFF, false},
      {0x1401, 0x1601, canopen::kCobRpdo2 + s.node_id,
       {mapping_entry(0x607A, 0, 32), mapping_entry(0x60FF, 0, 32)}, 0xFF, true},
      {0x1800, 0x1A00, canopen::kCobTpdo1 + s.node_id,
       {mapping_entry(0x6041, 0, 16), mapping_entry(0x6061, 0, 8)}, 1, false},
      {0x1801, 0x1A01, canopen::kCobTpdo2 + s.node_id,
       {mapping_entry(0x6064, 0, 32), mapping_entry(0x606C, 0, 32)}, 1, false},
  };
  if (s.map_pdos) {
    for (const Pdo& p : pdos) {
      ok = ok && list->add(p.comm, 1, 0x80000000u | p.cob, 4);  // disable while mapping
      ok = ok && list->add(p.map, 0, 0, 1);
      ok = ok && list->add(p.map, 1, p.entry[0], 4);
      ok = ok && list->add(p.map, 2, p.entry[1], 4);
      ok = ok && list->add(p.map, 0, 2, 1);
      ok = ok && list->add(p.comm, 2, p.type, 1);
      if (p.watchdog) ok = ok && list->add(p.comm, 5, s.rpdo_timeout_ms, 2);
      ok = ok && list->add(p.comm, 1, p.cob, 4);
    }
  }
  const std::uint32_t consumer =
      s.master_heartbeat_timeout_ms == 0
          ? 0u
          : (std::uint32_t(s.master_node_id) << 16) | s.master_heartbeat_timeout_ms;
  ok = ok && list->add(0x1016, 1, consumer, 4);
  ok = ok && list->add(0x1017, 0, s.producer_heartbeat_ms, 2);
  ok = ok && list->add(0x6060, 0, std::uint8_t(s.mode), 1);
  ok = ok && list->add(0x6007, 0, std::uint16_t(s.abort_connection_option), 2);
  const struct {
    std::uint16_t index;
    std::uint32_t value;
  } limits[4] = {{0x607F, s.max_profile_velocity},
                 {0x6083, s.profile_acceleration},
                 {0x6084, s.profile_deceleration},
                 {0x6085, s.quick_stop_deceleration}};
  for (const auto& l : limits) {
    if (l.value != 0) ok = ok && list->add(l.index, 0, l.value, 4);
  }
  return ok;
}

/// The number of writes build_cia402_feedback_startup() produces.
inline constexpr int kCia402FeedbackStartupWrites = 18;

/// The start-up writes of a drive that is only read, never commanded (kinesthetic teaching,
/// feedback_reader.hpp), in this order: RPDO1 and RPDO2 disabled (COB-ID bit 31: no frame on
/// the bus can reach the controlword or a target); TPDO1 (0x6041, 0x6061) and TPDO2 (0x6064,
/// 0x606C) mapped as in build_cia402_startup, transmission type 1 (every SYNC); 0x1016:01 = 0
/// (no master heartbeat consumer: the drive holds no torque, so the master's going away needs
/// no reaction, and leaves no EMCY behind); 0x1017 = producer_heartbeat_ms. Nothing else: no
/// mode, no 0x6007, no limits. False if the list is too small or the node ID is invalid.
template <int kCapacity>
bool build_cia402_feedback_startup(std::uint8_t node_id, std::uint16_t producer_heartbeat_ms,
                                   SdoWriteList<kCapacity>* list) {
  using canopen::mapping_entry;
  if (!canopen::valid_node(node_id)) return false;
  bool ok = list->add(0x1400, 1, 0x80000000u | (canopen::kCobRpdo1 + node_id), 4);
  ok = ok && list->add(0x1401, 1, 0x80000000u | (canopen::kCobRpdo2 + node_id), 4);
  const struct {
    std::uint16_t comm, map;
    std::uint32_t cob, entry0, entry1;
  } tpdos[2] = {{0x1800, 0x1A00, canopen::kCobTpdo1 + node_id, mapping_entry(0x6041, 0, 16),
                 mapping_entry(0x6061, 0, 8)},
                {0x1801, 0x1A01, canopen::kCobTpdo2 + node_id, mapping_entry(0x6064, 0, 32),
                 mapping_entry(0x606C, 0, 32)}};
  for (const auto& p : tpdos) {
    ok = ok && list->add(p.comm, 1, 0x80000000u | p.cob, 4);  // disable while mapping
    ok = ok && list->add(p.map, 0, 0, 1);
    ok = ok && list->add(p.map, 1, p.entry0, 4);
    ok = ok && list->add(p.map, 2, p.entry1, 4);
    ok = ok && list->add(p.map, 0, 2, 1);
    ok = ok && list->add(p.comm, 2, 1, 1);
    ok = ok && list->add(p.comm, 1, p.cob, 4);
  }
  ok = ok && list->add(0x1016, 1, 0, 4);
  ok = ok && list->add(0x1017, 0, producer_heartbeat_ms, 2);
  return ok;
}

inline const char* sdo_status_name(SdoStatus s) {
  switch (s) {
    case SdoStatus::idle: return "idle";
    case SdoStatus::busy: return "busy";
    case SdoStatus::done: return "done";
    case SdoStatus::aborted: return "aborted";
    case SdoStatus::timed_out: return "timed out";
    case SdoStatus::tx_failed: return "tx failed";
  }
  return "?";
}

}  // namespace roam::port

#endif  // ROAM_PORT_SDO_CLIENT_HPP_INCLUDED
