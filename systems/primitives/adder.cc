#include "systems/primitives/adder.h"

#include <stdexcept>
#include <string>

namespace palpate {

Adder::Adder(int num_inputs, int size) : Adder(std::vector<double>(static_cast<std::size_t>(num_inputs), 1.0), size) {}

Adder::Adder(std::vector<double> signs, int size) : signs_(std::move(signs)) {
  if (signs_.empty()) throw std::invalid_argument("Adder needs at least one input");
  for (std::size_t i = 0; i < signs_.size(); ++i) u_.push_back(DeclareVectorInputPort("u" + std::to_string(i), size));
  y_ = DeclareVectorOutputPort(
      "y", size,
      [this](const LeafContext& c, VectorRef y) {
        y.setZero();
        for (std::size_t i = 0; i < u_.size(); ++i) y += signs_[i] * EvalVectorInput(c, u_[i]);
      },
      Dependencies::AllInputs());
}

}  // namespace palpate
