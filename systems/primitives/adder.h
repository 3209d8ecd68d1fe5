#pragma once
#include <vector>

#include "systems/framework/leaf_system.h"

namespace palpate {

/// y = sum_i sign_i u_i.
///
///   [ u0 ]
///   [ u1 ] -> Adder -> [ y ]
///   [ .. ]
/// Inputs are named u0, u1, ...; signs default to +1. y depends directly on every input.
class Adder final : public LeafSystem {
 public:
  Adder(int num_inputs, int size);
  Adder(std::vector<double> signs, int size);

  const VectorInputPort& u_port(int i) const { return u_.at(static_cast<std::size_t>(i)); }
  const VectorOutputPort& y_port() const { return y_; }

 private:
  std::vector<double> signs_;
  std::vector<VectorInputPort> u_;
  VectorOutputPort y_;
};

}  // namespace palpate
