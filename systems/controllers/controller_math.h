#pragma once
// Small shared pieces of the controllers: the 7-joint arm's fixed-size Eigen types, the quaternion orientation
// error of the seed paper's equation 2, the local pitch/roll rotation of Table 1, and access to the RobotModel
// workspace. Everything here is allocation-free.

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/robot/robot_model.h"

namespace palpate {

/// The controllers are written for the 7-joint WAM with fixed-size Eigen (allocation-free ticks).
inline constexpr int kArmJoints = 7;
using Vector7d = Eigen::Matrix<double, kArmJoints, 1>;
using Matrix7d = Eigen::Matrix<double, kArmJoints, kArmJoints>;
using Matrix67d = Eigen::Matrix<double, 6, kArmJoints>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The quaternion with its scalar made non-negative (q and -q are the same rotation; docs/conventions.md).
Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q);

/// Equation 2: e_o = eta_d eps - eta eps_d + eps_d x eps, for the current orientation q = (eta, eps) and the desired
/// q_d = (eta_d, eps_d), both of a frame in W. It is the vector part of q q_d^*, i.e. sin(theta/2) times the axis (in
/// W) of the rotation that carries the desired orientation to the current one, so omega = -K_o e_o (equation 1)
/// turns the frame toward the desired one. The paper's [eps_d x] matrix is the usual skew matrix, so
/// [eps_d x] eps is Eigen's eps_d.cross(eps).
/// Sign ambiguity: q and -q are one rotation, but the formula flips with either sign. The error is evaluated with
/// q_d replaced by -q_d when q . q_d < 0, so it always describes the short way round (angle <= pi) and both
/// representations give one error.
Eigen::Vector3d QuaternionError(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_d);

/// Table 1's R_local(beta, gamma) in the facet frame P: pitch beta about y_P, then roll gamma about x_P, both in the
/// fingertip's own (moving) frame: R_local = Ry(beta) Rx(gamma). With z_P pointing into the object, +beta moves the
/// -x_P side (E8) deeper and +gamma the +y_P side (E7) deeper (docs/conventions.md, "Table 1").
Eigen::Matrix3d LocalPitchRoll(double beta, double gamma);

/// The RobotModel a controller block queries. RobotModel::SetState is non-const, but setting the state of the
/// model only refreshes its kinematic workspace (it does not change the robot), so the blocks take the model as
/// shared_ptr<const RobotModel> and set its state before every query. The blocks of one diagram may share one model
/// because a context's events run one after another; two contexts ticking in parallel threads need two models.
class RobotModelAccess {
 public:
  /// Throws std::invalid_argument (naming `who`) if model is null, has not 7 joints, or has no frame `frame_name`.
  RobotModelAccess(std::shared_ptr<const RobotModel> model, const std::string& frame_name, const std::string& who);

  /// Sets q, v and returns the pose of the control frame and its 6 x 7 Jacobian ([angular; linear], in W).
  void Update(const Eigen::Ref<const Vector7d>& q, const Eigen::Ref<const Vector7d>& v, Eigen::Isometry3d* X_WF,
              Matrix67d* J_WF) const;
  RobotModel& model() const { return *mutable_; }
  int frame() const { return frame_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  RobotModel* mutable_ = nullptr;
  int frame_ = -1;
};

}  // namespace palpate
