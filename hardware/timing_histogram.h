#pragma once
// TimingHistogram: durations (in microseconds) counted into preallocated bins, so the real-time loop can record its
// period jitter and tick compute time every tick without allocating, and the statistics (min, mean, p50, p99,
// max) come out at the end. Bins are 0.1 us wide up to 1 ms and 10 us wide up to 100 ms; longer durations go
// into one overflow bin (their max is still exact). A percentile is the upper edge of the bin that reaches it,
// so it is exact to the bin width.

#include <cstdint>
#include <vector>

namespace palpate {

/// min, mean, p50, p99, max of a set of durations (us). All zero when nothing was recorded.
struct TimingSummary {
  std::int64_t count = 0;
  double min_us = 0.0, mean_us = 0.0, p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
};

class TimingHistogram {
 public:
  TimingHistogram();
  /// Allocation-free; negative values count as 0.
  void Record(double us) noexcept;
  void Clear() noexcept;
  std::int64_t count() const { return count_; }
  /// The q-quantile (0 < q <= 1), in us.
  double Percentile(double q) const;
  TimingSummary Summary() const;

 private:
  static constexpr int kFineBins = 10000;   // 0.1 us each, [0, 1 ms)
  static constexpr int kCoarseBins = 9900;  // 10 us each, [1 ms, 100 ms)
  std::vector<std::uint32_t> bins_;         // fine, coarse, overflow
  std::int64_t count_ = 0;
  double sum_ = 0.0, min_ = 0.0, max_ = 0.0;
};

}  // namespace palpate
