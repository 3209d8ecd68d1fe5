#pragma once
#include "systems/framework/leaf_system.h"

namespace palpate {

/// y = k .* u, elementwise.
///
///   [ u ] -> Gain -> [ y ]
/// k is a numeric parameter ("k", one entry per element). y depends directly on u.
class Gain final : public LeafSystem {
 public:
  Gain(int size, double k);
  explicit Gain(const Eigen::VectorXd& k);
  const VectorInputPort& u_port() const { return u_; }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  VectorInputPort u_;
  VectorOutputPort y_;
};

}  // namespace palpate
