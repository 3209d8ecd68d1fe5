#include "systems/controllers/torque_limiter.h"

#include <cmath>
#include <stdexcept>

namespace palpate {

Vector7d WamContinuousTorques() { return (Vector7d() << 62.6, 84.2, 50.1, 26.8, 6.9, 6.9, 1.36).finished(); }

TorqueLimiter::TorqueLimiter(const Vector7d& limits) : limits_(limits) {
  if (!(limits_.array() > 0).all() || !limits_.allFinite())
    throw std::invalid_argument("TorqueLimiter: every joint torque limit must be positive and finite");
  in_p_ = DeclareVectorInputPort("tau_p", kArmJoints, {}, "joint_torque");
  in_f_ = DeclareVectorInputPort("tau_f", kArmJoints, {}, "joint_torque");
  torque_ = DeclareVectorOutputPort(
      "torque", kArmJoints,
      [this](const LeafContext& c, VectorRef y) {
        const auto p = EvalVectorInput(c, in_p_), f = EvalVectorInput(c, in_f_);
        for (int i = 0; i < kArmJoints; ++i) {
          const double u = p[i] + f[i];
          y[i] = std::isfinite(u) ? std::fmax(-limits_[i], std::fmin(limits_[i], u)) : 0.0;
        }
      },
      Dependencies::AllInputs(), {}, "joint_torque");
  saturated_ = DeclareVectorOutputPort(
      "saturated", kArmJoints,
      [this](const LeafContext& c, VectorRef y) {
        const auto p = EvalVectorInput(c, in_p_), f = EvalVectorInput(c, in_f_);
        for (int i = 0; i < kArmJoints; ++i) {
          const double u = p[i] + f[i];
          y[i] = !std::isfinite(u) ? 1.0 : (u > limits_[i] ? 1.0 : (u < -limits_[i] ? -1.0 : 0.0));
        }
      },
      Dependencies::AllInputs());
}

}  // namespace palpate
