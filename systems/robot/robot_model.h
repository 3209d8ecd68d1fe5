#pragma once
// RobotModel: the robot as the controllers see it (docs/architecture.md). The controllers include this, never plant/,
// so one controller diagram runs in simulation and on hardware. Implementations:
//   - DhRobotModel (systems/robot/dh_robot_model.h): allocation-free Eigen, recursive Newton-Euler and composite
//     rigid bodies from DH and inertial parameters; what the controllers use.
//   - SimbodyRobotModel (plant/simbody_robot_model.h): the same model through Simbody (allocates; for checks).
//
// Conventions: world frame W = the arm's base frame 0. Frame Jacobians J_WF are 6 x n, rows [angular; linear], the
// spatial velocity of frame F's origin expressed in W: V_WF = J_WF v. Bias torques h = C(q, v) v + g(q), so that
// tau = M vdot + h. All queries refer to the state set last by SetState().

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace palpate {

class RobotModel {
 public:
  virtual ~RobotModel() = default;

  virtual int num_joints() const = 0;
  /// Frames: 0 is the base (W); 1..n are the links' DH frames; further frames are fixed to links (hand, finger,
  /// BioTac frame "biotac" B, facet frame "facet" P, ...). Returns -1 if there is no frame of that name.
  virtual int num_frames() const = 0;
  virtual int FrameIndex(const std::string& name) const = 0;
  virtual const std::string& FrameName(int frame) const = 0;

  /// Sets q and v for the queries below. Allocation-free.
  virtual void SetState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) = 0;

  /// X_WF, the pose of frame F in W.
  virtual Eigen::Isometry3d CalcFramePose(int frame) const = 0;
  /// J_WF (6 x n, [angular; linear]) at frame F's origin, expressed in W. J must be 6 x num_joints().
  virtual void CalcFrameJacobian(int frame, Eigen::Ref<Eigen::MatrixXd> J) const = 0;
  /// Jdot_WF v: the bias spatial acceleration of frame F (6, [angular; linear]), expressed in W.
  virtual void CalcFrameBiasAcceleration(int frame, Eigen::Ref<Eigen::VectorXd> Jdot_v) const = 0;
  /// M(q), n x n.
  virtual void CalcMassMatrix(Eigen::Ref<Eigen::MatrixXd> M) const = 0;
  /// h(q, v) = C(q, v) v + g(q).
  virtual void CalcBiasTorques(Eigen::Ref<Eigen::VectorXd> h) const = 0;
  /// g(q): the joint torques that hold the arm against gravity.
  virtual void CalcGravityTorques(Eigen::Ref<Eigen::VectorXd> g) const = 0;
};

}  // namespace palpate
