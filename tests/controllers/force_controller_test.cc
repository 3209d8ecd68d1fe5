#include "systems/controllers/force_controller.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "tests/controllers/test_robot.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using V7 = Eigen::Matrix<double, 7, 1>;

struct ForceRig {
  ForceRig(const ForceControllerConfig& config, const V7& q = V7::Zero())
      : robot(std::make_shared<test::CartesianTestRobot>()), fc(config, robot), ctx(fc.CreateDefaultContext()) {
    Eigen::VectorXd enc = Eigen::VectorXd::Zero(14);
    enc.head<7>() = q;
    ctx->FixInputPort(fc.input("encoders").index, enc);
    Set(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    Enable(true);
  }
  void Set(const Eigen::Vector3d& F, const Eigen::Vector3d& F_d) {
    ctx->FixInputPort(fc.input("force").index, Eigen::VectorXd(F));
    ctx->FixInputPort(fc.input("force_d").index, Eigen::VectorXd(F_d));
  }
  void Enable(bool on) { ctx->FixInputPort(fc.input("enable").index, Eigen::VectorXd::Constant(1, on)); }
  void Tick(int n = 1) {
    for (int i = 0; i < n; ++i) test::TickAll(*ctx, t += 0.002);
  }
  V7 tau() { return ctx->EvalVectorOutput(fc.output("tau").index); }
  Eigen::Vector3d integral() { return ctx->EvalVectorOutput(fc.output("integral").index); }
  std::shared_ptr<test::CartesianTestRobot> robot;
  ForceController fc;
  std::unique_ptr<Context> ctx;
  double t = 0;
};

// Measured force below the desired one must press harder: at q = 0 the facet frame's z is z_W, joint 3 moves
// along z, so the torque (a force, for this prismatic joint) on joint 3 must be positive, the error itself.
TEST(ForceController, PressesHarderWhenForceIsBelowTarget) {
  ForceControllerConfig config;
  config.K_F = Eigen::Vector3d::Constant(2.0);
  config.K_I.setZero();
  config.feedforward = false;
  ForceRig rig(config);
  rig.Set(Eigen::Vector3d(0, 0, 6), Eigen::Vector3d(0, 0, 10));
  rig.Tick();
  V7 expected = V7::Zero();
  expected[2] = 2.0 * 4.0;
  EXPECT_NEAR((rig.tau() - expected).norm(), 0, 1e-12) << rig.tau().transpose();
  rig.Set(Eigen::Vector3d(0, 0, 12), Eigen::Vector3d(0, 0, 10));  // too much: back off
  rig.Tick();
  EXPECT_NEAR(rig.tau()[2], -4.0, 1e-12);
  // With feedforward the command is F_des + K_F e.
  config.feedforward = true;
  ForceRig ff(config);
  ff.Set(Eigen::Vector3d(0, 0, 6), Eigen::Vector3d(0, 0, 10));
  ff.Tick();
  EXPECT_NEAR(ff.tau()[2], 10 + 8, 1e-12);
}

TEST(ForceController, ForceIsRotatedIntoTheJacobianFrame) {
  V7 q = V7::Zero();
  q[5] = M_PI / 2;  // R_WP = Rz(90 deg): x_P = y_W
  ForceControllerConfig config;
  config.K_I.setZero();
  config.feedforward = false;
  ForceRig rig(config, q);
  rig.Set(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.5, 0, 0));  // error along x_P
  rig.Tick();
  EXPECT_NEAR(rig.tau()[1], 1.5, 1e-12);  // joint 2 moves along y_W
  EXPECT_NEAR(rig.tau()[0], 0.0, 1e-12);
  EXPECT_NEAR(rig.tau()[6], 0.0, 1e-12);
}

// Equation 5's integral runs over a window Delta t: a constant error integrates for Delta t, then stays; when the
// error stops, the integral falls as the old samples leave the window.
TEST(ForceController, IntegralWindow) {
  ForceControllerConfig config;
  config.K_F.setZero();
  config.K_I = Eigen::Vector3d::Constant(3.0);
  config.feedforward = false;
  config.window_s = 0.1;  // 50 ticks
  config.integral_limit = Eigen::Vector3d::Constant(100);
  ForceRig rig(config);
  EXPECT_EQ(rig.fc.window_samples(), 50);
  rig.Set(Eigen::Vector3d(0, 0, 9), Eigen::Vector3d(0, 0, 10));  // e = 1 N
  rig.Tick(30);
  EXPECT_NEAR(rig.integral().z(), 30 * 0.002, 1e-12);
  EXPECT_NEAR(rig.tau()[2], 3.0 * 0.06, 1e-12);
  rig.Tick(20);
  EXPECT_NEAR(rig.integral().z(), 0.1, 1e-12);
  rig.Tick(100);
  EXPECT_NEAR(rig.integral().z(), 0.1, 1e-12);                    // the window: 1 N x 0.1 s, no more
  rig.Set(Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(0, 0, 10));  // e = 0
  rig.Tick(25);
  EXPECT_NEAR(rig.integral().z(), 0.05, 1e-12);
  rig.Tick(25);
  EXPECT_NEAR(rig.integral().z(), 0.0, 1e-12);
}

TEST(ForceController, AntiWindup) {
  ForceControllerConfig config;
  config.K_F.setZero();
  config.K_I = Eigen::Vector3d::Constant(1.0);
  config.feedforward = false;
  config.window_s = 1.0;
  config.integral_limit = Eigen::Vector3d::Constant(0.03);
  ForceRig rig(config);
  rig.Set(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1));  // e = 1 N: would reach 1 N s in the window
  rig.Tick(200);
  EXPECT_NEAR(rig.integral().z(), 0.03, 1e-12);  // clamped
  // On reversal it unwinds at once (a wound-up window would keep rising for a while): 5 ticks of -1 N.
  rig.Set(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, 1));
  rig.Tick(5);
  EXPECT_NEAR(rig.integral().z(), 0.02, 1e-12);
  rig.Tick(100);
  EXPECT_NEAR(rig.integral().z(), -0.03, 1e-12);
  // Disabling clears the window and the torque.
  rig.Enable(false);
  rig.Tick();
  EXPECT_EQ(rig.integral().norm(), 0.0);
  EXPECT_EQ(rig.tau().norm(), 0.0);
}

TEST(ForceController, NonFiniteForceGivesNoTorqueAndNoAllocation) {
  ForceRig rig({});
  rig.Set(Eigen::Vector3d(0, 0, NAN), Eigen::Vector3d(0, 0, 1));
  rig.Tick();
  EXPECT_TRUE(rig.tau().allFinite());
  EXPECT_TRUE(rig.integral().allFinite());
  rig.Set(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 2));
  test::AllocationCounter counter;
  rig.Tick(10);
  (void)rig.tau();
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace palpate
