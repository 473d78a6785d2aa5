// The scalar's raw bits (what the host check compares) and readable thousandths, for float and
// Q16.16; shared by the firmware's translation units.
#ifndef ROAM_FIRMWARE_SCALAR_TEXT_HPP
#define ROAM_FIRMWARE_SCALAR_TEXT_HPP

#include <cstdint>
#include <cstring>
#include <type_traits>

#include <roam/fixed_point.hpp>

namespace firmware {

template <typename T>  // a template, so that if constexpr discards the other scalar's branch
std::uint32_t bits(T v) {
  if constexpr (std::is_same<T, roam::q16_16>::value) {
    return static_cast<std::uint32_t>(v.raw());
  } else {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  }
}
template <typename T>
std::int64_t thousandths(T v) {
  if constexpr (std::is_same<T, roam::q16_16>::value) {
    return (std::int64_t(v.raw()) * 1000) / 65536;
  } else {
    return static_cast<std::int32_t>(v * 1000.f);  // int32: a float → int64 cast would pull in soft double
  }
}

}  // namespace firmware

#endif
