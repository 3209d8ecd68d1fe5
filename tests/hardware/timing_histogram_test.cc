#include "hardware/timing_histogram.h"

#include <gtest/gtest.h>

#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

TEST(TimingHistogram, SummaryOfKnownValues) {
  TimingHistogram h;
  {
    test::AllocationCounter c;
    for (int i = 1; i <= 1000; ++i) h.Record(i * 0.5);  // 0.5 .. 500 us
    h.Record(2500.0);
    h.Record(250000.0);  // overflow bin
    EXPECT_EQ(c.count(), 0);
  }
  const TimingSummary s = h.Summary();
  EXPECT_EQ(s.count, 1002);
  EXPECT_DOUBLE_EQ(s.min_us, 0.5);
  EXPECT_DOUBLE_EQ(s.max_us, 250000.0);
  EXPECT_NEAR(s.p50_us, 250.55, 0.051);  // 501st of 1002 values, to the 0.1 us bin
  EXPECT_NEAR(s.p99_us, 496.0, 0.2);
  EXPECT_NEAR(s.mean_us, (250.25 * 1000 + 2500 + 250000) / 1002.0, 1e-9);
}

}  // namespace
}  // namespace palpate
