#include "systems/controllers/orientation_servo.h"

#include <cmath>
#include <cstdio>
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

// Table 1 as printed: a fixed step (adapt_step off).
OrientationServoConfig FixedStep() {
  OrientationServoConfig config;
  config.adapt_step = false;
  return config;
}

TEST(OrientationServo, PitchStepsFollowE8VsE9) {
  ServoRig rig(FixedStep());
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
  ServoRig rig(FixedStep());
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
  OrientationServoConfig config = FixedStep();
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

// adapt_step: a reversal halves the step, adapt_grow_s of steps one way doubles it again, up to the full step.
TEST(OrientationServo, AdaptedStepHalvesOnReversalAndGrowsBack) {
  OrientationServoConfig config;
  config.adapt_grow_s = 0.25;
  ServoRig rig(config);
  rig.SetFrame(3000, 3100, 3000, 3000);  // E8 > E9: beta up
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], kStep, 1e-15);
  rig.SetFrame(3000, 2900, 3000, 3000);  // reversal: half a step down
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], 0.5 * kStep, 1e-15);
  rig.SetFrame(3000, 3100, 3000, 3000);  // reversal again: a quarter step up
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], 0.75 * kStep, 1e-15);
  rig.SetFrame(3000, 3000, 3000, 3000);  // in the deadband: no step, the scale is kept
  for (int i = 0; i < 200; ++i) rig.Tick();
  EXPECT_NEAR(rig.angles()[0], 0.75 * kStep, 1e-15);
  rig.SetFrame(3000, 3100, 3000, 3000);  // one way for 0.25 s (125 ticks at 500 Hz, the reversal's tick counted)
  double before = rig.angles()[0];
  for (int i = 0; i < 123; ++i) rig.Tick();
  EXPECT_NEAR(rig.angles()[0] - before, 123 * 0.25 * kStep, 1e-12);
  before = rig.angles()[0];
  rig.Tick();  // the 125th tick one way doubles the step
  EXPECT_NEAR(rig.angles()[0] - before, 0.5 * kStep, 1e-15);
  for (int i = 0; i < 1000; ++i) rig.Tick();  // never beyond the full step
  before = rig.angles()[0];
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0] - before, kStep, 1e-15);
  // Re-enabling starts again from the full step.
  rig.SetFrame(3000, 2900, 3000, 3000);
  rig.Tick();
  rig.SetEnable(false);
  rig.Tick();
  rig.SetEnable(true);
  rig.Tick();
  EXPECT_NEAR(rig.angles()[0], -kStep, 1e-15);
}

// The loop the servo closes in a press, reduced to its delay: the facet follows the commanded pitch with the OSC's
// first-order lag (K_o = 20 /s) and the electrodes report it at 100 Hz, a frame late; the pair difference is
// sensitivity x (null - facet angle) + noise. Sensitivities as measured in the simulated presses: about 390 counts/deg
// on aluminium at 10 N, a few counts/deg on the 00 rubbers. Returns the servo's turning (deg) in the last 2 s of 6 s
// the final error (deg) from a null 5 deg away and when the facet got half way (s).
struct LoopResult {
  double turn_last_2s_deg, error_deg, time_to_half_deg_s;
};
LoopResult RunDelayedLoop(bool adapt, double counts_per_deg) {
  OrientationServoConfig config;
  config.adapt_step = adapt;
  config.normalize_by_rest = false;
  ServoRig rig(config);
  const double null_deg = 5.0, dt = 0.002, k_o = 20.0;
  double facet_deg = 0.0, reported_deg = 0.0, turn = 0.0, t_half = -1.0;
  unsigned noise = 12345;
  for (int i = 0; i < 3000; ++i) {
    if (i % 5 == 0) {  // a new frame at 100 Hz of the facet as it was a frame ago
      noise = noise * 1103515245u + 12345u;
      const double n = ((noise >> 16) % 3) - 1.0;  // -1, 0, +1 counts
      const double diff = counts_per_deg * (null_deg - reported_deg) + n;
      reported_deg = facet_deg;
      rig.SetFrame(3000, static_cast<int>(std::lround(3000 + diff)), 3000, 3000);
    }
    const double before = rig.angles()[0];
    rig.Tick();
    const double command_deg = rig.angles()[0] * 180.0 / M_PI;
    if (i >= 2000) turn += std::abs(command_deg - before * 180.0 / M_PI);
    facet_deg += (command_deg - facet_deg) * k_o * dt;
    if (t_half < 0 && facet_deg >= 0.5 * null_deg) t_half = i * dt;
  }
  return {turn, null_deg - facet_deg, t_half};
}

TEST(OrientationServo, AdaptedStepSettlesADelayedStiffContactAndKeepsTheRateOnASoftOne) {
  const LoopResult stiff_fixed = RunDelayedLoop(false, 390.0), stiff = RunDelayedLoop(true, 390.0);
  const LoopResult soft_fixed = RunDelayedLoop(false, 3.0), soft = RunDelayedLoop(true, 3.0);
  std::printf("stiff: fixed %.2f deg turned in the last 2 s, adapted %.3f deg (error %.3f deg)\n",
              stiff_fixed.turn_last_2s_deg, stiff.turn_last_2s_deg, stiff.error_deg);
  std::printf("soft: to half the null in %.3f s fixed, %.3f s adapted (error %.3f deg)\n",
              soft_fixed.time_to_half_deg_s, soft.time_to_half_deg_s, soft.error_deg);
  EXPECT_GT(stiff_fixed.turn_last_2s_deg, 3.0);  // Table 1's fixed step hunts (a relay with dead time)
  EXPECT_LT(stiff.turn_last_2s_deg, 0.3);
  EXPECT_LT(std::abs(stiff.error_deg), 0.05);
  // On the soft contact the step never reverses before the null: the same rate as Table 1's.
  EXPECT_NEAR(soft.time_to_half_deg_s, soft_fixed.time_to_half_deg_s, 0.01);
  EXPECT_LT(std::abs(soft.error_deg), 4.0 / 3.0 + 0.2);  // within the deadband's 4 counts
  EXPECT_GT(soft.time_to_half_deg_s, 0.0);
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
  config = {};
  config.adapt_min_fraction = 0;
  EXPECT_THROW(OrientationServo(config, robot), std::invalid_argument);
  config = {};
  config.adapt_grow_s = 0;
  EXPECT_THROW(OrientationServo(config, robot), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
