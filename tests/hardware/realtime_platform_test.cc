// The POSIX pieces of the real-time loop (hardware/realtime_platform.h): the monotonic clock and absolute-deadline
// sleeps, waits on a semaphore with a deadline, refusable SCHED_FIFO and mlockall requests, and the nesting
// SIGINT/SIGTERM flag.
#include "hardware/realtime_platform.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

namespace palpate::realtime {
namespace {

double NowS() { return 1e-9 * static_cast<double>(MonotonicNs()); }

TEST(RealtimePlatformTest, SleepUntilWakesAtTheDeadlineNotBefore) {
  const std::int64_t t0 = MonotonicNs();
  EXPECT_GT(t0, 0);
  const std::int64_t deadline = t0 + 20000000;  // 20 ms
  SleepUntilNs(deadline);
  const std::int64_t t1 = MonotonicNs();
  EXPECT_GE(t1, deadline);
  EXPECT_LT(t1 - deadline, 500000000);  // woke within 0.5 s even on a loaded machine
  SleepUntilNs(t0);                     // a deadline in the past returns at once
  EXPECT_GE(MonotonicNs(), t1);         // monotonic
}

TEST(RealtimePlatformTest, WaitPostedUntilReturnsOnAPostOrAtTheDeadline) {
  sem_t sem;
  ASSERT_EQ(sem_init(&sem, 0, 0), 0);
  double t0 = NowS();
  EXPECT_FALSE(WaitPostedUntil(&sem, t0 + 0.03));  // nobody posts: the deadline
  EXPECT_GE(NowS(), t0 + 0.03);
  // Posted from another thread: returns before the (far) deadline.
  std::thread poster([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    sem_post(&sem);
  });
  t0 = NowS();
  EXPECT_TRUE(WaitPostedUntil(&sem, t0 + 30.0));
  EXPECT_LT(NowS() - t0, 10.0);
  poster.join();
  // Three posts: one wait takes one of them, a take_all wait takes the rest.
  for (int i = 0; i < 3; ++i) sem_post(&sem);
  EXPECT_TRUE(WaitPostedUntil(&sem, NowS() + 1.0));
  int left = -1;
  sem_getvalue(&sem, &left);
  EXPECT_EQ(left, 2);
  EXPECT_TRUE(WaitPostedUntil(&sem, NowS() + 1.0, /*take_all=*/true));
  sem_getvalue(&sem, &left);
  EXPECT_EQ(left, 0);
  sem_destroy(&sem);
}

TEST(RealtimePlatformTest, RefusedRequestsSayWhy) {
  // An out-of-range priority is refused by every kernel, privileged or not.
  EXPECT_FALSE(TrySchedFifo(1000).empty());
  // mlockall may be granted (root) or refused (RLIMIT_MEMLOCK): either way it does not throw, and a refusal says
  // why.
  const std::string lock = TryLockMemory();
  if (lock.empty()) UnlockMemory();
  SUCCEED() << (lock.empty() ? "mlockall granted" : "mlockall refused: " + lock);
}

TEST(RealtimePlatformTest, StopSignalsRecordSigintAndNest) {
  ASSERT_FALSE(StopSignals::Installed());
  struct sigaction before {};
  sigaction(SIGINT, nullptr, &before);  // SIG_DFL, or SIG_IGN under a shell that started us in the background
  StopSignals::Install();
  StopSignals::Install();  // a command's Install, then the executor's
  EXPECT_TRUE(StopSignals::Installed());
  EXPECT_EQ(StopSignals::Received(), 0);
  std::raise(SIGINT);  // recorded by the handler, not the default disposition (which would end the test)
  EXPECT_EQ(StopSignals::Received(), SIGINT);
  StopSignals::Restore();  // the inner Restore keeps the handler and the recorded signal
  EXPECT_TRUE(StopSignals::Installed());
  EXPECT_EQ(StopSignals::Received(), SIGINT);
  std::raise(SIGTERM);
  EXPECT_EQ(StopSignals::Received(), SIGTERM);
  StopSignals::Clear();
  EXPECT_EQ(StopSignals::Received(), 0);
  StopSignals::Restore();
  EXPECT_FALSE(StopSignals::Installed());
  StopSignals::Restore();  // an unmatched Restore does nothing
  EXPECT_FALSE(StopSignals::Installed());
  struct sigaction now {};
  sigaction(SIGINT, nullptr, &now);
  EXPECT_EQ(now.sa_handler, before.sa_handler);  // the disposition before Install is back
}

}  // namespace
}  // namespace palpate::realtime
