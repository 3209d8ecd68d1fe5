#pragma once
#include <memory>
#include <string>

#include <Eigen/Core>

#include "systems/controllers/controller_math.h"
#include "systems/framework/leaf_system.h"
#include "systems/robot/robot_model.h"

namespace palpate {

struct OperationalSpaceControllerConfig {
  double rate_hz = 500.0;
  std::string frame_name = "facet";                       ///< the control frame (x = its pose)
  Eigen::Vector3d K_x = Eigen::Vector3d::Constant(20.0);  ///< position gain of equation 4 (1/s)
  Eigen::Vector3d K_o = Eigen::Vector3d::Constant(20.0);  ///< orientation gain of equation 1 (1/s)
  Vector7d K_post = Vector7d::Constant(2.0);              ///< null-space posture gain (1/s)
  /// Default posture q_post; NaN (the default): the joint angles of the first tick.
  Vector7d q_post = Vector7d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Joint PD of equation 3 (libbarrett's defaults, wam7_control_libbarrett.csv).
  Vector7d K_p = (Vector7d() << 900, 2500, 600, 500, 50, 50, 8).finished();
  Vector7d K_d = (Vector7d() << 10, 20, 5, 2, 0.5, 0.5, 0.05).finished();
  /// Damped least squares J+ = J^T (J J^T + lambda^2 I)^-1 with lambda^2 = lambda_max^2 (1 - (s_min / s_0)^2) when
  /// the smallest singular value s_min of J falls below s_0 (Nakamura-Hanafusa / Chiaverini), 0 otherwise.
  double damping_max = 0.05;
  double singular_threshold = 0.03;
  double qddot_cutoff_hz = 25.0;     ///< low-pass on the differentiated qdot_d
  double max_joint_speed = 2.0;      ///< |qdot_d| clamp (rad/s)
  double max_tracking_error = 0.15;  ///< |q_d - q| clamp (rad): q_d cannot run away from a blocked arm
};

/// The seed paper's velocity-based operational-space controller with inverse dynamics (equations 3-4, after
/// Nakanishi et al. 2008), with equation 1 for the orientation.
///
///   [ encoders (q; qdot, 14) ] ->                                 -> [ tau (7) = tau_arm,p        ]
///   [ position_d (3, W)      ] ->                                 -> [ qdot_d (7)                 ]
///   [ velocity_d (3, W)      ] -> OperationalSpaceController      -> [ task_error (6): e_o; p_d-p ]
///   [ orientation_d (4)      ] ->   (discrete, rate)
///   [ omega_d (3, W)         ] ->
///   [ compliant_axis (3, W)  ] ->
///
///   xdot_r  = [omega_d - K_o e_o ; v_d + K_x (p_d - p)]                     (equations 1, 2 and 4's task part)
///   qdot_d  = J+ xdot_r + K_post (I - J+ J)(q_post - q)                    (equation 4)
///   q_d    += qdot_d dt,  qddot_d = lowpass((qdot_d - qdot_d,prev) / dt)   (the paper's numerical int./diff.)
///   tau     = M qddot_d + h + K_p (q_d - q) + K_d (qdot_d - qdot)          (equation 3)
/// Force direction (hybrid force/position, so that this controller and the ForceController do not fight): when
/// compliant_axis n is non-zero, the position error along n is dropped from xdot_r, and the Cartesian force that
/// K_p (q_d - q) would exert along n at the control frame (f = J^{+T} tau) is removed from the torque. The damping
/// K_d (qdot_d - qdot) stays, which damps the pressing motion. The supervisor also sets p_d's component along n to
/// the measured position, so its logged p_d is what is tracked.
/// No pose yet: an orientation_d of zero norm means the upstream blocks have not ticked (at t = 0 every block reads
/// the others' initial outputs); the controller then holds the measured pose (zero task error) instead of servoing
/// to a garbage target. The supervisor and the servo start with a zero quaternion for this reason.
/// The tick is allocation-free (fixed-size Eigen: 6 x 7 Jacobian, 6 x 6 LDLT and eigen-solver).
class OperationalSpaceController final : public LeafSystem {
 public:
  OperationalSpaceController(const OperationalSpaceControllerConfig& config, std::shared_ptr<const RobotModel> model);
  const OperationalSpaceControllerConfig& config() const { return config_; }

  const VectorInputPort& encoders_port() const { return in_enc_; }
  const VectorInputPort& position_d_port() const { return in_p_; }
  const VectorInputPort& velocity_d_port() const { return in_v_; }
  const VectorInputPort& orientation_d_port() const { return in_q_; }
  const VectorInputPort& omega_d_port() const { return in_w_; }
  const VectorInputPort& compliant_axis_port() const { return in_axis_; }
  const VectorOutputPort& tau_port() const { return tau_out_; }
  const VectorOutputPort& qdot_d_port() const { return qdot_d_out_; }
  const VectorOutputPort& task_error_port() const { return task_error_out_; }

  /// The discrete state, by name.
  struct StateSlots {
    DiscreteStateSlot<7> q_d, qdot_d, qddot_d, tau, q_post;
    DiscreteStateSlot<6> task_error;  ///< e_o (3), e_p (3)
    DiscreteStateSlot<1> initialized;
  };
  const StateSlots& state_slots() const { return x_; }

 private:
  void Update(const LeafContext& c, State& next) const;

  OperationalSpaceControllerConfig config_;
  RobotModelAccess model_;
  double dt_ = 0.002;
  VectorInputPort in_enc_, in_p_, in_v_, in_q_, in_w_, in_axis_;
  VectorOutputPort tau_out_, qdot_d_out_, task_error_out_;
  StateSlots x_;
};

}  // namespace palpate
