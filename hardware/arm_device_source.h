#pragma once
#include "hardware/arm_device.h"
#include "systems/framework/leaf_system.h"

namespace palpate {

/// The arm device's readings as a block: the hardware-clock executor writes each tick's ArmReading into this
/// block's discrete state (SetReading), and its output carries it to the controller, like the plant's encoders
/// output in simulation.
///
///   ArmDeviceSource:  (no inputs) -> [ encoders (2n): q (rad), qdot (rad/s), drive side ]
/// The reading lives in the Context, not in the block, so the diagram stays const and reusable.
class ArmDeviceSource final : public LeafSystem {
 public:
  explicit ArmDeviceSource(int num_joints);
  int num_joints() const { return n_; }
  /// Allocation-free (the context's state is preallocated). q and qdot must have num_joints() elements.
  void SetReading(Context& context, const ArmReading& reading) const;

 private:
  int n_;
  DiscreteStateSlot<> q_;     ///< drive-side joint angles (rad)
  DiscreteStateSlot<> qdot_;  ///< their rates (rad/s)
};

}  // namespace palpate
