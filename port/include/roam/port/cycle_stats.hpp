// roam/port/cycle_stats.hpp — statistics of a duration measured every cycle (wake-up latency,
// compute time, period): count, mean, max and percentiles from a fixed histogram. No heap.
//
//   roam::port::CycleStats lat;
//   lat.add(now_us - deadline_us);
//   lat.mean_us(); lat.percentile_us(0.99); lat.max_us();
//
// Bins: 1 µs up to 1024 µs, then 16 µs up to 17.4 ms, then one overflow bin (a percentile
// that lands there reports max_us()). Negative samples count as 0.
#ifndef ROAM_PORT_CYCLE_STATS_HPP_INCLUDED
#define ROAM_PORT_CYCLE_STATS_HPP_INCLUDED

#include <cstdint>

namespace roam::port {

class CycleStats {
 public:
  static constexpr int kFineBins = 1024;
  static constexpr int kCoarseBins = 1024;
  static constexpr std::int64_t kCoarseWidthUs = 16;

  void add(std::int64_t us) {
    if (us < 0) us = 0;
    ++count_;
    sum_us_ += double(us);
    if (us > max_us_) max_us_ = us;
    bins_[bin_of(us)] += 1;
  }
  std::uint64_t count() const { return count_; }
  double mean_us() const { return count_ ? sum_us_ / double(count_) : 0.0; }
  std::int64_t max_us() const { return max_us_; }
  /// The upper edge of the bin holding the q-quantile (q in [0, 1]).
  std::int64_t percentile_us(double q) const {
    if (count_ == 0) return 0;
    if (!(q >= 0.0)) q = 0.0;
    if (q > 1.0) q = 1.0;
    const double rank = q * double(count_);
    std::uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (double(seen) >= rank && seen > 0) {
        const std::int64_t edge = upper_edge(b);
        return edge < max_us_ ? edge : max_us_;
      }
    }
    return max_us_;
  }

 private:
  static constexpr int kBins = kFineBins + kCoarseBins + 1;
  static int bin_of(std::int64_t us) {
    if (us < kFineBins) return int(us);
    const std::int64_t c = (us - kFineBins) / kCoarseWidthUs;
    return c < kCoarseBins ? kFineBins + int(c) : kBins - 1;
  }
  std::int64_t upper_edge(int b) const {
    if (b < kFineBins) return b;
    if (b < kBins - 1) return kFineBins + std::int64_t(b - kFineBins + 1) * kCoarseWidthUs - 1;
    return max_us_;
  }

  std::uint64_t count_ = 0;
  double sum_us_ = 0.0;
  std::int64_t max_us_ = 0;
  std::uint32_t bins_[kBins] = {};
};

}  // namespace roam::port

#endif  // ROAM_PORT_CYCLE_STATS_HPP_INCLUDED
