// roam/port/canopen_codec.hpp — the CANopen (CiA 301) messages a minimal velocity-streaming
// master needs, as pure functions: message → frame, frame → message. Header-only, no heap, no
// exceptions, no OS headers (same code on a microcontroller).
//
//   using namespace roam::port;
//   CanFrame f;
//   canopen::encode_nmt(canopen::kNmtStart, 2, &f);              // 000#0102
//   canopen::encode_sdo_download(2, 0x6060, 0, 3, 1, &f);         // 602#2F60600003000000
//   canopen::encode_rpdo2(2, 0, 1000, &f);                        // 302#00000000E8030000
//   canopen::Tpdo1 s;
//   if (canopen::decode_tpdo1(rx, &s) == canopen::Decode::ok) ... // 182#370603 → 0x0637, mode 3
//
// The protocol (CiA 301 predefined connection set, node-ID N = 1..127; docs/can.md §1.1):
//  - NMT 0x000 [cs, N] (N 0 = all) · SYNC 0x080 (len 0, or 1 with a counter) · EMCY 0x080+N
//    [EEC LE, error register, 5 manufacturer bytes] · heartbeat/boot-up 0x700+N [NMT state].
//  - expedited SDO: client → server 0x600+N, server → client 0x580+N, always 8 bytes:
//    [cs, index LE, sub, data LE]. Download cs 0x2F/0x2B/0x27/0x23 (1/2/3/4 bytes), ack 0x60;
//    upload request 0x40, reply 0x4F/0x4B/0x47/0x43; abort 0x80 with the u32 abort code.
//  - the PDO layout of the note (ros2_canopen's CiA 402 test map): RPDO1 0x200+N = controlword
//    U16 + modes of operation I8 (3 bytes); RPDO2 0x300+N = target position I32 + target
//    velocity I32 (8); TPDO1 0x180+N = statusword U16 + mode display I8 (3); TPDO2 0x280+N =
//    position actual I32 + velocity actual I32 (8). All little-endian.
//  - encoders refuse node IDs outside 1..127 (NMT also takes 0) and return false, frame
//    untouched; decoders check the ID, the flags (classic, standard, data) and the exact
//    length; anything else is a `Decode` error, never a partial message.
#ifndef ROAM_PORT_CANOPEN_CODEC_HPP_INCLUDED
#define ROAM_PORT_CANOPEN_CODEC_HPP_INCLUDED

#include <cstdint>

#include "roam/port/byte_order.hpp"
#include "roam/port/can_frame.hpp"

