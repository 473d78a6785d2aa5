// Built with -fno-exceptions -fno-rtti -DEIGEN_NO_MALLOC -DEIGEN_NO_IO, as on a microcontroller:
// the core must compile there and give the same answers, bit for bit, as a normal hosted build
// of the same code (freestanding_values.hpp; the hosted values are freestanding_expected.hpp,
// written at build time by roam-freestanding-expected). Exit status 0 when every value matches.
#include "freestanding_expected.hpp"
#include "freestanding_values.hpp"

#include <cinttypes>
#include <cstdio>

int main() {
  constexpr int n = roam_freestanding::kExpectedCount;
  static std::uint64_t bits[n];
  const int count = roam_freestanding::record_all(bits, n);
  if (count != n) {
    std::printf("freestanding core: %d values, the hosted build has %d: FAILED\n", count, n);
    return 1;
  }
  int differ = 0;
  for (int i = 0; i < n; ++i) {
    if (bits[i] == roam_freestanding::kExpected[i]) continue;
    if (differ < 10) {
      std::printf("value %d: freestanding 0x%016" PRIx64 ", hosted 0x%016" PRIx64 "\n", i, bits[i],
                  roam_freestanding::kExpected[i]);
    }
    ++differ;
  }
  std::printf("freestanding core: %d values, %d differ from the hosted build: %s\n", n, differ,
              differ == 0 ? "ok" : "FAILED");
  return differ == 0 ? 0 : 1;
}
