#include "hardware/timing_histogram.h"

#include <algorithm>
#include <stdexcept>

namespace palpate {

TimingHistogram::TimingHistogram() : bins_(kFineBins + kCoarseBins + 1, 0) {}

void TimingHistogram::Record(double us) noexcept {
  if (!(us > 0.0)) us = 0.0;  // also catches NaN
  int bin;
  if (us < 1000.0)
    bin = static_cast<int>(us * 10.0);
  else if (us < 100000.0)
    bin = kFineBins + static_cast<int>((us - 1000.0) * 0.1);
  else
    bin = kFineBins + kCoarseBins;
  bin = std::min(bin, kFineBins + kCoarseBins);
  ++bins_[static_cast<std::size_t>(bin)];
  if (count_ == 0 || us < min_) min_ = us;
  if (count_ == 0 || us > max_) max_ = us;
  sum_ += us;
  ++count_;
}

void TimingHistogram::Clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0u);
  count_ = 0;
  sum_ = min_ = max_ = 0.0;
}

double TimingHistogram::Percentile(double q) const {
  if (!(q > 0.0 && q <= 1.0)) throw std::invalid_argument("TimingHistogram::Percentile: q must lie in (0, 1]");
  if (count_ == 0) return 0.0;
  const auto target = static_cast<std::int64_t>(q * static_cast<double>(count_) + 0.999999);
  std::int64_t seen = 0;
  for (int b = 0; b < static_cast<int>(bins_.size()); ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= target) {
      double upper;
      if (b < kFineBins)
        upper = (b + 1) * 0.1;
      else if (b < kFineBins + kCoarseBins)
        upper = 1000.0 + (b - kFineBins + 1) * 10.0;
      else
        upper = max_;
      // The bin's upper edge, but never beyond what was actually seen.
      return std::clamp(upper, min_, max_);
    }
  }
  return max_;
}

TimingSummary TimingHistogram::Summary() const {
  TimingSummary s;
  s.count = count_;
  if (count_ == 0) return s;
  s.min_us = min_;
  s.max_us = max_;
  s.mean_us = sum_ / static_cast<double>(count_);
  s.p50_us = Percentile(0.5);
  s.p99_us = Percentile(0.99);
  return s;
}

}  // namespace palpate