namespace roam::port::canopen {

inline constexpr std::uint8_t kMaxNodeId = 127;

// Function codes of the predefined connection set (COB-ID = base + node ID).
inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobSync = 0x080;
inline constexpr std::uint32_t kCobEmcy = 0x080;
inline constexpr std::uint32_t kCobTpdo1 = 0x180;
inline constexpr std::uint32_t kCobRpdo1 = 0x200;
inline constexpr std::uint32_t kCobTpdo2 = 0x280;
inline constexpr std::uint32_t kCobRpdo2 = 0x300;
inline constexpr std::uint32_t kCobSdoTx = 0x580;  ///< server (drive) → client (master)
inline constexpr std::uint32_t kCobSdoRx = 0x600;  ///< client → server
inline constexpr std::uint32_t kCobHeartbeat = 0x700;

/// What a CiA 402 drive sends that its master consumes (each + the node ID): EMCY, TPDO1, TPDO2,
/// SDO replies, heartbeat — the adapter's and the feedback reader's frames, and the receive
/// filters of whoever runs them.
inline constexpr std::uint32_t kDriveToMasterCobs[] = {kCobEmcy, kCobTpdo1, kCobTpdo2, kCobSdoTx, kCobHeartbeat};
inline constexpr int kDriveToMasterCobCount = int(sizeof kDriveToMasterCobs / sizeof kDriveToMasterCobs[0]);

/// True when `f` is a standard-ID frame of kDriveToMasterCobs from drive `node_id` (malformed
/// or not: the caller counts a malformed one as its own).
inline bool is_from_drive(const CanFrame& f, std::uint8_t node_id) {
  if ((f.flags & kFlagExtended) || f.id > kCanStandardIdMask) return false;
  for (const std::uint32_t cob : kDriveToMasterCobs) {
    if (f.id == cob + node_id) return true;
  }
  return false;
}

enum NmtCommand : std::uint8_t {
  kNmtStart = 0x01,
  kNmtStop = 0x02,
  kNmtPreOperational = 0x80,
  kNmtResetNode = 0x81,
  kNmtResetCommunication = 0x82,
};

/// NMT states as the heartbeat carries them.
enum NmtState : std::uint8_t {
  kNmtBootUp = 0x00,
  kNmtStopped = 0x04,
  kNmtOperational = 0x05,
  kNmtPreOp = 0x7F,
};

// Emergency error codes used here (CANopenNode CO_Emergency.h).
inline constexpr std::uint16_t kEmcyNoError = 0x0000;         ///< "error reset"
inline constexpr std::uint16_t kEmcyHeartbeat = 0x8130;       ///< life guard / heartbeat error
inline constexpr std::uint16_t kEmcyRpdoTimeout = 0x8250;
inline constexpr std::uint16_t kEmcyGeneric = 0x1000;

// SDO abort codes used here (CiA 301).
inline constexpr std::uint32_t kSdoAbortTimeout = 0x05040000u;
inline constexpr std::uint32_t kSdoAbortBadCommand = 0x05040001u;
inline constexpr std::uint32_t kSdoAbortUnsupported = 0x06010000u;
inline constexpr std::uint32_t kSdoAbortReadOnly = 0x06010002u;
inline constexpr std::uint32_t kSdoAbortNoObject = 0x06020000u;
inline constexpr std::uint32_t kSdoAbortPdoLength = 0x06040042u;
inline constexpr std::uint32_t kSdoAbortLength = 0x06070010u;
inline constexpr std::uint32_t kSdoAbortNoSub = 0x06090011u;
inline constexpr std::uint32_t kSdoAbortValueRange = 0x06090030u;
inline constexpr std::uint32_t kSdoAbortGeneral = 0x08000000u;

enum class Decode : std::uint8_t {
  ok,
  wrong_id,    ///< another message (function code or node out of range)
  bad_frame,   ///< extended, remote or FD frame
  bad_length,  ///< the payload length is not the message's
  bad_value,   ///< a command specifier or field the message cannot carry
};

constexpr bool valid_node(std::uint8_t node_id) { return node_id >= 1 && node_id <= kMaxNodeId; }
/// The node of `id` when it lies in [base + 1, base + 127], else 0.
constexpr std::uint8_t node_in(std::uint32_t id, std::uint32_t base) {
  return id > base && id <= base + kMaxNodeId ? std::uint8_t(id - base) : 0;
}
/// A PDO mapping entry (0x16xx/0x1Axx sub ≥ 1): index << 16 | sub << 8 | bit length.
constexpr std::uint32_t mapping_entry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return (std::uint32_t(index) << 16) | (std::uint32_t(sub) << 8) | bits;
}

namespace detail {
using bytes::get_i32;  // little-endian fields: byte_order.hpp
using bytes::get_i8;
using bytes::get_u16;
using bytes::get_u32;
using bytes::put_u16;
using bytes::put_u32;
inline void start(CanFrame* f, std::uint32_t id, std::uint8_t len) {
  *f = CanFrame{};
  f->id = id;
  f->len = len;
}
/// Classic data frame of base + node with exactly `len` bytes; *node = the node.
inline Decode check(const CanFrame& f, std::uint32_t base, std::uint8_t len, std::uint8_t* node) {
  if (!is_classic_standard_data(f)) return Decode::bad_frame;
  const std::uint8_t n = node_in(f.id, base);
  if (n == 0) return Decode::wrong_id;
  if (f.len != len) return Decode::bad_length;
  *node = n;
  return Decode::ok;
}
}  // namespace detail

// ---- NMT, SYNC, heartbeat -------------------------------------------------------------------
/// One of the five NMT command specifiers of CiA 301.
constexpr bool is_nmt_command(std::uint8_t cs) {
  return cs == kNmtStart || cs == kNmtStop || cs == kNmtPreOperational || cs == kNmtResetNode ||
         cs == kNmtResetCommunication;
}
inline bool encode_nmt(std::uint8_t cs, std::uint8_t node_id, CanFrame* f) {
  if (node_id > kMaxNodeId) return false;  // 0 = all nodes
  if (!is_nmt_command(cs)) return false;
  detail::start(f, kCobNmt, 2);
  f->data[0] = cs;
  f->data[1] = node_id;
  return true;
}
inline Decode decode_nmt(const CanFrame& f, std::uint8_t* cs, std::uint8_t* node_id) {
  if (!is_classic_standard_data(f)) return Decode::bad_frame;
  if (f.id != kCobNmt) return Decode::wrong_id;
  if (f.len != 2) return Decode::bad_length;
  // An unknown command specifier is a field the message cannot carry (as encode_nmt refuses it).
  if (f.data[1] > kMaxNodeId || !is_nmt_command(f.data[0])) return Decode::bad_value;
  *cs = f.data[0];
  *node_id = f.data[1];
  return Decode::ok;
}

