#include "systems/controllers/orientation_servo.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "systems/controllers/controller_math.h"
#include "systems/sensors/biotac_frame.h"
#include "tests/controllers/test_robot.h"

namespace palpate {
namespace {

struct ServoRig {
  explicit ServoRig(OrientationServoConfig config = {},
                    Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero())
      : robot(std::make_shared<test::CartesianTestRobot>()), servo(config, robot), ctx(servo.CreateDefaultContext()) {
    enc.head<7>() = q;
    ctx->FixInputPort(servo.input("encoders").index, enc);
    SetFrame(3000, 3000, 3000, 3000);
    SetEnable(true);
    ctx->FixInputPort(servo.input("orientation_ref").index, Eigen::Vector4d(1, 0, 0, 0));
    ctx->FixInputPort(servo.input("omega_d").index, Eigen::VectorXd(Eigen::Vector3d::Zero()));
  }
  void SetFrame(int e7, int e8, int e9, int e10) {
    BioTacFrame f;
    f.electrodes.fill(3000);
    f.electrodes[6] = e7;
    f.electrodes[7] = e8;
    f.electrodes[8] = e9;
    f.electrodes[9] = e10;
    ctx->FixInputPort(servo.input("frame").index, f);
  }
  void SetEnable(bool on) { ctx->FixInputPort(servo.input("enable").index, Eigen::VectorXd::Constant(1, on)); }
  void Tick() { test::TickAll(*ctx, t += 0.002); }
  Eigen::Vector2d angles() { return ctx->EvalVectorOutput(servo.output("angles").index); }
  Eigen::Quaterniond q_d() {
    const auto y = ctx->EvalVectorOutput(servo.output("orientation_d").index);
    return Eigen::Quaterniond(y[0], y[1], y[2], y[3]);
  }
  std::shared_ptr<test::CartesianTestRobot> robot;
  OrientationServo servo;
  std::unique_ptr<Context> ctx;
  Eigen::VectorXd enc = Eigen::VectorXd::Zero(14);
  double t = 0;
};

constexpr double kStep = 0.01 * M_PI / 180.0;  // the default step

TEST(OrientationServo, PitchStepsFollowE8VsE9) {
  ServoRig rig;
  rig.SetFrame(3000, 3100, 3000, 3000);  // E8 > E9: E8 is the less compressed side
  rig.Tick();
  EXPECT_DOUBLE_EQ(rig.angles()[0], kStep);
  EXPECT_DOUBLE_EQ(rig.angles()[1], 0.0);
  rig.SetFrame(3000, 2900, 3000, 3000);  // E8 < E9
  rig.Tick();
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], -kStep, 1e-15);
}

TEST(OrientationServo, RollStepsFollowE7VsE10) {
  ServoRig rig;
  rig.SetFrame(3100, 3000, 3000, 3000);  // E7 > E10
  for (int i = 0; i < 5; ++i) rig.Tick();
  EXPECT_NEAR(rig.angles()[1], 5 * kStep, 1e-15);
  EXPECT_DOUBLE_EQ(rig.angles()[0], 0.0);
  rig.SetFrame(2000, 3000, 3000, 3000);  // E7 < E10
  for (int i = 0; i < 7; ++i) rig.Tick();
  EXPECT_NEAR(rig.angles()[1], -2 * kStep, 1e-15);
}

TEST(OrientationServo, Deadband) {
  OrientationServoConfig config;
  config.deadband_counts = 10;
  ServoRig rig(config);
  rig.SetFrame(3010, 2990, 3000, 3000);  // |E7-E10| = 10 (in the band), |E8-E9| = 10 (in the band)
  for (int i = 0; i < 3; ++i) rig.Tick();
  EXPECT_EQ(rig.angles()[0], 0.0);
  EXPECT_EQ(rig.angles()[1], 0.0);
  rig.SetFrame(3011, 2989, 3000, 3000);  // 11 counts: out of the band
  rig.Tick();
  EXPECT_DOUBLE_EQ(rig.angles()[0], -kStep);
  EXPECT_DOUBLE_EQ(rig.angles()[1], kStep);
}

