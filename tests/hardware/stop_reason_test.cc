// StopReason and StopLatch (hardware/stop_reason.h): every reason's summary.json spelling, which reasons are
// faults, and the latch that keeps the first reason and its detail (truncated to its buffer), from any thread.
#include "hardware/stop_reason.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

TEST(StopReasonTest, NamesAreTheSummarySpellingAndFaultsAreTheAbnormalEnds) {
  const std::vector<std::pair<StopReason, std::string>> names = {{StopReason::kNone, "none"},
                                                                 {StopReason::kDurationElapsed, "duration_elapsed"},
                                                                 {StopReason::kRequested, "requested"},
                                                                 {StopReason::kSignal, "signal"},
                                                                 {StopReason::kTorqueLimit, "torque_limit"},
                                                                 {StopReason::kForceLimit, "force_limit"},
                                                                 {StopReason::kStaleSensor, "stale_sensor"},
                                                                 {StopReason::kDeviceFault, "device_fault"},
                                                                 {StopReason::kWatchdog, "watchdog"},
                                                                 {StopReason::kOverrun, "overrun"},
                                                                 {StopReason::kTickException, "tick_exception"}};
  std::set<std::string> distinct;
  for (const auto& [reason, name] : names) {
    EXPECT_EQ(StopReasonName(reason), name);
    distinct.insert(StopReasonName(reason));
    const bool normal = reason == StopReason::kNone || reason == StopReason::kDurationElapsed ||
                        reason == StopReason::kRequested || reason == StopReason::kSignal;
    EXPECT_EQ(IsFault(reason), !normal) << name;
  }
  EXPECT_EQ(distinct.size(), names.size());
  EXPECT_STREQ(StopReasonName(static_cast<StopReason>(99)), "unknown");
}

TEST(StopLatchTest, TheFirstReasonWinsUntilReset) {
  StopLatch latch;
  EXPECT_FALSE(latch.triggered());
  EXPECT_EQ(latch.reason(), StopReason::kNone);
  EXPECT_STREQ(latch.detail_c_str(), "");
  {
    test::AllocationCounter c;
    EXPECT_TRUE(latch.Trigger(StopReason::kForceLimit, "force 31.2 N > 30 N"));
    EXPECT_FALSE(latch.Trigger(StopReason::kWatchdog, "stalled during the safe stop"));
    EXPECT_EQ(c.count(), 0);
  }
  EXPECT_TRUE(latch.triggered());
  EXPECT_EQ(latch.reason(), StopReason::kForceLimit);
  EXPECT_EQ(latch.detail(), "force 31.2 N > 30 N");
  latch.Reset();
  EXPECT_FALSE(latch.triggered());
  EXPECT_EQ(latch.detail(), "");
  EXPECT_TRUE(latch.Trigger(StopReason::kSignal, nullptr));
  EXPECT_EQ(latch.reason(), StopReason::kSignal);
  EXPECT_EQ(latch.detail(), "");
}

TEST(StopLatchTest, ALongDetailIsTruncatedToTheBuffer) {
  StopLatch latch;
  const std::string long_text(1000, 'x');
  latch.Trigger(StopReason::kDeviceFault, long_text.c_str());
  EXPECT_EQ(latch.detail(), std::string(StopLatch::kDetailSize - 1, 'x'));
}

TEST(StopLatchTest, OfManyThreadsExactlyOneRecords) {
  for (int round = 0; round < 20; ++round) {
    StopLatch latch;
    std::vector<int> won(8, 0);
    std::vector<std::thread> threads;
    for (int k = 0; k < 8; ++k)
      threads.emplace_back([&, k] {
        won[k] = latch.Trigger(k % 2 ? StopReason::kWatchdog : StopReason::kTorqueLimit, k % 2 ? "odd" : "even");
      });
    for (auto& t : threads) t.join();
    int winners = 0, winner = -1;
    for (int k = 0; k < 8; ++k)
      if (won[k]) ++winners, winner = k;
    ASSERT_EQ(winners, 1);
    EXPECT_EQ(latch.reason(), winner % 2 ? StopReason::kWatchdog : StopReason::kTorqueLimit);
    EXPECT_EQ(latch.detail(), winner % 2 ? "odd" : "even");  // the winner's detail, never another's
  }
}

}  // namespace
}  // namespace palpate
