#include "hardware/emulated/emulated_wam_biotac.h"

#include <sys/socket.h>

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "hardware/arm_device_source.h"
#include "hardware/arm_torque_sink.h"
#include "hardware/bridge_device.h"
#include "hardware/emulated/emulator_session.h"
#include "hardware/hardware_clock_executor.h"
#include "hardware/realtime_platform.h"
#include "hardware/tactile_device_source.h"
#include "plant/compliant_object.h"
#include "plant/wam_biotac_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant.h"
#include "systems/robot/dh_robot_model.h"
#include "tests/hardware/hardware_test_support.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using test::FreeSpaceWorld;

ArmReading EmptyArmReading() {
  ArmReading a;
  a.q = Eigen::VectorXd::Zero(7);
  a.qdot = Eigen::VectorXd::Zero(7);
  return a;
}

// The torques that hold the arm still at q (the controller's model, drive-side angles as link angles).
Eigen::VectorXd GravityTorques(const Eigen::VectorXd& q) {
  DhRobotModel model(DefaultWamConfig(), DhRobotModelOptions{true});
  Eigen::VectorXd g(7);
  model.SetState(q, Eigen::VectorXd::Zero(7));
  model.CalcGravityTorques(g);
  return g;
}

TEST(EmulatedWamBioTac, StreamsArmStatesAndFramesAndHolds) {
  EmulatedWamBioTac device(FreeSpaceWorld());
  device.Configure();
  ArmReading a = EmptyArmReading();
  ASSERT_TRUE(device.ReadArm(&a));
  const Eigen::VectorXd q0 = a.q;
  // Drive side: the cables are wound up against gravity, so the encoders differ a little from the link angles.
  EXPECT_LT((q0 - Eigen::VectorXd(WamPressingPose())).cwiseAbs().maxCoeff(), 0.1);
  device.Activate();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(device.ReadArm(&a)) << device.fault();
  TactileReading f;
  ASSERT_TRUE(device.ReadFrame(&f));
  device.Deactivate();
  std::printf("emulation: %ld steps in 0.3 s wall, simulated %.3f s, %ld late steps\n", device.steps(),
              device.sim_time(), device.late_steps());
  EXPECT_GT(device.steps(), 10);
  // Commanded with the holding torque, the arm stays where it was.
  EXPECT_LT((a.q - q0).cwiseAbs().maxCoeff(), 2e-3);
  // Frames at 100 Hz of simulated time.
  EXPECT_TRUE(f.valid);
  EXPECT_NEAR(static_cast<double>(f.frame.sequence), std::floor(device.sim_time() / 0.01), 2.0);
  EXPECT_NEAR(device.contact_wrench_B().norm(), 0.0, 1e-9);
}

TEST(EmulatedWamBioTac, LockstepAdvancesOneArmPeriodPerRead) {
  EmulatedWamBioTacConfig c = FreeSpaceWorld();
  c.lockstep = true;
  EmulatedWamBioTac device(c);
  device.Configure();
  device.Activate();
  ArmReading a = EmptyArmReading();
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(device.ReadArm(&a)) << device.fault();
  EXPECT_EQ(device.steps(), 50);
  EXPECT_NEAR(device.sim_time(), 0.1, 1e-9);
  EXPECT_NEAR(a.t, 0.1, 1e-9);
  TactileReading f;
  ASSERT_TRUE(device.ReadFrame(&f));
  EXPECT_NEAR(static_cast<double>(f.frame.sequence), 10.0, 1.0);  // 100 Hz of simulated time
  device.Deactivate();
}

