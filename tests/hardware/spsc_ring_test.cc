// SpscRing (hardware/spsc_ring.h): capacity rounded up to a power of two, FIFO order, full and empty, the
// in-place push, and one producer and one consumer thread exchanging items in order.
#include "hardware/spsc_ring.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

namespace palpate {
namespace {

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

TEST(SpscRing, InPlacePushWrapsAroundAndEmpties) {
  SpscRing<int> r(2);
  EXPECT_TRUE(r.Empty());
  int v = -1;
  for (int round = 0; round < 5; ++round) {  // head and tail pass the end of the slots several times
    int* slot = r.BeginPush();
    ASSERT_NE(slot, nullptr);
    *slot = 10 * round;
    EXPECT_TRUE(r.Empty());  // not visible before the commit
    r.CommitPush();
    EXPECT_FALSE(r.Empty());
    ASSERT_TRUE(r.TryPush(10 * round + 1));
    EXPECT_EQ(r.BeginPush(), nullptr);  // full
    ASSERT_TRUE(r.TryPop(&v));
    EXPECT_EQ(v, 10 * round);
    ASSERT_TRUE(r.TryPop(&v));
    EXPECT_EQ(v, 10 * round + 1);
    EXPECT_TRUE(r.Empty());
  }
}

TEST(SpscRing, ZeroCapacityIsRefused) { EXPECT_THROW(SpscRing<int>(0), std::invalid_argument); }

TEST(SpscRing, TwoThreadsKeepTheOrder) {
  constexpr int kItems = 200000;
  SpscRing<int> r(64);
  std::thread producer([&] {
    for (int i = 0; i < kItems;)
      if (r.TryPush(i)) ++i;
  });
  int expected = 0, v = -1;
  bool in_order = true;
  while (expected < kItems) {
    if (!r.TryPop(&v)) continue;
    in_order = in_order && v == expected;
    ++expected;
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_TRUE(r.Empty());
}

}  // namespace
}  // namespace palpate
