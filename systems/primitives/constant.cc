#include "systems/primitives/constant.h"

namespace palpate {

Constant::Constant(const Eigen::VectorXd& value) {
  const int value_param = DeclareNumericParameter("value", value);
  y_ = DeclareVectorOutputPort(
      "y", static_cast<int>(value.size()),
      [value_param](const LeafContext& c, VectorRef y) { y = c.numeric_parameter(value_param); }, Dependencies::None());
}

}  // namespace palpate