// Electrodes rest at different counts (their gains differ): the pairs are compared on changes relative to rest.
TEST(OrientationServo, ComparesChangesRelativeToEachElectrodesRest) {
  OrientationServoConfig config;
  config.roll_balance = 1.0;
  ServoRig rig(config);
  rig.SetEnable(false);
  BioTacFrame f;
  f.electrodes.fill(3000);
  f.electrodes[6] = 3600;  // E7 rests 500 counts above E10
  f.electrodes[9] = 3100;
  for (std::uint32_t k = 1; k <= 60; ++k) {  // the servo learns the resting counts while off
    f.sequence = k;
    rig.ctx->FixInputPort(rig.servo.input("frame").index, f);
    rig.Tick();
  }
  // Both compressed by 10% of rest: raw changes differ by 50 counts (-360 vs -310), relative ones not at all.
  f.electrodes[6] = 3240;
  f.electrodes[9] = 2790;
  f.sequence = 61;
  rig.ctx->FixInputPort(rig.servo.input("frame").index, f);
  rig.SetEnable(true);
  for (int i = 0; i < 5; ++i) rig.Tick();
  EXPECT_EQ(rig.angles()[1], 0.0);
  EXPECT_NEAR(rig.servo.PairDifference(-360, 3600, -310, 3100, 1.0), 0.0, 1e-9);
  // A balance below 1 weighs E10 less: equal relative drops then read as E7 the more compressed (negative).
  EXPECT_NEAR(rig.servo.PairDifference(-360, 3600, -310, 3100, 0.95), (-0.1 + 0.095) * 3350.0, 1e-9);
  // Raw comparison (Table 1 as printed) when normalization is off.
  OrientationServoConfig raw = config;
  raw.normalize_by_rest = false;
  ServoRig raw_rig(raw);
  EXPECT_DOUBLE_EQ(raw_rig.servo.PairDifference(-360, 3600, -310, 3100, 1.0), -50.0);
}

// The servo's purpose (docs/conventions.md, "Table 1"): the less compressed electrode of a pair (the higher count)
// is pressed deeper, i.e. moved along +z_P of the current facet frame, by the desired orientation. Checked in a
// rotated pose.
TEST(OrientationServo, PressesTheLessCompressedSideDeeper) {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.1, 0.2, 0.3, 0.4, -0.3, 1.0, 0;
  const double r = 3.5e-3;  // electrode distance from the facet centre (m)
  struct Case {
    int e7, e8, e9, e10;
    Eigen::Vector3d deeper;  // electrode position in P that must go deeper
  };
  const Case cases[] = {{3000, 3100, 3000, 3000, {-r, 0, 0}},   // E8 > E9: E8 (-x_P) deeper
                        {3000, 3000, 3100, 3000, {r, 0, 0}},    // E9 > E8: E9 (+x_P) deeper
                        {3100, 3000, 3000, 3000, {0, r, 0}},    // E7 > E10: E7 (+y_P) deeper
                        {3000, 3000, 3000, 3100, {0, -r, 0}}};  // E10 > E7: E10 (-y_P) deeper
  for (const Case& k : cases) {
    ServoRig rig({}, q);
    rig.SetFrame(k.e7, k.e8, k.e9, k.e10);
    for (int i = 0; i < 50; ++i) rig.Tick();
    rig.robot->SetState(q, Eigen::VectorXd::Zero(7));
    const Eigen::Isometry3d X_WP = rig.robot->CalcFramePose(1);
    const Eigen::Vector3d z_P = X_WP.rotation().col(2);
    const double depth_now = z_P.dot(X_WP.rotation() * k.deeper);  // 0: the electrode lies in the facet
    const double depth_desired = z_P.dot(rig.q_d().toRotationMatrix() * k.deeper);
    EXPECT_NEAR(depth_now, 0.0, 1e-15);
    // 50 steps of 0.01 deg: r sin(0.5 deg).
    EXPECT_NEAR(depth_desired, r * std::sin(50 * kStep), 1e-9) << k.e7 << " " << k.e8 << " " << k.e9 << " " << k.e10;
    // omega_r turns the facet that way: its component along the turning axis moves the electrode deeper.
    const Eigen::Vector3d w = rig.ctx->EvalVectorOutput(rig.servo.output("omega_r").index);
    EXPECT_GT(z_P.dot(w.cross(X_WP.rotation() * k.deeper)), 0.0);
  }
}

