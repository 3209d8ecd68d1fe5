#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// Continuous integrator: xdot = u, y = x.
///
///   [ u ] -> IntegratorBlock -> [ y ]
/// (Named IntegratorBlock to keep "Integrator" for the numerical integrators of systems/analysis.)
class IntegratorBlock final : public LeafSystem {
 public:
  explicit IntegratorBlock(int size, const Eigen::VectorXd& initial = Eigen::VectorXd());

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const override;
};

}  // namespace palpate
