#pragma once
#include "hardware/tactile_device.h"
#include "systems/framework/leaf_system.h"

namespace palpate {

/// The tactile device's latest frame as a block: the executor writes it into this block's abstract state each
/// tick (SetFrame) and the output carries it to the controller, like BioTacSensor's frame output in simulation.
///
///   TactileDeviceSource:  (no inputs) -> [ frame (BioTacFrame) ]
class TactileDeviceSource final : public LeafSystem {
 public:
  TactileDeviceSource();
  /// Allocation-free: BioTacFrame is a fixed-size value.
  void SetFrame(Context& context, const BioTacFrame& frame) const;

 private:
  AbstractStateSlot<BioTacFrame> frame_;
};

}  // namespace palpate