// The emulator served over the bridge (what `palpate emulator` runs), driven by the executor through a
// Synchronised to the commands (the default): a torque command makes the world take its next step at once (the
// WAM applies a torque when it arrives), so the state read after command k is that of world time (k + 1) T
// whatever the phase of the caller's loop; without commands the world keeps time with the wall clock. A 50 ms arm
// period leaves the command tens of milliseconds before the step's deadline; nothing here asserts how long a step
// takes.
TEST(EmulatedWamBioTac, StepsOnEachCommand) {
  EmulatedWamBioTacConfig c = FreeSpaceWorld();
  c.arm_period_s = 0.05;
  c.max_lag_s = 0.0;
  EmulatedWamBioTac device(c);
  device.Configure();
  ArmReading a = EmptyArmReading();
  ASSERT_TRUE(device.ReadArm(&a));
  const Eigen::VectorXd g = GravityTorques(a.q);
  device.Activate();
  auto wait_for_step = [&](long before) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (device.steps() == before && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    return device.steps() > before;
  };
  ASSERT_TRUE(wait_for_step(0));  // the first step, on the wall clock: no command yet
  for (int i = 0; i < 10; ++i) {
    const long before = device.steps();
    ASSERT_TRUE(device.WriteTorque(g));
    ASSERT_TRUE(wait_for_step(before)) << "no step within 5 s of a command";
  }
  device.Deactivate();
  const EmulationStats st = device.stats();
  EXPECT_GE(st.commanded_steps, 10);
  EXPECT_EQ(st.step_compute.count, st.steps);
  EXPECT_NEAR(st.sim_time_s, 0.05 * static_cast<double>(st.steps), 1e-9);
}

// WaitPublished (what the emulator session waits on after a command, instead of polling): it wakes for the state a
// command started, one period on, and times out when nothing publishes (after Deactivate).
TEST(EmulatedWamBioTac, WaitPublishedWakesForTheCommandedStateAndTimesOutWithoutOne) {
  EmulatedWamBioTacConfig c = FreeSpaceWorld();
  c.arm_period_s = 0.05;
  EmulatedWamBioTac device(c);
  device.Configure();
  ArmReading a = EmptyArmReading();
  ASSERT_TRUE(device.ReadArm(&a));
  const Eigen::VectorXd g = GravityTorques(a.q);
  auto now_s = [] { return 1e-9 * static_cast<double>(realtime::MonotonicNs()); };
  device.Activate();
  ASSERT_TRUE(device.WaitPublished(now_s() + 5.0)) << "no first state within 5 s";
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(device.ReadArm(&a)) << device.fault();
    const double t_before = a.t;
    ASSERT_TRUE(device.WriteTorque(g));
    ArmReading next = a;
    // A wake-up may be for a state published before the command: wait until ReadArm shows a newer one.
    const double give_up = now_s() + 5.0;
    while (device.ReadArm(&next) && next.t == t_before && device.WaitPublished(give_up)) {}
    EXPECT_NEAR(next.t, t_before + c.arm_period_s, 1e-9) << "command " << i;
  }
  device.Deactivate();
  const double t0 = now_s();
  EXPECT_FALSE(device.WaitPublished(t0 + 0.02));
  EXPECT_GE(now_s() - t0, 0.019);
}

// A world that cannot keep the wall clock faults and says so, instead of feeding the controller old states: with
// a lag limit below any step's compute time the first step already trips it.
TEST(EmulatedWamBioTac, FallingBehindRealTimeIsAFault) {
  EmulatedWamBioTacConfig c = FreeSpaceWorld();
  c.max_lag_s = 1e-7;
  c.sync_to_commands = false;
  EmulatedWamBioTac device(c);
  device.Configure();
  device.Activate();
  ArmReading a = EmptyArmReading();
  // The fault wakes a waiter at once (WaitPublished), with ReadArm then saying why.
  const double until = 1e-9 * static_cast<double>(realtime::MonotonicNs()) + 5.0;
  while (device.fault() == nullptr && device.WaitPublished(until)) {}
  ASSERT_NE(device.fault(), nullptr);
  EXPECT_NE(std::string(device.fault()).find("fell behind real time"), std::string::npos) << device.fault();
  EXPECT_NE(std::string(device.fault()).find("--lockstep"), std::string::npos) << device.fault();
  EXPECT_FALSE(device.ReadArm(&a));
  device.Deactivate();
  EXPECT_GT(device.stats().max_lag_ms, 0.0);
  EXPECT_GE(device.stats().steps, 1);
}

