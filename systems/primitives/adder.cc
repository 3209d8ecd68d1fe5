#include "systems/primitives/adder.h"

#include <stdexcept>
#include <string>

namespace palpate {

Adder::Adder(int num_inputs, int size) : Adder(std::vector<double>(static_cast<std::size_t>(num_inputs), 1.0), size) {}

Adder::Adder(std::vector<double> signs, int size) : signs_(std::move(signs)) {
  if (signs_.empty()) throw std::invalid_argument("Adder needs at least one input");
  for (std::size_t i = 0; i < signs_.size(); ++i) DeclareVectorInputPort("u" + std::to_string(i), size);
  DeclareVectorOutputPort(
      "y", size,
      [this](const LeafContext& c, VectorRef y) {
        y.setZero();
        for (int i = 0; i < num_input_ports(); ++i) y += signs_[static_cast<std::size_t>(i)] * EvalVectorInput(c, i);
      },
      Dependencies::AllInputs());
}

}  // namespace palpate
