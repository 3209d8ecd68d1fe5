#pragma once
// The POSIX pieces of the real-time loop: CLOCK_MONOTONIC time and absolute-deadline sleeps, SCHED_FIFO and
// mlockall requests that may be refused, and the SIGINT/SIGTERM flag the loop polls each tick.

#include <semaphore.h>

#include <cstdint>
#include <string>

namespace palpate::realtime {

/// CLOCK_MONOTONIC in nanoseconds. Allocation-free.
std::int64_t MonotonicNs() noexcept;
/// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until t_ns, resumed after signals.
void SleepUntilNs(std::int64_t t_ns) noexcept;

/// Waits until sem is posted or CLOCK_MONOTONIC reaches t_s (seconds), resumed after signals; true if it was
/// posted. take_all: also takes the posts that came meanwhile (a waiter that wants "something happened", not a
/// count). Allocation-free.
bool WaitPostedUntil(sem_t* sem, double t_s, bool take_all = false) noexcept;

/// Asks SCHED_FIFO at priority for the calling thread. Empty on success, else why it was refused.
std::string TrySchedFifo(int priority);
/// mlockall(MCL_CURRENT | MCL_FUTURE). Empty on success, else why it was refused.
std::string TryLockMemory();
void UnlockMemory();

/// SIGINT and SIGTERM while installed: the handler only records the signal; the loop polls Received(). Install
/// and Restore nest (a command installs them for its whole run, the executor again for its loop): the outermost
/// Install clears the recorded signal and replaces the dispositions, the matching Restore puts them back, and a
/// signal that came in between stays recorded for whoever polls next.
class StopSignals {
 public:
  static void Install();
  /// Puts back the dispositions the outermost Install() replaced, once every Install() has its Restore().
  static void Restore();
  static bool Installed();
  /// The last stop signal received since Clear() (0: none). Async-signal-safe, allocation-free.
  static int Received() noexcept;
  static void Clear() noexcept;
};

}  // namespace palpate::realtime
