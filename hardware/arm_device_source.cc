#include "hardware/arm_device_source.h"

#include <stdexcept>

namespace palpate {

ArmDeviceSource::ArmDeviceSource(int num_joints) : n_(num_joints) {
  if (num_joints <= 0) throw std::invalid_argument("ArmDeviceSource: num_joints must be positive");
  q_ = DeclareDiscreteState<Eigen::Dynamic>("q", Eigen::VectorXd::Zero(n_));
  qdot_ = DeclareDiscreteState<Eigen::Dynamic>("qdot", Eigen::VectorXd::Zero(n_));
  DeclareVectorOutputPort(
      "encoders", 2 * n_,
      [this](const LeafContext& c, VectorRef y) {
        const auto x = c.discrete_state();
        y.head(n_) = q_(x);
        y.tail(n_) = qdot_(x);
      },
      Dependencies::StateOnly());
}

void ArmDeviceSource::SetReading(Context& context, const ArmReading& reading) const {
  Eigen::Map<Eigen::VectorXd> x = context.get_mutable_discrete_state(*this);
  q_(x) = reading.q;
  qdot_(x) = reading.qdot;
}

}  // namespace palpate
