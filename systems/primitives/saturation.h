#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// y = clamp(u, lower, upper), elementwise; "saturated" is 1 where the input exceeded a limit, else 0.
///
///   [ u ] -> Saturation -> [ y, saturated ]
class Saturation final : public LeafSystem {
 public:
  Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
};

}  // namespace palpate
