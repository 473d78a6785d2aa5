// can_support.hpp — what the CAN fuzz targets (odrive_frames, canopen_frames, sdo_client)
// share on top of fuzz_support.hpp: a CanFrame from fuzz bytes (any id, flags, length —
// including lengths past 8 and past 64 — data and kernel timestamp), fake time that jumps
// forwards (up to INT64_MAX) or is handed out backwards, the capture of what an adapter sends
// (a LoopbackBus endpoint), transmit faults (TxFaults), and checks that counters only grow.
#ifndef ROAM_FUZZ_CAN_SUPPORT_HPP_INCLUDED
#define ROAM_FUZZ_CAN_SUPPORT_HPP_INCLUDED

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "roam/port/can_frame.hpp"
#include "roam/port/clock.hpp"
#include "roam/port/loopback_transport.hpp"

namespace roam_fuzz {

using roam::port::CanFrame;

/// A frame timestamp by a 2-bit tag: none, now minus a little, raw (future, negative, huge).
inline std::int64_t stamp(ByteReader& in, unsigned tag, std::int64_t now_us) {
  switch (tag & 3u) {
    case 1: {
      const std::int64_t back = in.raw<std::uint16_t>();
      return now_us > back ? now_us - back : 0;
    }
    case 2:
      return in.raw<std::int64_t>();
    default:
      return 0;
  }
}

/// Any frame: the id from 16 or 32 raw bits (standard ids mostly, but also out-of-range ones),
/// every flag byte, a length 0..8 or any byte (FD lengths and invalid > 64 included), the
/// data bytes, and a timestamp (0, near `now`, or raw).
inline CanFrame any_frame(ByteReader& in, std::int64_t now_us) {
  CanFrame f;
  const std::uint8_t shape = in.byte();
  if (!(shape & 1u)) {
    f.id = in.raw<std::uint16_t>() & 0x7FFu;
  } else {
    f.id = (shape & 0x80u) ? in.raw<std::uint32_t>() : in.raw<std::uint16_t>();
  }
  f.flags = (shape & 2u) ? in.byte() : 0;
  f.len = (shape & 4u) ? in.byte() : std::uint8_t(in.byte() % 9u);
  const int n = f.len < roam::port::kCanFdMaxLen ? f.len : roam::port::kCanFdMaxLen;
  for (int i = 0; i < n; ++i) f.data[i] = in.byte();
  f.timestamp_us = stamp(in, shape >> 3, now_us);
  return f;
}

/// A well-formed classic data frame (the structured ops of the targets build on it).
inline CanFrame data_frame(std::uint32_t id, std::uint8_t len) {
  CanFrame f;
  f.id = id;
  f.len = len;
  return f;
}

inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = std::uint8_t(v);
  p[1] = std::uint8_t(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
inline std::uint16_t get_u16(const std::uint8_t* p) { return std::uint16_t(p[0] | (p[1] << 8)); }
inline std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

/// The time the targets hand to the code under test. The clock (a ManualClock: monotonic)
/// moves by small steps, big steps or jumps up to INT64_MAX; `now()` is the clock, or, after
/// a "backwards" op, a time before it (the caller breaking the monotonic contract).
class FuzzTime {
 public:
  explicit FuzzTime(std::int64_t start_us) : clock_(start_us), now_(start_us), latest_(start_us) {}

  std::int64_t now() const { return now_; }
  /// now() is not before any time handed out so far.
  bool monotonic() const { return now_ >= latest_; }

  void op(ByteReader& in) {
    const std::uint8_t tag = in.byte();
    std::int64_t t = clock_.now_us();
    switch (tag % 8u) {
      case 0:
      case 1:
        advance(std::int64_t(in.byte()) * 1000);  // up to 255 ms: the cycle range
        break;
      case 2:
        advance(std::int64_t(in.raw<std::uint16_t>()) * 100);  // up to 6.5 s
        break;
      case 3:
        advance(std::int64_t(in.raw<std::uint32_t>()));  // up to 71 min
        break;
      case 4:  // a jump anywhere ahead, INT64_MAX included
        clock_.set_us(in.raw<std::int64_t>() & std::numeric_limits<std::int64_t>::max());
        break;
      case 5:
        clock_.set_us(std::numeric_limits<std::int64_t>::max() - in.raw<std::uint16_t>());
        break;
      case 6: {  // hand out a time before the clock (the clock itself stays)
        const std::int64_t back = std::int64_t(in.raw<std::uint32_t>());
        now_ = t > back ? t - back : 0;
        note();
        return;
      }
      default:
        break;  // back to the clock's time
    }
    now_ = clock_.now_us();
    note();
  }

 private:
  void advance(std::int64_t dt) {
    const std::int64_t t = clock_.now_us();
    const std::int64_t room = std::numeric_limits<std::int64_t>::max() - t;
    clock_.advance_us(dt < room ? dt : room);  // ManualClock itself would overflow
  }
  void note() {
    if (now_ > latest_) latest_ = now_;
  }

  roam::port::ManualClock clock_;
  std::int64_t now_;
  std::int64_t latest_;
};

/// Drains a LoopbackBus endpoint that only listens: every frame the others sent since.
template <typename Endpoint>
std::vector<CanFrame> capture(Endpoint& e) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (e.receive(&f, 0) == roam::port::RxStatus::frame) out.push_back(f);
  ROAM_FUZZ_CHECK(e.counters().rx_overflow_drops == 0, "capture queue overflowed (harness)");
  return out;
}

inline std::string hex(const CanFrame& f) {
  char buf[200];
  int n = std::snprintf(buf, sizeof buf, "%03X%s#", unsigned(f.id), (f.flags & 1u) ? "x" : "");
  const int len = f.len < 64 ? f.len : 64;
  for (int i = 0; i < len && n < int(sizeof buf) - 3; ++i) n += std::snprintf(buf + n, sizeof buf - std::size_t(n), "%02X", f.data[i]);
  return buf;
}

/// Same id, length and first `len` data bytes (flags aside: the decoders accept a classic
/// frame with flag bits is_classic_standard_data() does not look at, BRS included).
inline bool same_frame(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len) return false;
  const int len = a.len < 64 ? a.len : 64;
  return std::memcmp(a.data, b.data, std::size_t(len)) == 0;
}

/// Transmit faults on a LoopbackBus's host endpoint (0), chosen by a fuzz byte: bit 0 toggles a
/// full queue, else bit 1 puts it bus-off, else it recovers. works(): frames go out.
struct TxFaults {
  bool tx_blocked = false;
  bool bus_off = false;
  template <typename Bus>
  void apply(std::uint8_t b, Bus& bus) {
    if (b & 1u) {
      tx_blocked = !tx_blocked;
      bus.endpoint(0).set_tx_blocked(tx_blocked);
    } else if (b & 2u) {
      bus_off = true;
      bus.set_bus_off(0);
    } else {
      bus_off = false;
      bus.recover(0);
    }
  }
  bool works() const { return !tx_blocked && !bus_off; }
};

#define ROAM_FUZZ_MONOTONE(before, after, field) \
  ROAM_FUZZ_CHECK((after).field >= (before).field, "counter " #field " went down")

}  // namespace roam_fuzz

#endif  // ROAM_FUZZ_CAN_SUPPORT_HPP_INCLUDED