TEST(OrientationServo, ComposesWithLatchedKinematicsAndOutputsEquationOne) {
  Eigen::Matrix<double, 7, 1> q;
  q << 0, 0, 0, 0.2, 0.1, -0.5, 0;
  OrientationServoConfig config;
  config.K_o = Eigen::Vector3d(3, 4, 5);
  ServoRig rig(config, q);
  rig.SetFrame(3050, 3100, 3000, 3000);  // both positive steps
  for (int i = 0; i < 20; ++i) rig.Tick();
  rig.robot->SetState(q, Eigen::VectorXd::Zero(7));
  const Eigen::Matrix3d R_WP = rig.robot->CalcFramePose(1).rotation();
  const Eigen::Matrix3d expected = R_WP * LocalPitchRoll(20 * kStep, 20 * kStep);  // not compounded per tick
  EXPECT_NEAR((rig.q_d().toRotationMatrix() - expected).norm(), 0, 1e-12);
  EXPECT_GE(rig.q_d().w(), 0.0);
  // omega_r = omega_d - K_o e_o, evaluated with the desired orientation of this tick.
  const Eigen::Vector3d w = rig.ctx->EvalVectorOutput(rig.servo.output("omega_r").index);
  const Eigen::Vector3d e_o = QuaternionError(Eigen::Quaterniond(R_WP), rig.q_d());
  EXPECT_NEAR((w + config.K_o.cwiseProduct(e_o)).norm(), 0, 1e-12);
  EXPECT_GT(w.norm(), 1e-3);
}

TEST(OrientationServo, DisabledPassesTheReferenceThrough) {
  ServoRig rig;
  rig.SetFrame(3000, 3100, 3000, 3000);
  rig.Tick();
  rig.SetEnable(false);
  const Eigen::Quaterniond ref(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()));
  rig.ctx->FixInputPort(rig.servo.input("orientation_ref").index,
                        Eigen::Vector4d(-ref.w(), -ref.x(), -ref.y(), -ref.z()));
  rig.Tick();
  EXPECT_EQ(rig.angles()[0], 0.0);
  EXPECT_NEAR(rig.q_d().angularDistance(ref), 0, 1e-12);
  EXPECT_GT(rig.q_d().w(), 0.0);  // scalar made non-negative
}

TEST(OrientationServo, ProportionalVariant) {
  OrientationServoConfig config;
  config.mode = OrientationServoConfig::Mode::kProportional;
  config.deadband_counts = 5;
  config.proportional_gain = 1e-5;
  config.pitch_step = 1e-3;
  ServoRig rig(config);
  rig.SetFrame(3000, 3025, 3000, 3000);  // 25 counts: 20 beyond the band
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], 20 * 1e-5, 1e-15);
  rig.SetFrame(3000, 1000, 3000, 3000);  // clamped to the step
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], 20e-5 - 1e-3, 1e-15);
}

TEST(OrientationServo, RejectsBadConfiguration) {
  auto robot = std::make_shared<test::CartesianTestRobot>();
  OrientationServoConfig config;
  config.frame_name = "nope";
  EXPECT_THROW(OrientationServo(config, robot), std::invalid_argument);
  config = {};
  config.rate_hz = 0;
  EXPECT_THROW(OrientationServo(config, robot), std::invalid_argument);
  EXPECT_THROW(OrientationServo({}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
