#include "systems/primitives/zero_order_hold.h"

#include <stdexcept>

namespace palpate {

ZeroOrderHold::ZeroOrderHold(double period, int size, double offset, const Eigen::VectorXd& initial)
    : period_(period) {
  if (initial.size() != 0 && initial.size() != size)
    throw std::invalid_argument("ZeroOrderHold: initial value has the wrong size");
  const int u = DeclareVectorInputPort("u", size);
  DeclareDiscreteState(initial.size() ? initial : Eigen::VectorXd::Zero(size));
  DeclarePeriodicDiscreteUpdate(period, offset, [this, u](const LeafContext& c, State& next) {
    next.discrete() = EvalVectorInput(c, u);
  });
  DeclareVectorOutputPort(
      "y", size, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); }, Dependencies::StateOnly());
}

}  // namespace palpate
