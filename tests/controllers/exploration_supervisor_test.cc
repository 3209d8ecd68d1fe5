#include "systems/controllers/exploration_supervisor.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "systems/sensors/biotac_frame.h"
#include "tests/controllers/test_robot.h"

namespace palpate {
namespace {

using Phase = ExplorationPhase;

// The supervisor against a perfectly tracking arm: each tick the joints are set so that the facet frame sits at
// the previous tick's desired pose (CartesianTestRobot's inverse kinematics). A table surface at z = 0.12 m with a
// 1000 N/m spring gives the force before contact; once the force loop is on, the measured force is taken to follow
// force_d (a perfect force loop) unless a test overrides it.
struct SupervisorRig {
  explicit SupervisorRig(ExplorationSupervisorConfig config = Config())
      : robot(std::make_shared<test::CartesianTestRobot>()), sup(config, robot), ctx(sup.CreateDefaultContext()) {
    X.setIdentity();
    X.translation() << 0.1, 0.05, 0.0;
    frame.electrodes.fill(3000);
    frame.pdc = 2000;
    Feed();
  }
  static ExplorationSupervisorConfig Config() {
    ExplorationSupervisorConfig c;
    c.approach_pose.setIdentity();
    c.approach_pose.translation() << 0.3, 0.0, 0.1;
    c.approach_pose.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    c.reach_duration_s = 1.0;
    return c;
  }
  double SpringForce() const {
    // The table: normal along +z_W; the facet's z_P is about z_W here (the approach is tilted 0.2 rad about x, so
    // the approach direction is z_P, and the surface is z = 0.12 along it).
    return std::max(0.0, 1000.0 * (X.translation().z() - 0.12));
  }
  void Feed() {
    Eigen::VectorXd enc = Eigen::VectorXd::Zero(14);
    enc.head<7>() = test::CartesianTestRobotIk(X);
    ctx->FixInputPort(sup.input("encoders").index, enc);
    Eigen::Vector3d F(0, 0, override_force ? forced : SpringForce());
    if (!override_force && Out("force_enable")[0] > 0.5) F.z() = Out("force_d")[2];
    ctx->FixInputPort(sup.input("force").index, Eigen::VectorXd(F));
    ctx->FixInputPort(sup.input("frame").index, frame);
  }
  void Tick() {
    test::TickAll(*ctx, t);
    t += 0.002;
    // Perfect tracking of the desired pose.
    const auto p = Out("position_d"), q = Out("orientation_d");
    X.translation() = p;
    X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    Feed();
    const int ph = static_cast<int>(Out("phase")[0]);
    if (phases.empty() || phases.back() != ph) {
      phases.push_back(ph);
      times.push_back(t - 0.002);
    }
  }
  void RunUntil(double t_end) {
    while (t < t_end - 1e-9) Tick();
  }
  Eigen::VectorXd Out(const char* port) { return ctx->EvalVectorOutput(sup.output(port).index); }
  Phase phase() { return static_cast<Phase>(static_cast<int>(Out("phase")[0])); }
  SupervisorStopReason reason() { return static_cast<SupervisorStopReason>(static_cast<int>(Out("stop_reason")[0])); }

