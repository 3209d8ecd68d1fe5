#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// y = clamp(u, lower, upper), elementwise; "saturated" is 1 where the input exceeded a limit, else 0.
///
///   [ u ] -> Saturation -> [ y, saturated ]
/// Both outputs depend directly on u.
class Saturation final : public LeafSystem {
 public:
  Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port() const { return y_; }
  const VectorOutputPort& saturated_port() const { return saturated_; }

 private:
  VectorInputPort u_;
  VectorOutputPort y_, saturated_;
};

}  // namespace palpate