inline void encode_sync(CanFrame* f) { detail::start(f, kCobSync, 0); }
/// SYNC without (len 0) or with (len 1) the counter of CiA 301 1019h.
inline Decode decode_sync(const CanFrame& f) {
  if (!is_classic_standard_data(f)) return Decode::bad_frame;
  if (f.id != kCobSync) return Decode::wrong_id;
  if (f.len > 1) return Decode::bad_length;
  return Decode::ok;
}

struct Heartbeat {
  std::uint8_t node_id = 0;
  std::uint8_t state = kNmtBootUp;  ///< NmtState; 0x00 = boot-up message
};
inline bool encode_heartbeat(std::uint8_t node_id, std::uint8_t state, CanFrame* f) {
  if (!valid_node(node_id)) return false;
  detail::start(f, kCobHeartbeat + node_id, 1);
  f->data[0] = state;
  return true;
}
inline Decode decode_heartbeat(const CanFrame& f, Heartbeat* hb) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobHeartbeat, 1, &n);
  if (d != Decode::ok) return d;
  hb->node_id = n;
  hb->state = std::uint8_t(f.data[0] & 0x7F);  // bit 7 is the node-guarding toggle
  return Decode::ok;
}

// ---- EMCY ------------------------------------------------------------------------------------
struct Emcy {
  std::uint8_t node_id = 0;
  std::uint16_t error_code = 0;       ///< EEC
  std::uint8_t error_register = 0;    ///< object 0x1001
  std::uint8_t manufacturer[5] = {};
};
inline bool encode_emcy(std::uint8_t node_id, const Emcy& e, CanFrame* f) {
  if (!valid_node(node_id)) return false;
  detail::start(f, kCobEmcy + node_id, 8);
  detail::put_u16(f->data, e.error_code);
  f->data[2] = e.error_register;
  for (int i = 0; i < 5; ++i) f->data[3 + i] = e.manufacturer[i];
  return true;
}
inline Decode decode_emcy(const CanFrame& f, Emcy* e) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobEmcy, 8, &n);
  if (d != Decode::ok) return d;
  e->node_id = n;
  e->error_code = detail::get_u16(f.data);
  e->error_register = f.data[2];
  for (int i = 0; i < 5; ++i) e->manufacturer[i] = f.data[3 + i];
  return Decode::ok;
}

// ---- expedited SDO ---------------------------------------------------------------------------
enum class SdoKind : std::uint8_t { download, upload, download_ack, upload_reply, abort };

/// One expedited SDO message, either direction. `size` = data bytes (1..4; 0 = unspecified
/// for an upload request, an ack or an abort).
struct Sdo {
  std::uint8_t node_id = 0;
  SdoKind kind = SdoKind::download;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;       ///< data (download/upload reply) or the abort code
  std::uint8_t size = 0;
};

namespace detail {
inline void sdo_start(CanFrame* f, std::uint32_t base, std::uint8_t node, std::uint8_t cs,
                      std::uint16_t index, std::uint8_t sub) {
  start(f, base + node, 8);
  f->data[0] = cs;
  put_u16(f->data + 1, index);
  f->data[3] = sub;
}
inline std::uint32_t sized(std::uint32_t v, std::uint8_t size) {
  return size >= 4 ? v : v & ((1u << (8 * size)) - 1u);
}
// Expedited with size indicated: 0x23 | (4 - n) << 2; `base` 0x20 download, 0x40 upload reply.
constexpr std::uint8_t expedited_cs(std::uint8_t base, std::uint8_t size) {
  return std::uint8_t(base | 0x03 | ((4 - size) << 2));
}
}  // namespace detail

