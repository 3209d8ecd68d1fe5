#include "systems/primitives/integrator_block.h"

#include <stdexcept>

namespace palpate {

IntegratorBlock::IntegratorBlock(int size, const Eigen::VectorXd& initial) {
  if (initial.size() != 0 && initial.size() != size)
    throw std::invalid_argument("IntegratorBlock: initial value has the wrong size");
  u_ = DeclareVectorInputPort("u", size);
  DeclareContinuousState(initial.size() ? initial : Eigen::VectorXd::Zero(size), Dependencies::AllInputs());
  y_ = DeclareVectorOutputPort(
      "y", size, [](const LeafContext& c, VectorRef y) { y = c.continuous_state(); }, Dependencies::None());
}

void IntegratorBlock::DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const {
  xdot = EvalVectorInput(context, u_);
}

}  // namespace palpate
