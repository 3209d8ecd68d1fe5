#include "systems/primitives/gain.h"

namespace palpate {

Gain::Gain(int size, double k) : Gain(Eigen::VectorXd::Constant(size, k)) {}

Gain::Gain(const Eigen::VectorXd& k) {
  const int n = static_cast<int>(k.size());
  const int u = DeclareVectorInputPort("u", n);
  const int k_param = DeclareNumericParameter("k", k);
  DeclareVectorOutputPort(
      "y", n,
      [this, u, k_param](const LeafContext& c, VectorRef y) {
        y = c.numeric_parameter(k_param).cwiseProduct(EvalVectorInput(c, u));
      },
      Dependencies::AllInputs());
}

}  // namespace palpate