/// Client request: write `size` (1..4) bytes of `value` into index:sub (cs 0x2F/0x2B/0x27/0x23).
inline bool encode_sdo_download(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub,
                                std::uint32_t value, std::uint8_t size, CanFrame* f) {
  if (!valid_node(node_id) || size < 1 || size > 4) return false;
  detail::sdo_start(f, kCobSdoRx, node_id, detail::expedited_cs(0x20, size), index, sub);
  detail::put_u32(f->data + 4, detail::sized(value, size));
  return true;
}
/// Client request: read index:sub (cs 0x40).
inline bool encode_sdo_upload_request(std::uint8_t node_id, std::uint16_t index,
                                      std::uint8_t sub, CanFrame* f) {
  if (!valid_node(node_id)) return false;
  detail::sdo_start(f, kCobSdoRx, node_id, 0x40, index, sub);
  return true;
}
/// Server replies (the simulated drive): ack 0x60, upload reply, abort 0x80.
inline bool encode_sdo_download_ack(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub,
                                    CanFrame* f) {
  if (!valid_node(node_id)) return false;
  detail::sdo_start(f, kCobSdoTx, node_id, 0x60, index, sub);
  return true;
}
inline bool encode_sdo_upload_reply(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub,
                                    std::uint32_t value, std::uint8_t size, CanFrame* f) {
  if (!valid_node(node_id) || size < 1 || size > 4) return false;
  detail::sdo_start(f, kCobSdoTx, node_id, detail::expedited_cs(0x40, size), index, sub);
  detail::put_u32(f->data + 4, detail::sized(value, size));
  return true;
}
/// An abort in either direction (`to_server`: client → server COB-ID 0x600+N).
inline bool encode_sdo_abort(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t code, bool to_server, CanFrame* f) {
  if (!valid_node(node_id)) return false;
  detail::sdo_start(f, to_server ? kCobSdoRx : kCobSdoTx, node_id, 0x80, index, sub);
  detail::put_u32(f->data + 4, code);
  return true;
}

namespace detail {
// Expedited size from a cs with e=1: s=1 → 4 - n; s=0 → unspecified (4).
inline std::uint8_t expedited_size(std::uint8_t cs) {
  return (cs & 0x01) ? std::uint8_t(4 - ((cs >> 2) & 0x03)) : std::uint8_t(4);
}
inline void sdo_fields(const CanFrame& f, std::uint8_t node, Sdo* s) {
  s->node_id = node;
  s->index = get_u16(f.data + 1);
  s->sub = f.data[3];
  s->value = get_u32(f.data + 4);
}
}  // namespace detail

/// Server → client (0x580+N): download ack, expedited upload reply or abort. Segmented
/// transfers are a bad_value (this master only uses expedited ones).
inline Decode decode_sdo_response(const CanFrame& f, Sdo* s) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobSdoTx, 8, &n);
  if (d != Decode::ok) return d;
  const std::uint8_t cs = f.data[0];
  Sdo r;
  detail::sdo_fields(f, n, &r);
  if (cs == 0x60) {
    r.kind = SdoKind::download_ack;
    r.value = 0;
  } else if (cs == 0x80) {
    r.kind = SdoKind::abort;
  } else if ((cs & 0xF2) == 0x42) {  // upload reply, expedited
    r.kind = SdoKind::upload_reply;
    r.size = detail::expedited_size(cs);
    r.value = detail::sized(r.value, r.size);
  } else {
    return Decode::bad_value;
  }
  *s = r;
  return Decode::ok;
}
/// Client → server (0x600+N), the drive side: expedited download, upload request or abort.
inline Decode decode_sdo_request(const CanFrame& f, Sdo* s) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobSdoRx, 8, &n);
  if (d != Decode::ok) return d;
  const std::uint8_t cs = f.data[0];
  Sdo r;
  detail::sdo_fields(f, n, &r);
  if ((cs & 0xF2) == 0x22) {  // download, expedited
    r.kind = SdoKind::download;
    r.size = detail::expedited_size(cs);
    r.value = detail::sized(r.value, r.size);
  } else if (cs == 0x40) {
    r.kind = SdoKind::upload;
    r.value = 0;
  } else if (cs == 0x80) {
    r.kind = SdoKind::abort;
  } else {
    return Decode::bad_value;  // segmented/block transfers: the server answers with an abort
  }
  *s = r;
  return Decode::ok;
}

// ---- PDOs of the note's layout ---------------------------------------------------------------
struct Rpdo1 {
  std::uint8_t node_id = 0;
  std::uint16_t controlword = 0;
  std::int8_t mode = 0;
};
struct Rpdo2 {
  std::uint8_t node_id = 0;
  std::int32_t target_position = 0;
  std::int32_t target_velocity = 0;
};
struct Tpdo1 {
  std::uint8_t node_id = 0;
  std::uint16_t statusword = 0;
  std::int8_t mode_display = 0;
};
struct Tpdo2 {
  std::uint8_t node_id = 0;
  std::int32_t position_actual = 0;
  std::int32_t velocity_actual = 0;
};

