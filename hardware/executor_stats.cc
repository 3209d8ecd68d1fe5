#include "hardware/executor_stats.h"

namespace palpate {

nlohmann::json ToJson(const TimingSummary& s) {
  return nlohmann::json{{"count", s.count}, {"min", s.min_us}, {"mean", s.mean_us},
                        {"p50", s.p50_us},  {"p99", s.p99_us}, {"max", s.max_us}};
}

nlohmann::json ExecutorStats::ToJson() const {
  nlohmann::json j;
  j["period_s"] = period_s;
  j["ticks"] = ticks;
  j["hold_ticks"] = hold_ticks;
  j["ticks_executed"] = ticks_executed;
  j["overruns"] = overruns;
  j["missed_deadlines"] = missed_deadlines;
  j["skipped_ticks"] = skipped_ticks;
  j["discrete_updates"] = discrete_updates;
  j["publishes"] = publishes;
  j["log_rows_written"] = log_rows_written;
  j["log_rows_dropped"] = log_rows_dropped;
  j["jitter_us"] = palpate::ToJson(jitter);
  j["tick_compute_us"] = palpate::ToJson(tick_compute);
  j["controller_compute_us"] = palpate::ToJson(controller_compute);
  j["stop_reason"] = StopReasonName(stop_reason);
  j["stop_detail"] = stop_detail;
  j["run_wall_s"] = run_wall_s;
  j["sched_fifo"] = sched_fifo;
  j["memory_locked"] = memory_locked;
  j["notes"] = notes;
  return j;
}

}  // namespace palpate