  std::shared_ptr<test::CartesianTestRobot> robot;
  ExplorationSupervisor sup;
  std::unique_ptr<Context> ctx;
  Eigen::Isometry3d X;
  BioTacFrame frame;
  bool override_force = false;
  double forced = 0;
  double t = 0;
  std::vector<int> phases;
  std::vector<double> times;
};

TEST(ExplorationSupervisor, PhaseSequence) {
  SupervisorRig rig;
  rig.RunUntil(16.0);
  const std::vector<int> expected = {0, 1, 2, 3, 4, 5};
  ASSERT_EQ(rig.phases, expected);
  EXPECT_EQ(rig.reason(), SupervisorStopReason::kNone);
  // reach ends at reach_duration (1 s) on the approach pose.
  EXPECT_NEAR(rig.times[1], 1.0, 1e-9);
  // The approach moves along z_P of the approach pose (Rx(0.2) z) at 10 mm/s until 0.5 N, i.e. 0.5 mm into the
  // table at z = 0.12: distance along z_P = (0.12 + 0.0005 - 0.1) / cos(0.2).
  const double d = (0.1205 - 0.1) / std::cos(0.2);
  EXPECT_NEAR(rig.times[2], 1.0 + d / 0.01, 0.005);
  // Press: F_des ramps from the contact force (about 0.5 N) to 10 N at 4 N/s, then a 3 s hold.
  EXPECT_NEAR(rig.times[3] - rig.times[2], (10.0 - 0.5) / 4.0, 0.01);
  EXPECT_NEAR(rig.times[4] - rig.times[3], 3.0, 1e-6);
  // Retract: unload at 4 N/s (2.5 s), then a 1.5 s minimum-jerk retreat of 50 mm along -z_P.
  EXPECT_NEAR(rig.times[5] - rig.times[4], 2.5 + 1.5, 0.01);
  EXPECT_EQ(std::string(PhaseName(rig.Out("phase")[0])), "done");
  EXPECT_EQ(rig.Out("force_enable")[0], 0.0);
}

TEST(ExplorationSupervisor, ReachIsMinimumJerk) {
  SupervisorRig rig;
  const Eigen::Vector3d p0(0.1, 0.05, 0.0), p1(0.3, 0.0, 0.1);
  rig.RunUntil(0.502);  // the output of the tick at t = 0.5
  // Midway s(0.5) = 0.5 and ds/dt = 30/16 / T.
  EXPECT_NEAR((rig.Out("position_d") - (0.5 * (p0 + p1))).norm(), 0, 1e-12);
  EXPECT_NEAR((Eigen::Vector3d(rig.Out("velocity_d")) - 30.0 / 16.0 * (p1 - p0)).norm(), 0, 1e-12);
  EXPECT_NEAR(rig.Out("omega_d")[0], 30.0 / 16.0 * 0.2, 1e-12);
  EXPECT_EQ(rig.Out("servo_enable")[0], 0.0);
}

TEST(ExplorationSupervisor, PressMovesDesiredPositionWithMeasurementAlongNormal) {
  SupervisorRig rig;
  rig.RunUntil(4.0);
  ASSERT_EQ(rig.phase(), Phase::kPress);
  // Move the measured facet 3 mm deeper along its normal and 2 mm across it: p_d follows along n only.
  const Eigen::Vector3d n = rig.X.rotation().col(2);
  const Eigen::Vector3d across = rig.X.rotation().col(0);
  const Eigen::Vector3d before = rig.Out("position_d");
  rig.X.translation() += 0.003 * n + 0.002 * across;
  rig.Feed();
  test::TickAll(*rig.ctx, rig.t);
  EXPECT_NEAR((Eigen::Vector3d(rig.Out("position_d")) - (before + 0.003 * n)).norm(), 0, 1e-12);
  EXPECT_NEAR((Eigen::Vector3d(rig.Out("compliant_axis")) - n).norm(), 0, 1e-12);
  EXPECT_EQ(rig.Out("servo_enable")[0], 1.0);
  EXPECT_EQ(rig.Out("force_enable")[0], 1.0);
  EXPECT_GT(rig.Out("force_d")[2], 0.5);
}

void ExpectSafeStop(SupervisorRig& rig, SupervisorStopReason reason) {
  EXPECT_EQ(rig.phase(), Phase::kStopped);
  EXPECT_EQ(rig.reason(), reason) << StopReasonName(rig.Out("stop_reason")[0]);
  EXPECT_EQ(rig.Out("force_d").norm(), 0.0);
  EXPECT_EQ(rig.Out("force_enable")[0], 0.0);
  EXPECT_EQ(rig.Out("servo_enable")[0], 0.0);
  EXPECT_EQ(rig.Out("velocity_d").norm(), 0.0);
  EXPECT_EQ(rig.Out("compliant_axis").norm(), 0.0);
  // Holds: more ticks do not move the desired pose.
  const Eigen::VectorXd p = rig.Out("position_d");
  for (int i = 0; i < 10; ++i) rig.Tick();
  EXPECT_EQ((rig.Out("position_d") - p).norm(), 0.0);
  EXPECT_EQ(rig.phase(), Phase::kStopped);
}

TEST(ExplorationSupervisor, StopsOnForceOverLimit) {
  SupervisorRig rig;
  rig.RunUntil(5.0);
  ASSERT_EQ(rig.phase(), Phase::kPress);
  rig.override_force = true;
  rig.forced = 26.0;
  rig.Feed();
  const Eigen::Vector3d p_measured = rig.X.translation();
  test::TickAll(*rig.ctx, rig.t);
  EXPECT_NEAR((Eigen::Vector3d(rig.Out("position_d")) - p_measured).norm(), 0, 1e-12);  // hold where it is
  ExpectSafeStop(rig, SupervisorStopReason::kForceOverLimit);
  EXPECT_EQ(std::string(StopReasonName(1)), "force_over_limit");
}

TEST(ExplorationSupervisor, StopsOnLostContact) {
  SupervisorRig rig;
  rig.RunUntil(5.0);
  ASSERT_EQ(rig.phase(), Phase::kPress);
  rig.override_force = true;
  rig.forced = 0.1;                         // below lost_contact_force_N
  for (int i = 0; i < 49; ++i) rig.Tick();  // 0.098 s: not yet
  EXPECT_EQ(rig.phase(), Phase::kPress);
  rig.Tick();
  rig.Tick();
  ExpectSafeStop(rig, SupervisorStopReason::kLostContact);
}

TEST(ExplorationSupervisor, StopsOnSaturatedEstimator) {
  SupervisorRig rig;
  rig.frame.electrodes.fill(0);  // no frame yet: not a fault
  rig.Feed();
  rig.RunUntil(0.2);
  EXPECT_EQ(rig.phase(), Phase::kReach);
  rig.frame.electrodes.fill(3000);
  rig.frame.electrodes[16] = 4095;  // E17 on the rail
  rig.Feed();
  rig.Tick();
  rig.Tick();
  ExpectSafeStop(rig, SupervisorStopReason::kEstimatorSaturated);

  SupervisorRig nan_rig;
  nan_rig.RunUntil(0.2);
  nan_rig.override_force = true;
  nan_rig.forced = NAN;
  nan_rig.Feed();
  nan_rig.Tick();
  nan_rig.Tick();
  ExpectSafeStop(nan_rig, SupervisorStopReason::kEstimatorSaturated);
}

TEST(ExplorationSupervisor, StopsWhenNoContactIsFound) {
  ExplorationSupervisorConfig config = SupervisorRig::Config();
  config.approach_max_distance = 0.01;  // the table is 0.02 m away
  SupervisorRig rig(config);
  rig.RunUntil(2.5);
  ExpectSafeStop(rig, SupervisorStopReason::kNoContact);
  EXPECT_NEAR(rig.times.back(), 1.0 + 1.0, 0.01);
}

TEST(ExplorationSupervisor, ContactFromPdc) {
  SupervisorRig rig;
  rig.RunUntil(1.1);
  ASSERT_EQ(rig.phase(), Phase::kApproach);
  rig.frame.pdc = 2000 + 30;  // the PDC threshold, before any force
  rig.Feed();
  rig.Tick();
  rig.Tick();
  EXPECT_EQ(rig.phase(), Phase::kPress);
}

TEST(ExplorationSupervisor, PdcRestIsTakenFromTheFirstRealFrame) {
  SupervisorRig rig;
  rig.frame = BioTacFrame{};  // no frame yet when the approach starts
  rig.Feed();
  rig.RunUntil(1.2);
  ASSERT_EQ(rig.phase(), Phase::kApproach);
  rig.frame.electrodes.fill(3000);
  rig.frame.pdc = 2000;  // the first frame: its PDC is the resting level, not a contact
  rig.Feed();
  rig.RunUntil(1.3);
  EXPECT_EQ(rig.phase(), Phase::kApproach);
  rig.frame.pdc = 2031;
  rig.Feed();
  rig.Tick();
  rig.Tick();
  EXPECT_EQ(rig.phase(), Phase::kPress);
}

TEST(ExplorationSupervisor, RejectsBadConfiguration) {
  auto robot = std::make_shared<test::CartesianTestRobot>();
  ExplorationSupervisorConfig config;
  config.max_force_N = 5;  // below the target
  EXPECT_THROW(ExplorationSupervisor(config, robot), std::invalid_argument);
  config = {};
  config.lost_contact_force_N = 1.0;  // above the contact threshold
  EXPECT_THROW(ExplorationSupervisor(config, robot), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
