#pragma once
// SpscRing: a bounded lock-free ring for exactly one producer thread and one consumer thread. The real-time loop
// pushes log rows into it and a writer thread pops them (hardware/trace_writer.h), so the loop never waits on a lock,
// a file or the allocator. All storage is allocated in the constructor.

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace palpate {

template <typename T>
class SpscRing {
 public:
  /// capacity is rounded up to a power of two; head and tail count monotonically and are masked only to index, so
  /// the ring holds exactly capacity() items.
  explicit SpscRing(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscRing: capacity must be positive");
    std::size_t c = 1;
    while (c < capacity) c <<= 1;
    slots_.resize(c);
    mask_ = c - 1;
  }
  std::size_t capacity() const { return slots_.size(); }

  /// Producer only. False (and nothing copied) if the ring is full.
  bool TryPush(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= slots_.size()) return false;
    slots_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  /// Producer only: the next free slot to fill in place (nullptr if full); Commit() publishes it.
  T* BeginPush() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= slots_.size()) return nullptr;
    return &slots_[head & mask_];
  }
  void CommitPush() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  /// Consumer only. False if the ring is empty.
  bool TryPop(T* item) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    *item = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  bool Empty() const noexcept { return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire); }

 private:
  std::vector<T> slots_;
  std::size_t mask_ = 0;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace palpate
