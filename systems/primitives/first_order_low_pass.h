#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// Continuous first-order low-pass filter: tau xdot = u - x, y = x.
///
///   [ u ] -> FirstOrderLowPass -> [ y ]
class FirstOrderLowPass final : public LeafSystem {
 public:
  FirstOrderLowPass(double time_constant, int size, const Eigen::VectorXd& initial = Eigen::VectorXd());

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const override;
  double tau_;
};

}  // namespace palpate
