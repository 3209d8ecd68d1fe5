// ServeEmulator (hardware/emulated/emulator_session.h), the loop of `palpate emulator`: an EmulatedWamBioTac served
// over the bridge to a BridgeDevice under the hardware-clock executor until the client's stop record, and a session
// that ends at its time limit with its ground-truth CSV complete under its final name.
#include "hardware/emulated/emulator_session.h"

#include <sys/socket.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hardware/arm_device_source.h"
#include "hardware/arm_torque_sink.h"
#include "hardware/bridge_device.h"
#include "hardware/hardware_clock_executor.h"
#include "hardware/tactile_device_source.h"
#include "plant/compliant_object.h"
#include "plant/wam_biotac_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant.h"
#include "systems/robot/dh_robot_model.h"
#include "tests/hardware/hardware_test_support.h"

namespace palpate {
namespace {

using test::FreeSpaceWorld;

// BridgeDevice: a constant holding torque from the diagram, then the stop record.
TEST(EmulatorSession, ServesTheEmulatedArmToABridgeDeviceUntilItsStop) {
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

TEST(EmulatorSession, EndsAtItsTimeLimitWithTheTruthCsvComplete) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
  EmulatedWamBioTac emulated(FreeSpaceWorld());
  emulated.Configure();
  auto server = BridgeServer::FromConnectedSocket(fds[1]);
  const std::string truth = ::testing::TempDir() + "/emulator_session_truth.csv";
  std::filesystem::remove(truth);
  EmulatorSessionResult session;
  std::thread driver([&] {
    server->Handshake(5.0);
    session = ServeEmulator(*server, emulated, 0.3, truth);
  });
  BridgeDeviceOptions bo;
  bo.connect_timeout_s = 5.0;
  BridgeDevice device(fds[0], bo);
  device.Configure();  // the handshake; no torque command follows
  driver.join();
  EXPECT_EQ(session.end, "max time");
  EXPECT_FALSE(session.failed);
  EXPECT_EQ(session.torque_commands, 0);
  EXPECT_GT(session.arm_states_sent, 10);
  EXPECT_EQ(session.truth_rows, session.arm_states_sent);
  EXPECT_FALSE(std::filesystem::exists(truth + ".part"));
  std::ifstream in(truth);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("drv_t_s,", 0), 0u) << header;
  long rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, session.truth_rows);
  // A truth CSV that cannot be written is refused before the session starts.
  EXPECT_THROW(ServeEmulator(*server, emulated, 0.1, ::testing::TempDir() + "/no_such_dir/truth.csv"),
               std::runtime_error);
}

}  // namespace
}  // namespace palpate
