#pragma once
// Device: the lifecycle every hardware component shares (ros2_control's hardware_interface): Configure (open,
// handshake, allocate), Activate (start streaming), Deactivate (stop streaming, leave the device safe). The
// lifecycle calls run outside the real-time loop and may throw std::runtime_error saying what failed; the per-tick
// calls of ArmDevice and TactileDevice are noexcept and allocation-free and report faults through fault().
//
// A device that is both an arm and a tactile sensor (the bridge, the emulated robot) derives from both interfaces;
// Device is a virtual base, so it has one lifecycle and the executor configures it once.

#include <string>

namespace palpate {

enum class DeviceState { kUnconfigured, kConfigured, kActive };

class Device {
 public:
  virtual ~Device() = default;
  virtual std::string name() const = 0;
  virtual void Configure() = 0;
  virtual void Activate() = 0;
  /// Must be safe to call in any state, repeatedly, and after a fault.
  virtual void Deactivate() = 0;
  /// The device's fault message, or nullptr while it has none. Once set it stays (until Configure()).
  virtual const char* fault() const noexcept = 0;

  DeviceState state() const { return state_; }

 protected:
  void set_state(DeviceState s) { state_ = s; }

 private:
  DeviceState state_ = DeviceState::kUnconfigured;
};

}  // namespace palpate