// The device's trace columns: the world's time and lag, and in free space no contact force.
TEST(EmulatedWamBioTac, FillsItsTraceColumns) {
  EmulatedWamBioTacConfig c = FreeSpaceWorld();
  c.lockstep = true;
  EmulatedWamBioTac device(c);
  const std::vector<std::string> cols = device.trace_columns();
  ASSERT_EQ(cols.size(), 10u);
  EXPECT_EQ(cols[0], "emu_t_s");
  EXPECT_EQ(cols[3], "true_normal_force_N");
  device.Configure();
  device.Activate();
  ArmReading a = EmptyArmReading();
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(device.ReadArm(&a));
  std::vector<double> row(cols.size(), -1.0);
  device.FillTraceRow(row.data());
  EXPECT_NEAR(row[0], 0.010, 1e-9);  // five lockstep periods
  EXPECT_EQ(row[1], 0.0);            // lockstep: no wall clock to lag behind
  EXPECT_GT(row[2], 0.0);
  EXPECT_EQ(row[3], 0.0);
  // The true facet normal points about straight down at the pressing pose.
  EXPECT_LT(row[9], -0.9);
  device.Deactivate();
}

// What the real-time loop calls on the emulated device every tick (real time: the world steps on its own thread)
// allocates nothing in the caller's thread.
// As the WAM's own safety: a torque command that is not finite is refused as a fault (the arm then holds), a
// finite one beyond a joint's continuous torque is limited to it.
TEST(EmulatedWamBioTac, RefusesNonFiniteTorqueAndClampsToTheJointLimits) {
  EmulatedWamBioTacConfig c = FreeSpaceWorld();
  c.lockstep = true;
  EmulatedWamBioTac device(c);
  device.Configure();
  device.Activate();
  ArmReading a = EmptyArmReading();
  ASSERT_TRUE(device.ReadArm(&a));
  Eigen::VectorXd tau = GravityTorques(a.q);
  ASSERT_TRUE(device.WriteTorque(tau));
  EXPECT_EQ(device.stats().clamped_commands, 0);
  tau[1] = 1e6;  // far beyond J2's continuous torque
  ASSERT_TRUE(device.WriteTorque(tau));
  EXPECT_EQ(device.stats().clamped_commands, 1);
  tau[1] = std::nan("");
  EXPECT_FALSE(device.WriteTorque(tau));
  ASSERT_NE(device.fault(), nullptr);
  EXPECT_NE(std::string(device.fault()).find("tau2"), std::string::npos) << device.fault();
  EXPECT_NE(std::string(device.fault()).find("not finite"), std::string::npos) << device.fault();
  EXPECT_FALSE(device.ReadArm(&a));  // a fault stays until Configure()
  device.Deactivate();
}

TEST(EmulatedWamBioTac, PerTickCallsAllocateNothing) {
  EmulatedWamBioTac device(FreeSpaceWorld());
  device.Configure();
  ArmReading a = EmptyArmReading();
  TactileReading f;
  ASSERT_TRUE(device.ReadArm(&a));
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
  std::vector<double> row(device.trace_columns().size());
  device.Activate();
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 200; ++i) {
      ASSERT_TRUE(device.ReadArm(&a)) << device.fault();
      ASSERT_TRUE(device.ReadFrame(&f));
      device.FillTraceRow(row.data());
      // Zero torque: the arm may sag during the few steps these commands start; nothing here looks at it.
      ASSERT_TRUE(device.WriteTorque(tau));
    }
    EXPECT_EQ(counter.count(), 0);
  }
  device.Deactivate();
}

}  // namespace
}  // namespace palpate
