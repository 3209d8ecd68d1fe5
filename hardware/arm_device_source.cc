#include "hardware/arm_device_source.h"

#include <stdexcept>

namespace palpate {

ArmDeviceSource::ArmDeviceSource(int num_joints) : n_(num_joints) {
  if (num_joints <= 0) throw std::invalid_argument("ArmDeviceSource: num_joints must be positive");
  DeclareDiscreteState(Eigen::VectorXd::Zero(2 * n_));
  DeclareVectorOutputPort(
      "encoders", 2 * n_, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); }, Dependencies::StateOnly());
}

void ArmDeviceSource::SetReading(Context& context, const ArmReading& reading) const {
  Eigen::Map<Eigen::VectorXd> x = context.get_mutable_discrete_state(*this);
  x.head(n_) = reading.q;
  x.tail(n_) = reading.qdot;
}

}  // namespace palpate
