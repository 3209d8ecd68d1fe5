#pragma once
#include <memory>
#include <string>

#include <Eigen/Core>

#include "systems/controllers/controller_math.h"
#include "systems/framework/leaf_system.h"
#include "systems/robot/robot_model.h"

namespace palpate {

struct ForceControllerConfig {
  double rate_hz = 500.0;
  std::string frame_name = "facet";                       ///< the frame P in which force and desired force are given
  Eigen::Vector3d K_F = Eigen::Vector3d::Constant(1.0);   ///< proportional gain (the paper's implicit 1)
  Eigen::Vector3d K_I = Eigen::Vector3d::Constant(10.0);  ///< integral gain (1/s)
  double window_s = 0.5;                                  ///< Delta t of equation 5's windowed integral
  Eigen::Vector3d integral_limit = Eigen::Vector3d::Constant(2.0);  ///< anti-windup clamp of the integral (N s)
  /// Adds F_des itself to the commanded force (feedforward). Equation 5 has none; with a windowed integral the
  /// static error of a pure PI is F_des / (1 + K_F + K_I Delta t), so without feedforward 10 N could not settle
  /// within 2 %. The feedforward makes the loop's job the correction only (Pastor et al. 2011 do the same).
  bool feedforward = true;
};

/// The seed paper's force controller (equation 5), a PI law on the BioTac's force estimate mapped to joint torques
/// through the Jacobian transpose at the facet frame P:
///
///   [ encoders (14)      ] ->                     -> [ tau (7) = tau_arm,f            ]
///   [ force (3, P)       ] ->  ForceController    -> [ integral (3, P, N s)           ]
///   [ force_d (3, P)     ] ->  (discrete, rate)
///   [ enable (1)         ] ->
///
///   e   = F_des - F,   I = sum over the last Delta t of e dt (a ring buffer in the discrete state)
///   tau = J_v^T R_WP [ ff F_des + K_F e + K_I I ]
/// Signs: F is the force the fingertip applies to the object, in P (ForceEstimate's convention: pressing gives
/// +z_P), and tau = J_v^T f makes the arm apply f at P. So when the measured force is below the desired one, e > 0
/// and the arm presses harder. The paper writes -J^T(...): its F is the force on the sensor, the opposite sign.
/// The paper also prints K_I times the integral outside J^T; a force cannot be added to a torque, so here the
/// integral is mapped through J^T too. Anti-windup: a sample that would push |I| past integral_limit is stored
/// clipped, so the window stays exact and the integral never exceeds the limit. Disabled (enable < 0.5): zero
/// torque, the window is cleared.
class ForceController final : public LeafSystem {
 public:
  ForceController(const ForceControllerConfig& config, std::shared_ptr<const RobotModel> model);
  const ForceControllerConfig& config() const { return config_; }
  int window_samples() const { return window_; }

  const VectorInputPort& encoders_port() const { return in_enc_; }
  const VectorInputPort& force_port() const { return in_f_; }
  const VectorInputPort& force_d_port() const { return in_fd_; }
  const VectorInputPort& enable_port() const { return in_enable_; }
  const VectorOutputPort& tau_port() const { return tau_out_; }
  const VectorOutputPort& integral_port() const { return integral_out_; }

 private:
  void Update(const LeafContext& c, State& next) const;

  ForceControllerConfig config_;
  RobotModelAccess model_;
  double dt_ = 0.002;
  int window_ = 1;
  VectorInputPort in_enc_, in_f_, in_fd_, in_enable_;
  VectorOutputPort tau_out_, integral_out_;
  // Discrete state: the torque, the windowed integral, the ring's next index and its window_samples() samples of 3.
  DiscreteStateSlot<7> tau_;
  DiscreteStateSlot<3> integral_;
  DiscreteStateSlot<1> index_;
  DiscreteStateSlot<> window_buffer_;
};

}  // namespace palpate
