#pragma once
#include <Eigen/Core>

#include "systems/controllers/controller_math.h"
#include "systems/framework/leaf_system.h"

namespace palpate {

/// The joints' continuous torques (N m), from the WAM motors' continuous torques and the drive ratios (Barrett's
/// WAM manual; wam_parameters.cc). (libbarrett's PID limits 25 20 15 15 5 5 5 are one
/// controller's limits, below what gravity alone needs at J2.)
Vector7d WamContinuousTorques();

/// Sums the position and force torques and saturates them at the joints' limits; reports which joints asked for
/// more, for a safety monitor. Stateless (direct feedthrough from its inputs, which are discrete-state outputs).
///
///   [ tau_p (7) ] -> TorqueLimiter -> [ torque (7)                                          ]
///   [ tau_f (7) ] ->               -> [ saturated (7): +1 above the limit, -1 below, 0 within ]
/// A non-finite request gives zero torque on that joint and is reported as saturated (+1).
class TorqueLimiter final : public LeafSystem {
 public:
  /// Throws std::invalid_argument if a limit is not positive.
  explicit TorqueLimiter(const Vector7d& limits = WamContinuousTorques());
  const Vector7d& limits() const { return limits_; }
  const VectorInputPort& tau_p_port() const { return in_p_; }
  const VectorInputPort& tau_f_port() const { return in_f_; }
  const VectorOutputPort& torque_port() const { return torque_; }
  const VectorOutputPort& saturated_port() const { return saturated_; }

 private:
  Vector7d limits_;
  VectorInputPort in_p_, in_f_;
  VectorOutputPort torque_, saturated_;
};

}  // namespace palpate
