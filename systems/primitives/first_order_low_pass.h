#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// Continuous first-order low-pass filter: tau xdot = u - x, y = x.
///
///   [ u ] -> FirstOrderLowPass -> [ y ]
/// y depends on the continuous state only (no direct feedthrough); the derivatives read u.
class FirstOrderLowPass final : public LeafSystem {
 public:
  FirstOrderLowPass(double time_constant, int size, const Eigen::VectorXd& initial = Eigen::VectorXd());
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const override;
  double tau_;
  VectorInputPort u_;
  VectorOutputPort y_;
};

}  // namespace palpate
