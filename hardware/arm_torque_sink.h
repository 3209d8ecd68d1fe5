#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// Where the controller's joint torque command leaves the diagram for the arm device: the executor reads this
/// block's input each tick (after the discrete updates) and writes it to the device through the safety monitor.
///
///   [ torque (n), N m ] -> ArmTorqueSink
class ArmTorqueSink final : public LeafSystem {
 public:
  explicit ArmTorqueSink(int num_joints);
  int num_joints() const { return n_; }
  /// Evaluates the torque input (and everything upstream that is stale). Allocation-free.
  Eigen::Map<const Eigen::VectorXd> EvalTorque(const Context& context) const;

 private:
  int n_;
};

}  // namespace palpate
