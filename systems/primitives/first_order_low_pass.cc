#include "systems/primitives/first_order_low_pass.h"

#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

FirstOrderLowPass::FirstOrderLowPass(double time_constant, int size, const Eigen::VectorXd& initial)
    : tau_(time_constant) {
  if (!(time_constant > 0.0))
    throw std::invalid_argument(fmt::format("FirstOrderLowPass: time constant must be > 0 (got {})", time_constant));
  if (initial.size() != 0 && initial.size() != size)
    throw std::invalid_argument("FirstOrderLowPass: initial value has the wrong size");
  u_ = DeclareVectorInputPort("u", size);
  DeclareContinuousState(initial.size() ? initial : Eigen::VectorXd::Zero(size), Dependencies::AllInputs());
  y_ = DeclareVectorOutputPort(
      "y", size, [](const LeafContext& c, VectorRef y) { y = c.continuous_state(); }, Dependencies::None());
}

void FirstOrderLowPass::DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const {
  xdot = (EvalVectorInput(context, u_) - context.continuous_state()) / tau_;
}

}  // namespace palpate
