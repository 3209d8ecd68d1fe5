#pragma once
// Counts heap allocations in this thread (Drake's LimitMalloc idea): replace the global operator new in test
// programs and count while a guard is armed.
//
//   palpate::test::AllocationCounter counter;   // starts counting
//   ... code under test ...
//   EXPECT_EQ(counter.count(), 0);

#include <cstdint>

namespace palpate::test {

/// Allocations made by this thread since the counter was created. Counters nest.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::int64_t count() const;

 private:
  std::int64_t start_;
};

/// Total allocations of this thread so far (for benchmarks that count).
std::int64_t ThreadAllocations();

}  // namespace palpate::test
