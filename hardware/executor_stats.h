#pragma once
// ExecutorStats: what a HardwareClockExecutor run reports when it stops (libbarrett's loop statistics, plus the
// stop reason): ticks, overruns, missed deadlines, period jitter and tick compute time, and the notes about what
// the platform refused (SCHED_FIFO, mlockall). ToJson() gives the executor{...} block of summary.json.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hardware/stop_reason.h"
#include "hardware/timing_histogram.h"

namespace palpate {

struct ExecutorStats {
  double period_s = 0.0;
  std::int64_t ticks = 0;             ///< ticks run (diagram evaluated), including catch-up ticks
  std::int64_t hold_ticks = 0;        ///< ticks that wrote the safe-stop hold torque instead of the diagram's
  std::int64_t ticks_executed = 0;    ///< every tick executed: the diagram's, the hold's and the last (trace rows)
  std::int64_t overruns = 0;          ///< ticks that ended after the next release time
  std::int64_t missed_deadlines = 0;  ///< release times that passed before their tick could start
  std::int64_t skipped_ticks = 0;     ///< ticks dropped under OverrunPolicy::kSkip
  std::int64_t discrete_updates = 0;  ///< periodic and per-step update events run
  std::int64_t publishes = 0;
  std::int64_t log_rows_dropped = 0;  ///< rows the writer thread could not take in time (ring full)
  std::int64_t log_rows_written = 0;
  /// |actual period - nominal period| between consecutive tick starts (us).
  TimingSummary jitter;
  /// Wall time of the tick body: device reads, diagram, safety, device writes (us).
  TimingSummary tick_compute;
  /// Wall time of the diagram (updates, outputs) and the safety checks in the ticks that ran it: the controller
  /// chain without the devices (us).
  TimingSummary controller_compute;
  StopReason stop_reason = StopReason::kNone;
  std::string stop_detail;
  double run_wall_s = 0.0;
  bool sched_fifo = false;  ///< the loop ran with SCHED_FIFO
  bool memory_locked = false;
  std::vector<std::string> notes;  ///< what was refused or rounded, said once each

  nlohmann::json ToJson() const;
};

nlohmann::json ToJson(const TimingSummary& s);

}  // namespace palpate
