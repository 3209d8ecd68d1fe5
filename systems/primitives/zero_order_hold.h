#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// Samples its input every period (at offset + k period) and holds it: y = u(t_k) for t_k <= t < t_{k+1}.
///
///   [ u ] -> ZeroOrderHold -> [ y ]
/// The output depends on the held state only, so a ZOH breaks algebraic loops and marks where a discrete
/// controller's command reaches a continuous plant (the Simulator restarts the integrator after each sample).
class ZeroOrderHold final : public LeafSystem {
 public:
  ZeroOrderHold(double period, int size, double offset = 0.0, const Eigen::VectorXd& initial = Eigen::VectorXd());
  double period() const { return period_; }
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  double period_;
  VectorInputPort u_;
  VectorOutputPort y_;
  DiscreteStateSlot<> held_;
};

}  // namespace palpate
