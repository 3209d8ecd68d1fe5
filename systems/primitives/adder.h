#pragma once
#include <vector>

#include "systems/framework/leaf_system.h"

namespace palpate {

/// y = sum_i sign_i u_i.
///
///   [ u0 ]
///   [ u1 ] -> Adder -> [ y ]
///   [ .. ]
/// Inputs are named u0, u1, ...; signs default to +1.
class Adder final : public LeafSystem {
 public:
  Adder(int num_inputs, int size);
  Adder(std::vector<double> signs, int size);

 private:
  std::vector<double> signs_;
};

}  // namespace palpate
