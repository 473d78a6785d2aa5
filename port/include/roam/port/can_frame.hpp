// roam/port/can_frame.hpp — one CAN frame as the port passes it around: classic CAN today,
// CAN FD ready (64 data bytes, the FD flags), no OS headers.
//
//   roam::port::CanFrame f;            // id 0, len 0, standard 11-bit, data frame
//   f.id = 0x06D; f.len = 8;           // ODrive node 3, Set_Input_Vel
//   if (roam::port::is_valid(f)) send(f);
//
// Contracts:
//  - `id` holds the bare identifier (11 bits, or 29 with kFlagExtended); no flag bits in it
//    (unlike Linux's can_id).
//  - `len` is the payload length in bytes (not the FD DLC code): 0..8 classic, FD one of
//    0..8, 12, 16, 20, 24, 32, 48, 64. Bytes past `len` are unspecified.
//  - `timestamp_us` is the reception time on the port's monotonic clock (0 = not stamped,
//    the receiver uses its own "now"); transports that have kernel timestamps fill it.
#ifndef ROAM_PORT_CAN_FRAME_HPP_INCLUDED
#define ROAM_PORT_CAN_FRAME_HPP_INCLUDED

#include <cstdint>

namespace roam::port {

inline constexpr std::uint32_t kCanStandardIdMask = 0x7FFu;
inline constexpr std::uint32_t kCanExtendedIdMask = 0x1FFFFFFFu;
inline constexpr std::uint8_t kCanClassicMaxLen = 8;
inline constexpr std::uint8_t kCanFdMaxLen = 64;

enum CanFrameFlags : std::uint8_t {
  kFlagExtended = 1u << 0,  ///< 29-bit identifier
  kFlagRemote = 1u << 1,    ///< remote transmission request (classic only)
  kFlagFd = 1u << 2,        ///< CAN FD frame
  kFlagBitRateSwitch = 1u << 3,  ///< FD: data phase at the higher bit rate
};

struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t len = 0;
  std::uint8_t flags = 0;
  std::uint8_t data[kCanFdMaxLen] = {};
  std::int64_t timestamp_us = 0;
};

/// A length an FD frame can carry (0..8, 12, 16, 20, 24, 32, 48, 64).
constexpr bool is_fd_length(std::uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

/// The frame is well formed: id within its width, length allowed for its kind, no RTR on FD.
constexpr bool is_valid(const CanFrame& f) {
  const std::uint32_t mask = (f.flags & kFlagExtended) ? kCanExtendedIdMask : kCanStandardIdMask;
  if ((f.id & ~mask) != 0) return false;
  if (f.flags & kFlagFd) return is_fd_length(f.len) && !(f.flags & kFlagRemote);
  if (f.flags & kFlagBitRateSwitch) return false;
  return f.len <= kCanClassicMaxLen;
}

/// Classic, standard-ID data frame (what ODrive CAN Simple and CANopen use): no flag at all,
/// so also no bit-rate switch (an FD-only flag: is_valid() refuses it on a classic frame).
constexpr bool is_classic_standard_data(const CanFrame& f) {
  return f.flags == 0 && f.len <= kCanClassicMaxLen && f.id <= kCanStandardIdMask;
}

}  // namespace roam::port

#endif  // ROAM_PORT_CAN_FRAME_HPP_INCLUDED
