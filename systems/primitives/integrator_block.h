#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// Continuous integrator: xdot = u, y = x.
///
///   [ u ] -> IntegratorBlock -> [ y ]
/// (Named IntegratorBlock to keep "Integrator" for the numerical integrators of systems/analysis.) y depends on the
/// continuous state only; the derivatives read u.
class IntegratorBlock final : public LeafSystem {
 public:
  explicit IntegratorBlock(int size, const Eigen::VectorXd& initial = Eigen::VectorXd());
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const override;
  VectorInputPort u_;
  VectorOutputPort y_;
};

}  // namespace palpate
