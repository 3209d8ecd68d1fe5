#pragma once
// SeqLock: one writer thread publishes a trivially copyable value, any number of readers copy the latest one
// without locks or waiting (a reader retries only if it overlapped a write). The bridge device's receiver thread
// writes arm states and frames; the real-time loop reads them.

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace palpate {

template <typename T>
class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLock holds trivially copyable values only");

 public:
  void Write(const T& value) noexcept {
    const std::uint32_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    std::memcpy(&data_, &value, sizeof(T));
    std::atomic_thread_fence(std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);
  }
  /// False if nothing was written yet.
  bool Read(T* out) const noexcept {
    for (;;) {
      const std::uint32_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 == 0) return false;
      if (s0 & 1u) continue;
      std::memcpy(out, &data_, sizeof(T));
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s0) return true;
    }
  }
  void Clear() noexcept { seq_.store(0, std::memory_order_release); }

 private:
  std::atomic<std::uint32_t> seq_{0};
  T data_{};
};

}  // namespace palpate
