#include "hardware/timing_histogram.h"

#include <gtest/gtest.h>

#include "hardware/spsc_ring.h"
#include "hardware/trace_writer.h"
#include "tests/support/alloc_counter.h"

#include <fstream>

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

TEST(SpscRing, FifoAndFull) {
  SpscRing<int> r(3);  // rounded up to 4
  EXPECT_EQ(r.capacity(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.TryPush(i));
  EXPECT_FALSE(r.TryPush(9));
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.TryPop(&v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(r.TryPop(&v));
}

TEST(TraceWriter, StreamsRowsAndFlushes) {
  const std::string path = ::testing::TempDir() + "/trace_writer_test.csv";
  TraceWriter w(path, {"a", "b"}, 16);
  double row[2];
  int pushed = 0;
  {
    test::AllocationCounter c;
    for (int i = 0; i < 10; ++i) {
      row[0] = i;
      row[1] = 0.5 * i;
      pushed += w.Push(row) ? 1 : 0;
    }
    EXPECT_EQ(c.count(), 0);
  }
  w.Flush();
  EXPECT_EQ(w.rows_written(), pushed);
  w.Stop();
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "a,b");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, pushed);
  EXPECT_EQ(pushed, 10);
}

}  // namespace
}  // namespace palpate
