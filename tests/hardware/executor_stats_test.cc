// ExecutorStats::ToJson (hardware/executor_stats.h): the executor{...} block of summary.json, every field under
// its name with its value, timing summaries in microseconds, the stop reason spelled as text.
#include "hardware/executor_stats.h"

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(ExecutorStatsTest, ToJsonHoldsEveryFieldByName) {
  ExecutorStats s;
  s.period_s = 0.002;
  s.ticks = 5000;
  s.hold_ticks = 250;
  s.ticks_executed = 5251;
  s.overruns = 3;
  s.missed_deadlines = 2;
  s.skipped_ticks = 1;
  s.discrete_updates = 15000;
  s.publishes = 40;
  s.log_rows_written = 5240;
  s.log_rows_dropped = 11;
  s.jitter = {5000, 0.5, 4.25, 3.0, 40.0, 120.0};
  s.tick_compute.count = 5251;
  s.tick_compute.max_us = 900.0;
  s.stop_reason = StopReason::kStaleSensor;
  s.stop_detail = "no BioTac frame for 0.2 s";
  s.run_wall_s = 10.5;
  s.sched_fifo = true;
  s.notes = {"mlockall refused"};
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j.at("period_s"), 0.002);
  EXPECT_EQ(j.at("ticks"), 5000);
  EXPECT_EQ(j.at("hold_ticks"), 250);
  EXPECT_EQ(j.at("ticks_executed"), 5251);
  EXPECT_EQ(j.at("overruns"), 3);
  EXPECT_EQ(j.at("missed_deadlines"), 2);
  EXPECT_EQ(j.at("skipped_ticks"), 1);
  EXPECT_EQ(j.at("discrete_updates"), 15000);
  EXPECT_EQ(j.at("publishes"), 40);
  EXPECT_EQ(j.at("log_rows_written"), 5240);
  EXPECT_EQ(j.at("log_rows_dropped"), 11);
  EXPECT_EQ(
      j.at("jitter_us"),
      (nlohmann::json{{"count", 5000}, {"min", 0.5}, {"mean", 4.25}, {"p50", 3.0}, {"p99", 40.0}, {"max", 120.0}}));
  EXPECT_EQ(j.at("tick_compute_us").at("count"), 5251);
  EXPECT_EQ(j.at("tick_compute_us").at("max"), 900.0);
  EXPECT_EQ(j.at("controller_compute_us").at("count"), 0);
  EXPECT_EQ(j.at("stop_reason"), "stale_sensor");
  EXPECT_EQ(j.at("stop_detail"), "no BioTac frame for 0.2 s");
  EXPECT_EQ(j.at("run_wall_s"), 10.5);
  EXPECT_EQ(j.at("sched_fifo"), true);
  EXPECT_EQ(j.at("memory_locked"), false);
  EXPECT_EQ(j.at("notes"), (nlohmann::json{"mlockall refused"}));
  EXPECT_EQ(j.size(), 20u);  // nothing else
}

}  // namespace
}  // namespace palpate
