#pragma once
// SimbodyRobotModel: the RobotModel of the WAM computed by Simbody (calcM, calcFrameJacobian,
// calcBiasForFrameJacobian, calcResidualForceIgnoringConstraints) from the same WamConfig as the plant, with the
// tool bodies as separate welded bodies. It allocates inside Simbody (about 25 allocations per calcM, 34 per
// calcFrameJacobian), so controllers use DhRobotModel; this one is the cross-check (simbody_robot_model_test) and
// the benchmark's reference. Frames: "base", "link1".."link7", then "hand", "finger_tip", "biotac", "facet".

#include <memory>
#include <string>

#include "systems/robot/robot_model.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {

class SimbodyRobotModel final : public RobotModel {
 public:
  explicit SimbodyRobotModel(const WamConfig& config);
  ~SimbodyRobotModel() override;

  int num_joints() const override { return 7; }
  int num_frames() const override;
  int FrameIndex(const std::string& name) const override;
  const std::string& FrameName(int frame) const override;

  void SetState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) override;
  Eigen::Isometry3d CalcFramePose(int frame) const override;
  void CalcFrameJacobian(int frame, Eigen::Ref<Eigen::MatrixXd> J) const override;
  void CalcFrameBiasAcceleration(int frame, Eigen::Ref<Eigen::VectorXd> Jdot_v) const override;
  void CalcMassMatrix(Eigen::Ref<Eigen::MatrixXd> M) const override;
  void CalcBiasTorques(Eigen::Ref<Eigen::VectorXd> h) const override;
  void CalcGravityTorques(Eigen::Ref<Eigen::VectorXd> g) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace palpate
