#include "hardware/emulated/emulated_wam_biotac.h"

#include <sys/socket.h>

#include <thread>

#include <gtest/gtest.h>

#include "hardware/arm_device_source.h"
#include "hardware/arm_torque_sink.h"
#include "hardware/bridge_device.h"
#include "hardware/emulated/emulator_session.h"
#include "hardware/hardware_clock_executor.h"
#include "hardware/tactile_device_source.h"
#include "plant/compliant_object.h"
#include "plant/wam_biotac_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant.h"
#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

// The arm at its pressing pose, an aluminium plate 0.3 m below the facet: no contact.
EmulatedWamBioTacConfig FreeSpaceWorld() {
  auto plant = std::make_shared<WamBioTacPlantConfig>();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.5, 0.0, -0.5);
  plant->object = std::make_shared<AluminumPlate>(X_WO);
  EmulatedWamBioTacConfig c;
  c.plant = plant;
  return c;
}

TEST(EmulatedWamBioTac, StreamsArmStatesAndFramesAndHolds) {
  EmulatedWamBioTac device(FreeSpaceWorld());
  device.Configure();
  ArmReading a;
  a.q = Eigen::VectorXd::Zero(7);
  a.qdot = Eigen::VectorXd::Zero(7);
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
  ArmReading a;
  a.q = Eigen::VectorXd::Zero(7);
  a.qdot = Eigen::VectorXd::Zero(7);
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
// BridgeDevice: a constant holding torque from the diagram, then the stop record.
TEST(EmulatedWamBioTac, ServedOverTheBridge) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
  EmulatedWamBioTac emulated(FreeSpaceWorld());
  emulated.Configure();
  auto server = BridgeServer::FromConnectedSocket(fds[1]);
  EmulatorSessionResult session;
  std::thread driver([&] {
    server->Handshake(5.0);
    session = ServeEmulator(*server, emulated, 5.0);
  });
  // The holding torque of the pressing pose: gravity from the controllers' model.
  DhRobotModel model(DefaultWamConfig(), DhRobotModelOptions{true});
  Eigen::VectorXd g(7);
  model.SetState(Eigen::VectorXd(WamPressingPose()), Eigen::VectorXd::Zero(7));
  model.CalcGravityTorques(g);
  DiagramBuilder b;
  b.AddSystem<ArmDeviceSource>("arm", 7);
  b.AddSystem<TactileDeviceSource>("biotac");
  auto& hold = b.AddSystem<Constant>("hold", g);
  auto& sink = b.AddSystem<ArmTorqueSink>("arm_command", 7);
  b.Connect(hold.output("y"), sink.input("torque"));
  auto d = b.Build("hold_still");
  BridgeDeviceOptions bo;
  bo.connect_timeout_s = 5.0;
  bo.arm_timeout_s = 0.1;  // the emulation may run late on a loaded machine
  BridgeDevice device(fds[0], bo);
  ExecutorOptions o;
  o.quiet = true;
  o.handle_signals = false;
  o.lock_memory = false;
  o.sched_fifo_priority = 0;
  o.hold_s = 0.02;
  o.safety = SafetyLimits::ForWam(DefaultWamConfig());
  o.safety->stale_frame_periods = 20.0;  // frames follow simulated time, which may lag on a loaded machine
  HardwareClockExecutor exec(*d, {&device, &device, &model}, o);
  const ExecutorStats s = exec.Run(0.2);
  driver.join();
  EXPECT_EQ(s.stop_reason, StopReason::kDurationElapsed) << s.stop_detail;
  EXPECT_EQ(session.end, "stop: duration_elapsed");
  EXPECT_GT(session.arm_states_sent, 20);
  EXPECT_GT(session.frames_sent, 2);
  EXPECT_EQ(session.torque_commands, s.ticks_executed);
}

}  // namespace
}  // namespace palpate
