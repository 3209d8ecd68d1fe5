#include "systems/controllers/operational_space_controller.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "tests/controllers/test_robot.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using V7 = Eigen::Matrix<double, 7, 1>;

struct OscRig {
  OscRig(const OperationalSpaceControllerConfig& config, const V7& q, const V7& v = V7::Zero())
      : robot(std::make_shared<test::CartesianTestRobot>()), osc(config, robot), ctx(osc.CreateDefaultContext()) {
    Eigen::VectorXd enc(14);
    enc << q, v;
    ctx->FixInputPort(osc.input("encoders").index, enc);
    robot->SetState(q, v);
    const Eigen::Isometry3d X = robot->CalcFramePose(1);
    SetPose(X.translation(), Eigen::Quaterniond(X.rotation()));
    Set("velocity_d", Eigen::Vector3d::Zero());
    Set("omega_d", Eigen::Vector3d::Zero());
    Set("compliant_axis", Eigen::Vector3d::Zero());
  }
  void Set(const char* port, const Eigen::VectorXd& value) { ctx->FixInputPort(osc.input(port).index, value); }
  void SetPose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    Set("position_d", p);
    Set("orientation_d", Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
  }
  void Tick() { test::TickAll(*ctx, t += 0.002); }
  V7 Out(const char* port) { return ctx->EvalVectorOutput(osc.output(port).index); }
  std::shared_ptr<test::CartesianTestRobot> robot;
  OperationalSpaceController osc;
  std::unique_ptr<Context> ctx;
  double t = 0;
};

OperationalSpaceControllerConfig HandConfig() {
  OperationalSpaceControllerConfig c;
  c.K_x = Eigen::Vector3d::Constant(10);
  c.K_o = Eigen::Vector3d::Constant(10);
  c.K_post = V7::Constant(2);
  c.K_p << 100, 200, 300, 400, 500, 600, 700;
  c.K_d << 1, 2, 3, 4, 5, 6, 7;
  return c;
}

// Derived by hand. At q = (0.1, 0, ..., 0) the Jacobian is [0 0 0 I3 0 ; I3 0 0 0 e_x] (angular rows first), so
// J J^T = diag(1, 1, 1, 2, 1, 1) and J+ splits an x velocity equally between q1 and q7; the null space is
// (1, 0, 0, 0, 0, 0, -1) / sqrt(2).
//   p_d - p = (0.01, 0.02, -0.01), K_x = 10            -> v = (0.1, 0.2, -0.1)
//   q_d = Rz(0.02): e_o = vec(q q_d^*) = -sin(0.01) z  -> omega = 10 sin(0.01) z
//   q_post - q = 0.2 e7, K_post = 2: z = 0.4 e7; (I - J+J) z = (-0.2, 0, 0, 0, 0, 0, 0.2)
//   qdot_d = (0.05 - 0.2, 0.2, -0.1, 0, 0, 10 sin(0.01), 0.05 + 0.2)
// First tick: q_d = q + qdot_d dt, qddot_d = 0 (no acceleration spike), v = 0:
//   tau = h0 + K_p (qdot_d dt) + K_d qdot_d.
TEST(OperationalSpaceController, TorquesOfAHandDerivedCase) {
  V7 q = V7::Zero();
  q[0] = 0.1;
  OperationalSpaceControllerConfig config = HandConfig();
  config.q_post = q;
  config.q_post[6] += 0.2;
  OscRig rig(config, q);
  rig.SetPose(Eigen::Vector3d(0.11, 0.02, -0.01),
              Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ())));
  rig.Tick();
  V7 qdot_d;
  qdot_d << 0.05 - 0.2, 0.2, -0.1, 0, 0, 10 * std::sin(0.01), 0.05 + 0.2;
  EXPECT_NEAR((rig.Out("qdot_d") - qdot_d).norm(), 0, 1e-12) << rig.Out("qdot_d").transpose();
  const double dt = 0.002;
  const V7 tau = rig.robot->h0_ + config.K_p.cwiseProduct(qdot_d * dt) + config.K_d.cwiseProduct(qdot_d);
  EXPECT_NEAR((rig.Out("tau") - tau).norm(), 0, 1e-10) << rig.Out("tau").transpose() << "\n" << tau.transpose();
  // Second tick, same inputs: q_d has advanced another step, qdot_d unchanged, still no acceleration.
  rig.Tick();
  const V7 tau2 = rig.robot->h0_ + config.K_p.cwiseProduct(qdot_d * 2 * dt) + config.K_d.cwiseProduct(qdot_d);
  EXPECT_NEAR((rig.Out("tau") - tau2).norm(), 0, 1e-10);
  // A step of 0.1 m/s in v_d,y: qdot_d,2 jumps by 0.1 and qddot_d,2 = alpha 0.1 / dt (first-order low-pass),
  // so tau_2 gains M_22 alpha 0.1 / dt.
  rig.Set("velocity_d", Eigen::Vector3d(0, 0.1, 0));
  rig.Tick();
  const double tf = 1.0 / (2 * M_PI * config.qddot_cutoff_hz), alpha = dt / (tf + dt);
  V7 qdot_d3 = qdot_d;
  qdot_d3[1] += 0.1;
  V7 tau3 = rig.robot->h0_ + config.K_p.cwiseProduct(qdot_d * 2 * dt + qdot_d3 * dt) + config.K_d.cwiseProduct(qdot_d3);
  tau3[1] += rig.robot->mass_[1] * alpha * 0.1 / dt;
  EXPECT_NEAR((rig.Out("tau") - tau3).norm(), 0, 1e-9) << rig.Out("tau").transpose() << "\n" << tau3.transpose();
}

