#include "systems/primitives/gain.h"

namespace palpate {

Gain::Gain(int size, double k) : Gain(Eigen::VectorXd::Constant(size, k)) {}

Gain::Gain(const Eigen::VectorXd& k) {
  const int n = static_cast<int>(k.size());
  u_ = DeclareVectorInputPort("u", n);
  const int k_param = DeclareNumericParameter("k", k);
  y_ = DeclareVectorOutputPort(
      "y", n,
      [this, k_param](const LeafContext& c, VectorRef y) {
        y = c.numeric_parameter(k_param).cwiseProduct(EvalVectorInput(c, u_));
      },
      Dependencies::AllInputs());
}

}  // namespace palpate
