#include "hardware/stop_reason.h"

#include <cstring>

namespace palpate {

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kDurationElapsed:
      return "duration_elapsed";
    case StopReason::kRequested:
      return "requested";
    case StopReason::kSignal:
      return "signal";
    case StopReason::kTorqueLimit:
      return "torque_limit";
    case StopReason::kForceLimit:
      return "force_limit";
    case StopReason::kStaleSensor:
      return "stale_sensor";
    case StopReason::kDeviceFault:
      return "device_fault";
    case StopReason::kWatchdog:
      return "watchdog";
    case StopReason::kOverrun:
      return "overrun";
    case StopReason::kTickException:
      return "tick_exception";
  }
  return "unknown";
}

bool IsFault(StopReason reason) {
  return !(reason == StopReason::kNone || reason == StopReason::kDurationElapsed || reason == StopReason::kRequested ||
           reason == StopReason::kSignal);
}

bool StopLatch::Trigger(StopReason reason, const char* detail) noexcept {
  int expected = 0;
  if (!state_.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) return false;
  reason_ = reason;
  std::strncpy(detail_, detail ? detail : "", kDetailSize - 1);
  detail_[kDetailSize - 1] = '\0';
  state_.store(2, std::memory_order_release);
  return true;
}

StopReason StopLatch::reason() const noexcept { return triggered() ? reason_ : StopReason::kNone; }

std::string StopLatch::detail() const { return triggered() ? std::string(detail_) : std::string(); }

void StopLatch::Reset() noexcept {
  reason_ = StopReason::kNone;
  detail_[0] = '\0';
  state_.store(0, std::memory_order_release);
}

}  // namespace palpate
