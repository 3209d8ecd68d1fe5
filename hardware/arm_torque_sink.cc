#include "hardware/arm_torque_sink.h"

#include <stdexcept>

namespace palpate {

ArmTorqueSink::ArmTorqueSink(int num_joints) : n_(num_joints) {
  if (num_joints <= 0) throw std::invalid_argument("ArmTorqueSink: num_joints must be positive");
  DeclareVectorInputPort("torque", n_);
}

Eigen::Map<const Eigen::VectorXd> ArmTorqueSink::EvalTorque(const Context& context) const {
  return Eigen::Map<const Eigen::VectorXd>(context.leaf_context(*this).EvalVectorInputData(0), n_);
}

}  // namespace palpate
