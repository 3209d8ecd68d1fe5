#pragma once
// Test helpers for the controller tests: a 7-joint RobotModel whose kinematics are simple enough to derive the
// controllers' answers by hand, and a tick helper for lone blocks and diagrams.
//
// CartesianTestRobot: joints 1-3 translate the tool frame "facet" along x, y, z of W, joint 7 translates it along
// x too (a redundant joint: the null space of the task is q1dot = -q7dot), and joints 4-6 turn it,
// R_WF = Rz(q6) Ry(q5) Rx(q4). M is a constant diagonal, h = h0 + c v. Not a physical arm: the point is that J,
// J+ and the null space are known in closed form.

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/framework/compiled_model.h"
#include "systems/framework/context.h"
#include "systems/robot/robot_model.h"

namespace palpate::test {

class CartesianTestRobot final : public RobotModel {
 public:
  using Vector7d = Eigen::Matrix<double, 7, 1>;
  CartesianTestRobot() {
    mass_ << 2, 3, 4, 0.5, 0.6, 0.7, 1.5;
    h0_ << 1, -2, 30, 0.1, 0.2, -0.3, 0.5;
    q_.setZero();
    v_.setZero();
  }
  int num_joints() const override { return 7; }
  int num_frames() const override { return 2; }
  int FrameIndex(const std::string& name) const override { return name == "base" ? 0 : (name == "facet" ? 1 : -1); }
  const std::string& FrameName(int frame) const override { return frame == 0 ? base_ : facet_; }
  void SetState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) override {
    q_ = q;
    v_ = v;
  }
  Eigen::Isometry3d CalcFramePose(int frame) const override {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (frame == 0) return X;
    X.translation() << q_[0] + q_[6], q_[1], q_[2];
    X.linear() =
        (Eigen::AngleAxisd(q_[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(q_[4], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(q_[3], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return X;
  }
  void CalcFrameJacobian(int frame, Eigen::Ref<Eigen::MatrixXd> J) const override {
    J.setZero();
    if (frame == 0) return;
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(q_[5], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(q_[4], Eigen::Vector3d::UnitY()).toRotationMatrix();
    J.block<3, 1>(0, 3) = Rz * Ry * Eigen::Vector3d::UnitX();
    J.block<3, 1>(0, 4) = Rz * Eigen::Vector3d::UnitY();
    J.block<3, 1>(0, 5) = Eigen::Vector3d::UnitZ();
    J(3, 0) = 1;
    J(4, 1) = 1;
    J(5, 2) = 1;
    J(3, 6) = 1;
  }
  void CalcFrameBiasAcceleration(int, Eigen::Ref<Eigen::VectorXd> a) const override { a.setZero(); }
  void CalcMassMatrix(Eigen::Ref<Eigen::MatrixXd> M) const override { M = mass_.asDiagonal(); }
  void CalcBiasTorques(Eigen::Ref<Eigen::VectorXd> h) const override { h = h0_ + 0.5 * v_; }
  void CalcGravityTorques(Eigen::Ref<Eigen::VectorXd> g) const override { g = h0_; }

  Vector7d mass_, h0_;

 private:
  Vector7d q_, v_;
  std::string base_ = "base", facet_ = "facet";
};

/// Runs every periodic update of a root context at time t (all blocks here share one rate).
inline void TickAll(Context& ctx, double t) {
  ctx.SetTime(t);
  const auto& ev = ctx.model().periodic_events;
  ctx.RunUpdates(ev.data(), static_cast<int>(ev.size()));
}

/// q of the CartesianTestRobot whose tool frame has pose X (inverse of its kinematics, q7 = 0).
inline Eigen::Matrix<double, 7, 1> CartesianTestRobotIk(const Eigen::Isometry3d& X) {
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
  q.head<3>() = X.translation();
  const Eigen::Vector3d zyx = X.rotation().eulerAngles(2, 1, 0);
  q[5] = zyx[0];
  q[4] = zyx[1];
  q[3] = zyx[2];
  return q;
}

}  // namespace palpate::test
