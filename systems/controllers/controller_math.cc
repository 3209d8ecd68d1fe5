#include "systems/controllers/controller_math.h"

#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q) {
  if (q.w() < 0.0) return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
  return q;
}

Eigen::Vector3d QuaternionError(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_d_in) {
  Eigen::Quaterniond q_d = q_d_in;
  if (q.coeffs().dot(q_d_in.coeffs()) < 0.0) q_d.coeffs() = -q_d_in.coeffs();
  const double eta = q.w(), eta_d = q_d.w();
  const Eigen::Vector3d eps = q.vec(), eps_d = q_d.vec();
  return eta_d * eps - eta * eps_d + eps_d.cross(eps);
}

Eigen::Matrix3d LocalPitchRoll(double beta, double gamma) {
  return (Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(gamma, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

RobotModelAccess::RobotModelAccess(std::shared_ptr<const RobotModel> model, const std::string& frame_name,
                                   const std::string& who)
    : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument(who + ": the RobotModel is null; pass the arm's model (DhRobotModel)");
  if (model_->num_joints() != kArmJoints)
    throw std::invalid_argument(
        fmt::format("{}: the RobotModel has {} joints; the controllers are written for the "
                    "{}-joint WAM",
                    who, model_->num_joints(), kArmJoints));
  frame_ = model_->FrameIndex(frame_name);
  if (frame_ < 0)
    throw std::invalid_argument(
        fmt::format("{}: the RobotModel has no frame \"{}\" (config field frame_name); "
                    "use one of its named frames, e.g. \"facet\"",
                    who, frame_name));
  mutable_ = const_cast<RobotModel*>(model_.get());  // see the class comment: SetState refreshes a workspace
}

void RobotModelAccess::Update(const Eigen::Ref<const Vector7d>& q, const Eigen::Ref<const Vector7d>& v,
                              Eigen::Isometry3d* X_WF, Matrix67d* J_WF) const {
  mutable_->SetState(q, v);
  if (X_WF) *X_WF = mutable_->CalcFramePose(frame_);
  if (J_WF) mutable_->CalcFrameJacobian(frame_, *J_WF);
}

}  // namespace palpate