TEST(OperationalSpaceController, NullSpaceTermLeavesTheTaskUntouched) {
  V7 q;
  q << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.05;
  OperationalSpaceControllerConfig a = HandConfig(), b = HandConfig();
  a.q_post = q;  // no posture pull
  b.q_post = q + (V7() << 0.3, -0.2, 0.1, 0.4, -0.3, 0.2, -0.5).finished();
  OscRig ra(a, q), rb(b, q);
  for (OscRig* r : {&ra, &rb}) {
    r->SetPose(Eigen::Vector3d(0.2, -0.15, 0.31),
               Eigen::Quaterniond(r->robot->CalcFramePose(1).rotation()) *
                   Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 3).normalized())));
    r->Tick();
  }
  const V7 d = rb.Out("qdot_d") - ra.Out("qdot_d");
  Eigen::Matrix<double, 6, 7> J;
  ra.robot->SetState(q, V7::Zero());
  ra.robot->CalcFrameJacobian(1, J);
  EXPECT_GT(d.norm(), 0.1);          // the posture term moves the joints ...
  EXPECT_LT((J * d).norm(), 1e-12);  // ... without moving the task
  EXPECT_GT((J * ra.Out("qdot_d")).norm(), 0.1);
}

TEST(OperationalSpaceController, CompliantAxisDropsStiffnessAlongIt) {
  V7 q;
  q << 0.1, -0.2, 0.3, 0.2, -0.1, 0.3, 0.0;
  OperationalSpaceControllerConfig config = HandConfig();
  config.q_post = q;
  OscRig rig(config, q);
  const Eigen::Vector3d n = Eigen::Vector3d(0, 0.6, 0.8);
  rig.robot->SetState(q, V7::Zero());
  const Eigen::Isometry3d X = rig.robot->CalcFramePose(1);
  rig.SetPose(X.translation() + 0.05 * n + Eigen::Vector3d(0.01, 0, 0), Eigen::Quaterniond(X.rotation()));
  rig.Set("compliant_axis", 2.0 * n);  // any length: it is normalized
  rig.Set("velocity_d", 0.1 * n);      // a velocity along n passes: q_d then moves along n
  rig.Tick();
  Eigen::Matrix<double, 6, 7> J;
  rig.robot->CalcFrameJacobian(1, J);
  // Task velocity: the position error along n is dropped, the one across it (x) and v_d stay.
  const Eigen::Matrix<double, 6, 1> xdot = J * rig.Out("qdot_d");
  EXPECT_NEAR((xdot.tail<3>() - (0.1 * n + Eigen::Vector3d(0.1, 0, 0))).norm(), 0, 1e-12);
  rig.Tick();
  // The position-feedback torque exerts no force along n: f = (J J^T)^-1 J tau_kp.
  const auto x = rig.ctx->discrete_state();
  const auto& slots = rig.osc.state_slots();
  const V7 q_d = slots.q_d(x), qdot_d = slots.qdot_d(x), qddot = slots.qddot_d(x);
  const V7 tau_kp =
      rig.Out("tau") - rig.robot->mass_.cwiseProduct(qddot) - rig.robot->h0_ - config.K_d.cwiseProduct(qdot_d);
  const Eigen::Matrix<double, 6, 1> f = (J * J.transpose()).ldlt().solve(J * tau_kp);
  EXPECT_NEAR(n.dot(f.tail<3>()), 0, 1e-9);
  EXPECT_GT(f.tail<3>().norm(), 1e-3);  // but it does push across n, where q_d - q has a component
  EXPECT_GT((J * (q_d - q)).tail<3>().dot(n), 1e-4);
}

TEST(OperationalSpaceController, DampedNearSingularity) {
  V7 q = V7::Zero();
  q[4] = M_PI / 2;  // Ry(90 deg): the angular columns of q4 and q6 align (gimbal lock), J loses rank
  OperationalSpaceControllerConfig config = HandConfig();
  config.q_post = q;
  OscRig rig(config, q);
  rig.robot->SetState(q, V7::Zero());
  const Eigen::Isometry3d X = rig.robot->CalcFramePose(1);
  rig.SetPose(X.translation(), Eigen::Quaterniond(X.rotation()));
  rig.Set("omega_d", Eigen::Vector3d(0.1, 0.05, 0.0));  // includes the lost direction
  rig.Tick();
  const V7 qdot_d = rig.Out("qdot_d");
  EXPECT_TRUE(qdot_d.allFinite());
  EXPECT_LE(qdot_d.cwiseAbs().maxCoeff(), config.max_joint_speed + 1e-12);
  EXPECT_TRUE(rig.Out("tau").allFinite());
}

TEST(OperationalSpaceController, TickAllocatesNothing) {
  V7 q;
  q << 0.1, -0.2, 0.3, 0.2, -0.1, 0.3, 0.0;
  OscRig rig(HandConfig(), q);
  rig.Set("compliant_axis", Eigen::Vector3d(0, 0, 1));
  rig.Tick();
  test::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) rig.Tick();
  (void)rig.ctx->EvalVectorOutput(rig.osc.output("tau").index);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace palpate
