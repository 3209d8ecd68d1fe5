#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// y = k .* u, elementwise.
///
///   [ u ] -> Gain -> [ y ]
/// k is a numeric parameter ("k", one entry per element).
class Gain final : public LeafSystem {
 public:
  Gain(int size, double k);
  explicit Gain(const Eigen::VectorXd& k);
};

}  // namespace palpate
