#include "hardware/realtime_platform.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace palpate::realtime {

bool WaitPostedUntil(sem_t* sem, double t_s, bool take_all) noexcept {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t_s);
  ts.tv_nsec = std::min(999999999L, static_cast<long>((t_s - static_cast<double>(ts.tv_sec)) * 1e9));
  int r;
  while ((r = sem_clockwait(sem, CLOCK_MONOTONIC, &ts)) != 0 && errno == EINTR) {}
  if (r != 0) return false;
  if (take_all)
    while (sem_trywait(sem) == 0) {}
  return true;
}
namespace {

constexpr std::int64_t kNsPerS = 1000000000;

std::atomic<int> g_signal{0};
extern "C" void OnStopSignal(int sig) { g_signal.store(sig); }

struct sigaction g_old_int {
}, g_old_term{};
// Install() calls not yet matched by Restore(); atomic, as Installed() may be asked from another thread.
std::atomic<int> g_depth{0};

}  // namespace

std::int64_t MonotonicNs() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void SleepUntilNs(std::int64_t t_ns) noexcept {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
}

std::string TrySchedFifo(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  return err == 0 ? std::string() : std::string(std::strerror(err));
}

std::string TryLockMemory() {
  return mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? std::string() : std::string(std::strerror(errno));
}

void UnlockMemory() { munlockall(); }

void StopSignals::Install() {
  if (g_depth++ > 0) return;
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: clock_nanosleep returns EINTR and SleepUntilNs sleeps again
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

void StopSignals::Restore() {
  if (g_depth == 0 || --g_depth > 0) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

bool StopSignals::Installed() { return g_depth > 0; }

int StopSignals::Received() noexcept { return g_signal.load(std::memory_order_relaxed); }
void StopSignals::Clear() noexcept { g_signal.store(0); }

}  // namespace palpate::realtime
