#pragma once
// Why a hardware run ended. The first reason recorded wins (a later fault during the safe stop does not overwrite
// the fault that caused it). The detail text is kept in a fixed buffer: recording a stop allocates nothing.

#include <atomic>
#include <cstddef>
#include <string>

namespace palpate {

enum class StopReason {
  kNone = 0,
  kDurationElapsed,  ///< the run lasted its duration: a normal end
  kRequested,        ///< HardwareClockExecutor::RequestStop()
  kSignal,           ///< SIGINT or SIGTERM
  kTorqueLimit,      ///< a joint torque command above its limit for longer than the allowed time
  kForceLimit,       ///< the contact force estimate above its limit
  kStaleSensor,      ///< no new BioTac frame for too long
  kDeviceFault,      ///< a device reported a fault (bridge: bad record, dead peer, ...)
  kWatchdog,         ///< the loop stalled
  kOverrun,          ///< a tick overran its period under OverrunPolicy::kStop
  kTickException,    ///< a block threw inside a tick: caught at the tick's boundary
};

/// "duration_elapsed", "torque_limit", ... (the spelling of summary.json).
const char* StopReasonName(StopReason reason);
/// True for the reasons that are not a normal end (they bring the arm to a safe stop).
bool IsFault(StopReason reason);

/// The first stop reason of a run and its detail text; safe to set from any thread (RT loop, watchdog, signal
/// handler path), allocation-free.
class StopLatch {
 public:
  static constexpr std::size_t kDetailSize = 256;
  /// Records reason and detail if no reason was recorded yet; returns true if this call recorded it.
  bool Trigger(StopReason reason, const char* detail) noexcept;
  bool triggered() const noexcept { return state_.load(std::memory_order_acquire) == 2; }
  StopReason reason() const noexcept;
  std::string detail() const;
  /// The detail text without copying ("" while nothing was recorded). Allocation-free.
  const char* detail_c_str() const noexcept { return triggered() ? detail_ : ""; }
  void Reset() noexcept;

 private:
  std::atomic<int> state_{0};  // 0: none, 1: being written, 2: recorded
  StopReason reason_ = StopReason::kNone;
  char detail_[kDetailSize] = {};
};

}  // namespace palpate