namespace detail {
inline bool word_mode(std::uint32_t base, std::uint8_t node, std::uint16_t w, std::int8_t m,
                      CanFrame* f) {
  if (!valid_node(node)) return false;
  start(f, base + node, 3);
  put_u16(f->data, w);
  f->data[2] = std::uint8_t(m);
  return true;
}
inline bool two_i32(std::uint32_t base, std::uint8_t node, std::int32_t a, std::int32_t b,
                    CanFrame* f) {
  if (!valid_node(node)) return false;
  start(f, base + node, 8);
  put_u32(f->data, std::uint32_t(a));
  put_u32(f->data + 4, std::uint32_t(b));
  return true;
}
}  // namespace detail

inline bool encode_rpdo1(std::uint8_t node_id, std::uint16_t controlword, std::int8_t mode, CanFrame* f) {
  return detail::word_mode(kCobRpdo1, node_id, controlword, mode, f);
}
inline bool encode_rpdo2(std::uint8_t node_id, std::int32_t target_position,
                         std::int32_t target_velocity, CanFrame* f) {
  return detail::two_i32(kCobRpdo2, node_id, target_position, target_velocity, f);
}
inline bool encode_tpdo1(std::uint8_t node_id, std::uint16_t statusword, std::int8_t mode_display,
                         CanFrame* f) {
  return detail::word_mode(kCobTpdo1, node_id, statusword, mode_display, f);
}
inline bool encode_tpdo2(std::uint8_t node_id, std::int32_t position_actual,
                         std::int32_t velocity_actual, CanFrame* f) {
  return detail::two_i32(kCobTpdo2, node_id, position_actual, velocity_actual, f);
}

inline Decode decode_rpdo1(const CanFrame& f, Rpdo1* p) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobRpdo1, 3, &n);
  if (d != Decode::ok) return d;
  p->node_id = n;
  p->controlword = detail::get_u16(f.data);
  p->mode = detail::get_i8(f.data[2]);
  return Decode::ok;
}
inline Decode decode_rpdo2(const CanFrame& f, Rpdo2* p) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobRpdo2, 8, &n);
  if (d != Decode::ok) return d;
  p->node_id = n;
  p->target_position = detail::get_i32(f.data);
  p->target_velocity = detail::get_i32(f.data + 4);
  return Decode::ok;
}
inline Decode decode_tpdo1(const CanFrame& f, Tpdo1* p) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobTpdo1, 3, &n);
  if (d != Decode::ok) return d;
  p->node_id = n;
  p->statusword = detail::get_u16(f.data);
  p->mode_display = detail::get_i8(f.data[2]);
  return Decode::ok;
}
inline Decode decode_tpdo2(const CanFrame& f, Tpdo2* p) {
  std::uint8_t n = 0;
  const Decode d = detail::check(f, kCobTpdo2, 8, &n);
  if (d != Decode::ok) return d;
  p->node_id = n;
  p->position_actual = detail::get_i32(f.data);
  p->velocity_actual = detail::get_i32(f.data + 4);
  return Decode::ok;
}

/// The NMT state of a heartbeat, as words ("pre-operational").
inline const char* nmt_state_name(std::uint8_t state) {
  switch (state) {
    case kNmtBootUp: return "boot-up";
    case kNmtStopped: return "stopped";
    case kNmtOperational: return "operational";
    case kNmtPreOp: return "pre-operational";
    default: return "?";
  }
}

/// The CiA 301 meaning of an SDO abort code ("?" for a code not listed here).
inline const char* sdo_abort_name(std::uint32_t code) {
  switch (code) {
    case kSdoAbortTimeout: return "SDO protocol timed out";
    case kSdoAbortBadCommand: return "command specifier not valid";
    case kSdoAbortUnsupported: return "unsupported access to an object";
    case kSdoAbortReadOnly: return "attempt to write a read only object";
    case kSdoAbortNoObject: return "object does not exist in the object dictionary";
    case kSdoAbortPdoLength: return "number and length of mapped objects exceed PDO length";
    case kSdoAbortLength: return "data type does not match, length of service parameter does not match";
    case kSdoAbortNoSub: return "sub-index does not exist";
    case kSdoAbortValueRange: return "invalid value for parameter";
    case kSdoAbortGeneral: return "general error";
    default: return "?";
  }
}

}  // namespace roam::port::canopen

#endif  // ROAM_PORT_CANOPEN_CODEC_HPP_INCLUDED
