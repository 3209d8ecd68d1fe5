#include "systems/primitives/zero_order_hold.h"

#include <stdexcept>

namespace palpate {

ZeroOrderHold::ZeroOrderHold(double period, int size, double offset, const Eigen::VectorXd& initial) : period_(period) {
  if (initial.size() != 0 && initial.size() != size)
    throw std::invalid_argument("ZeroOrderHold: initial value has the wrong size");
  u_ = DeclareVectorInputPort("u", size);
  held_ = DeclareDiscreteState<Eigen::Dynamic>("held", initial.size() ? initial : Eigen::VectorXd::Zero(size));
  DeclarePeriodicDiscreteUpdate(
      period, offset, [this](const LeafContext& c, State& next) { held_(next.discrete()) = EvalVectorInput(c, u_); });
  y_ = DeclareVectorOutputPort(
      "y", size, [this](const LeafContext& c, VectorRef y) { y = held_(c.discrete_state()); },
      Dependencies::StateOnly());
}

}  // namespace palpate
