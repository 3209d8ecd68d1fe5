#pragma once
// The executor options the hardware tests start from.

#include "hardware/hardware_clock_executor.h"

namespace palpate::test {

/// Quiet, without the process-wide signal handlers and memory locking, and with a 1 s watchdog: a host that stalls
/// this VM for tens of milliseconds would trip the 50 ms default in tests that are not about it (WatchdogStops sets
/// its own).
inline ExecutorOptions TestExecutorOptions() {
  ExecutorOptions o;
  o.quiet = true;
  o.handle_signals = false;
  o.lock_memory = false;
  o.watchdog_timeout_s = 1.0;
  return o;
}

}  // namespace palpate::test
