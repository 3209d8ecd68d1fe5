#include "systems/primitives/saturation.h"

#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

Saturation::Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != upper.size() || (lower.array() > upper.array()).any())
    throw std::invalid_argument(
        fmt::format("Saturation: lower and upper limits must have one size and lower <= "
                    "upper (sizes {} and {})",
                    lower.size(), upper.size()));
  const int n = static_cast<int>(lower.size());
  u_ = DeclareVectorInputPort("u", n);
  y_ = DeclareVectorOutputPort(
      "y", n,
      [this, lower, upper](const LeafContext& c, VectorRef y) {
        y = EvalVectorInput(c, u_).cwiseMax(lower).cwiseMin(upper);
      },
      Dependencies::AllInputs());
  saturated_ = DeclareVectorOutputPort(
      "saturated", n,
      [this, lower, upper](const LeafContext& c, VectorRef y) {
        const auto in = EvalVectorInput(c, u_);
        y = ((in.array() < lower.array()) || (in.array() > upper.array())).cast<double>();
      },
      Dependencies::AllInputs());
}

}  // namespace palpate
