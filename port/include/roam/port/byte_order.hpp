// roam/port/byte_order.hpp — little-endian field access for CAN payloads, independent of the
// host's byte order: the one copy the codecs (ODrive CAN Simple, CANopen) share. Header-only,
// no heap, no OS headers.
//
//   std::uint8_t d[8];
//   roam::port::bytes::put_u32(d, 0x01020304u);   // d = 04 03 02 01
//   const float v = roam::port::bytes::get_f32(d + 4);
#ifndef ROAM_PORT_BYTE_ORDER_HPP_INCLUDED
#define ROAM_PORT_BYTE_ORDER_HPP_INCLUDED

#include <cstdint>
#include <cstring>

namespace roam::port::bytes {

inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = std::uint8_t(v);
  p[1] = std::uint8_t(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = std::uint8_t(v);
  p[1] = std::uint8_t(v >> 8);
  p[2] = std::uint8_t(v >> 16);
  p[3] = std::uint8_t(v >> 24);
}
inline std::uint16_t get_u16(const std::uint8_t* p) { return std::uint16_t(p[0] | (p[1] << 8)); }
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
         (std::uint32_t(p[3]) << 24);
}
/// Two's complement, without the implementation-defined conversion before C++20.
inline std::int32_t get_i32(const std::uint8_t* p) {
  const std::uint32_t u = get_u32(p);
  return u <= 0x7FFFFFFFu ? std::int32_t(u) : -std::int32_t(~u) - 1;
}
inline std::int8_t get_i8(std::uint8_t b) { return b <= 0x7F ? std::int8_t(b) : std::int8_t(int(b) - 256); }
/// IEEE 754 single, bit for bit (NaN payloads included).
inline void put_f32(std::uint8_t* p, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_u32(p, bits);
}
inline float get_f32(const std::uint8_t* p) {
  const std::uint32_t bits = get_u32(p);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace roam::port::bytes

#endif  // ROAM_PORT_BYTE_ORDER_HPP_INCLUDED
