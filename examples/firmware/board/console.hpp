// A line of console output assembled in a fixed buffer and written with one semihosting call.
// Numbers go out two ways: raw bits in hex (exact: the host test compares them with its own
// evaluation of the same tables) and fixed decimals for people reading the log.
#ifndef ROAM_FIRMWARE_CONSOLE_HPP
#define ROAM_FIRMWARE_CONSOLE_HPP

#include <cstdint>

#include "divide.hpp"
#include "semihosting.hpp"

namespace board {

class Line {
 public:
  Line& text(const char* s) {
    while (*s && size_ < kCapacity) buffer_[size_++] = *s++;
    return *this;
  }
  Line& hex(std::uint32_t v) {
    char digits[11] = "0x00000000";
    for (int i = 0; i < 8; ++i) digits[9 - i] = "0123456789abcdef"[(v >> (4 * i)) & 0xFu];
    return text(digits);
  }
  Line& integer(std::int64_t v) {
    char digits[21];
    int n = 0;
    std::uint64_t u = v < 0 ? std::uint64_t(0) - std::uint64_t(v) : std::uint64_t(v);
    do {
      const Quotient q = divide(u, 10);
      digits[n++] = char('0' + q.remainder);
      u = q.quotient;
    } while (u != 0 && n < 20);
    if (v < 0) text("-");
    while (n > 0 && size_ < kCapacity) buffer_[size_++] = digits[--n];
    return *this;
  }
  /// `millis` thousandths as a decimal with three places: 12345 → "12.345".
  Line& thousandths(std::int64_t millis) {
    if (millis < 0) text("-");
    const Quotient q = divide(millis < 0 ? std::uint64_t(0) - std::uint64_t(millis) : std::uint64_t(millis), 1000);
    integer(std::int64_t(q.quotient)).text(q.remainder < 10 ? ".00" : q.remainder < 100 ? ".0" : ".");
    return integer(q.remainder);
  }
  void write() {
    buffer_[size_ < kCapacity ? size_ : kCapacity] = '\0';
    semihosting::write(buffer_);
    size_ = 0;
  }

 private:
  static constexpr int kCapacity = 200;
  char buffer_[kCapacity + 2] = {};
  int size_ = 0;
};

}  // namespace board

#endif
