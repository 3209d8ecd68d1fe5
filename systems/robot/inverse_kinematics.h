#pragma once
// SolveInverseKinematics: damped least squares (Levenberg-Marquardt style) on the 6-D pose error of one frame of a
// RobotModel, with an optional null-space pull toward a rest posture and clamping to joint limits. For setting up
// poses offline (e.g. the pressing pose); it allocates and is not meant for a control tick.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/robot/robot_model.h"

namespace palpate {

struct IkOptions {
  int max_iterations = 500;
  double damping = 1e-2;         ///< lambda of J^T (J J^T + lambda^2 I)^-1
  double tolerance = 1e-12;      ///< on |rotation error (rad)| + |position error (m)|
  double max_step = 0.2;         ///< rad per iteration, per joint
  double nullspace_gain = 0.1;   ///< pull toward q_rest in J's null space (0: none)
  Eigen::VectorXd q_rest;        ///< empty: the seed
  Eigen::VectorXd q_min, q_max;  ///< empty: no limits
};

struct IkResult {
  Eigen::VectorXd q;
  bool converged = false;
  int iterations = 0;
  double rotation_error = 0.0;  ///< rad
  double position_error = 0.0;  ///< m
};

/// Finds q with X_WF(q) = X_WF_target for frame `frame` of `model`, starting from q_seed. The model's state is
/// left at the result (v = 0).
IkResult SolveInverseKinematics(RobotModel& model, int frame, const Eigen::Isometry3d& X_WF_target,
                                const Eigen::VectorXd& q_seed, const IkOptions& options = IkOptions{});

}  // namespace palpate
