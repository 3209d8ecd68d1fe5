// SeqLock (hardware/seqlock.h): nothing to read before the first write, the last write is read, Clear empties it,
// and a reader never sees a half-written value while another thread writes.
#include "hardware/seqlock.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace palpate {
namespace {

struct Sample {
  double t = 0;
  double a[7] = {};  // every element equal to t: a torn read mixes two writes
};

Sample Make(double t) {
  Sample s;
  s.t = t;
  for (double& x : s.a) x = t;
  return s;
}

TEST(SeqLock, ReadsTheLastWriteAndNothingBeforeTheFirst) {
  SeqLock<Sample> lock;
  Sample out = Make(-1);
  EXPECT_FALSE(lock.Read(&out));
  EXPECT_EQ(out.t, -1);  // untouched
  lock.Write(Make(1.5));
  lock.Write(Make(2.5));
  ASSERT_TRUE(lock.Read(&out));
  EXPECT_EQ(out.t, 2.5);
  EXPECT_EQ(out.a[6], 2.5);
  lock.Clear();
  EXPECT_FALSE(lock.Read(&out));
}

TEST(SeqLock, AConcurrentReaderNeverSeesATornValue) {
  SeqLock<Sample> lock;
  lock.Write(Make(0));
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 1; i <= 200000; ++i) lock.Write(Make(i));
    done.store(true);
  });
  int torn = 0, reads = 0;
  double last = 0;
  bool monotonic = true;
  while (!done.load()) {
    Sample s;
    if (!lock.Read(&s)) continue;
    ++reads;
    for (double x : s.a) torn += x != s.t;
    monotonic = monotonic && s.t >= last;
    last = s.t;
  }
  writer.join();
  Sample s;
  ASSERT_TRUE(lock.Read(&s));
  EXPECT_EQ(s.t, 200000);
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_TRUE(monotonic);
}

}  // namespace
}  // namespace palpate
