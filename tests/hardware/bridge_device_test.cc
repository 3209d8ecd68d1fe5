#include "hardware/bridge_device.h"

#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "hardware/bridge_server.h"
#include "hardware/deploy_trace.h"
#include "hardware/deployment_diagram.h"
#include "hardware/hardware_clock_executor.h"
#include "systems/robot/wam_parameters.h"
#include "tests/hardware/executor_test_options.h"
#include "tests/hardware/hardware_test_support.h"
#include "tests/hardware/mock_devices.h"

namespace palpate {
namespace {

enum class Inject {
  kNone,
  kBadCrc,
  kBadMagic,
  kBadVersion,
  kOutOfOrder,
  kTruncated,
  kDriverFault,
  // Well-formed records carrying values no arm or sensor can have, from iteration 25 on:
  kNanQ,
  kInfQdot,
  kInfTime,
  kTimeBackwards,
  kAbsurdQ,
  kFrameCounts,
  kFrameNanTime
};

struct ServerResult {
  long torque_commands = 0;
  Eigen::VectorXd last_tau;
  std::string stop_reason;
  bool closed = false;
};

// A driver stand-in: a still arm at q, a frame every 10 ms, commands polled every 2 ms. Injects one fault once it
// has served 25 iterations (50 ms) and taken 15 torque commands: counted by the executor's progress, not by the
// driver's clock alone, so a slow start of the executor (a loaded host, a sanitizer) still sees good values first.
// After kill_after_commands commands (if > 0) the driver process dies as a crashed driver would (SIGKILL).
void ServeLoop(BridgeServer& server, Inject inject, double run_s, ServerResult* out, long kill_after_commands = 0) {
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7), qdot = Eigen::VectorXd::Zero(7);
  BioTacFrame frame;
  frame.pdc = 2100;
  const double t0 = test::MonotonicNow();
  bool faulty = false;  // from the injection on, the value faults are sent in every record
  for (long i = 0;; ++i) {
    const double t = test::MonotonicNow() - t0;
    if (t > run_s) break;
    if (kill_after_commands > 0 && out->torque_commands >= kill_after_commands) ::raise(SIGKILL);
    if (!faulty && i >= 25 && out->torque_commands >= 15 && inject != Inject::kNone) {
      faulty = true;
      std::uint8_t buf[bridge::kMaxRecordBytes];
      bridge::ArmStatePayload p{};
      p.num_joints = 7;
      const std::size_t n = bridge::Encode(bridge::RecordType::kArmState, server.next_sequence(), p, buf);
      switch (inject) {
        case Inject::kBadCrc:
          buf[40] ^= 0x04;
          server.SendRaw(buf, n);
          break;
        case Inject::kBadMagic:
          buf[0] = 'X';
          server.SendRaw(buf, n);
          break;
        case Inject::kBadVersion:
          buf[4] = bridge::kBridgeVersion + 1;
          server.SendRaw(buf, n);
          break;
        case Inject::kTruncated:
          server.SendRaw(buf, n - 7);
          break;
        case Inject::kOutOfOrder:
          server.set_next_sequence(server.next_sequence() - 2);
          break;
        case Inject::kDriverFault:
          server.SendFault("motor 3 overheated");
          break;
        default:
          break;  // none, or a value fault (below)
      }
    }
    Eigen::VectorXd q_sent = q, qdot_sent = qdot;
    double t_sent = t;
    BioTacFrame frame_sent = frame;
    if (faulty) {
      switch (inject) {
        case Inject::kNanQ:
          q_sent[2] = std::nan("");
          break;
        case Inject::kInfQdot:
          qdot_sent[4] = -std::numeric_limits<double>::infinity();
          break;
        case Inject::kInfTime:
          t_sent = std::numeric_limits<double>::infinity();
          break;
        case Inject::kTimeBackwards:
          t_sent = t - 1.0;
          break;
        case Inject::kAbsurdQ:
          q_sent[0] = 1e6;
          break;
        case Inject::kFrameCounts:
          frame_sent.electrodes[9] = 40000;
          break;
        case Inject::kFrameNanTime:
          frame_sent.t = std::nan("");
          break;
        default:
          break;
      }
    }
    if (!server.SendArmState(t_sent, q_sent, qdot_sent)) {
      out->closed = true;
      break;
    }
    if (i % 5 == 0) {
      frame.sequence = static_cast<std::uint32_t>(i / 5 + 1);
      frame.t = t;
      frame_sent.sequence = frame.sequence;
      if (inject != Inject::kFrameNanTime || !faulty) frame_sent.t = t;
      server.SendFrame(frame_sent);
    }
    const BridgeServer::Command c = server.Poll(0.002);
    out->torque_commands = c.torque_commands;
    out->last_tau = c.tau;
    if (c.kind == BridgeServer::Command::Kind::kStop) {
      out->stop_reason = c.text;
      break;
    }
    if (c.kind == BridgeServer::Command::Kind::kClosed) {
      out->closed = true;
      break;
    }
  }
}

std::unique_ptr<Diagram> Deployment() {
  DiagramBuilder b;
  auto& ctrl = b.AddSystem<test::TestController>("ctrl", 7, 1.0, 0.5);  // tau = -q + 0.5
  b.ExportInput(ctrl.input("encoders"), "encoders");
  b.ExportInput(ctrl.input("frame"), "frame");
  b.ExportOutput(ctrl.output("torque"), "torque");
  return BuildDeploymentDiagram(b.Build("controller"));
}

ExecutorOptions Options(const std::string& trace) {
  ExecutorOptions o = test::TestExecutorOptions();
  o.sched_fifo_priority = 0;
  o.hold_s = 0.01;
  o.trace_csv_path = trace.empty() ? "" : ::testing::TempDir() + "/" + trace;
  // These tests are about the bridge's records and peers, not the stale-frame check (safety_monitor_test.cc and
  // hardware_clock_executor_test.cc test that): on a loaded machine the driver thread's 10 ms frames can come 30 ms
  // apart, which stopped a CI run on stale frames before the fault under test.
  o.safety = SafetyLimits::ForWam(DefaultWamConfig());
  o.safety->stale_frame_periods = 30.0;
  return o;
}

using Pair = test::SocketPair;

ExecutorStats RunAgainstThreadServer(Inject inject, double duration, ServerResult* result,
                                     const std::string& trace = "") {
  Pair p;
  auto server = BridgeServer::FromConnectedSocket(p.server);
  std::thread driver([&] {
    server->Handshake(2.0);
    ServeLoop(*server, inject, 2.0, result);
  });
  // A generous arm timeout: these tests are about records and faults, and a host that stalls this VM for tens of
  // milliseconds (CI saw a 36 ms step) would otherwise end the round trip as a dead driver.
  BridgeDeviceOptions bo;
  bo.arm_timeout_s = 0.5;
  BridgeDevice device(p.client, bo);
  auto d = Deployment();
  HardwareClockExecutor exec(*d, {&device, &device, nullptr}, Options(trace));
  ExecutorStats s = exec.Run(duration);
  driver.join();
  return s;
}

TEST(BridgeDevice, RoundTripOverASocketPair) {
  ServerResult r;
  const ExecutorStats s = RunAgainstThreadServer(Inject::kNone, 0.2, &r);
  EXPECT_EQ(s.stop_reason, StopReason::kDurationElapsed) << s.stop_detail;
  EXPECT_EQ(r.stop_reason, "duration_elapsed");  // the driver was told to hold
  // Every tick sent a command (diagram ticks and hold ticks).
  EXPECT_EQ(r.torque_commands, s.ticks_executed);
  // The hold torque about q (the arm does not move) is zero: the last diagram command was -q + 0.5, so look at
  // the torque the controller computed instead: the hold replaced it.
  ASSERT_EQ(r.last_tau.size(), 7);
  EXPECT_NEAR(r.last_tau.norm(), 0.0, 1e-9);
}

TEST(BridgeDevice, ControllerCommandsReachTheDriver) {
  ServerResult r;
  Pair p;
  auto server = BridgeServer::FromConnectedSocket(p.server);
  std::thread driver([&] {
    server->Handshake(2.0);
    ServeLoop(*server, Inject::kNone, 2.0, &r);
  });
  BridgeDevice device(p.client, BridgeDeviceOptions{});
  auto d = Deployment();
  HardwareClockExecutor exec(*d, {&device, &device, nullptr}, Options(""));
  exec.Start(0.0);
  for (int i = 0; i < 20; ++i) {
    exec.Tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // tau = -q + 0.5 with the driver's q = (0.1 .. 0.7).
  EXPECT_NEAR(exec.last_torque()[0], 0.4, 1e-12);
  EXPECT_NEAR(exec.last_torque()[6], -0.2, 1e-12);
  exec.RequestStop();
  while (exec.Tick()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  exec.Finish();
  driver.join();
  EXPECT_GE(r.torque_commands, 20);
  EXPECT_EQ(device.driver_name(), "palpate-driver");
}

struct FaultCase {
  Inject inject;
  const char* expected;
};

class BridgeFaults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(BridgeFaults, BecomeASafeStop) {
  ServerResult r;
  const ExecutorStats s = RunAgainstThreadServer(GetParam().inject, 1.0, &r);
  EXPECT_EQ(s.stop_reason, StopReason::kDeviceFault);
  EXPECT_NE(s.stop_detail.find(GetParam().expected), std::string::npos) << s.stop_detail;
  // The fault came after 15 commands and 50 ms of the driver's time.
  EXPECT_GT(s.ticks, 10);
  EXPECT_LT(s.ticks, 60);
}

INSTANTIATE_TEST_SUITE_P(Records, BridgeFaults,
                         ::testing::Values(FaultCase{Inject::kBadCrc, "CRC mismatch"},
                                           FaultCase{Inject::kBadMagic, "bad magic"},
                                           FaultCase{Inject::kBadVersion, "unsupported protocol version"},
                                           FaultCase{Inject::kTruncated, "length does not match"},
                                           FaultCase{Inject::kOutOfOrder, "out-of-order"},
                                           FaultCase{Inject::kDriverFault, "motor 3 overheated"}));

// Values from the driver are checked before the controller sees them: the stop is a device fault naming the
// field, at the first tick that read the value (the controller here computes tau = -q + 0.5, so a NaN angle that
// got through would have ended as a torque_limit instead), and the controller never commanded from it.
struct ValueCase {
  Inject inject;
  std::vector<std::string> expected;
};

class BridgeValueFaults : public ::testing::TestWithParam<ValueCase> {};

TEST_P(BridgeValueFaults, AreADeviceFaultBeforeTheController) {
  ServerResult r;
  // One file per case and process: ctest runs the cases (and other checkouts their own) side by side.
  const std::string trace = "bridge_value_fault_" + std::to_string(static_cast<int>(GetParam().inject)) + "_" +
                            std::to_string(::getpid()) + ".csv";
  const ExecutorStats s = RunAgainstThreadServer(GetParam().inject, 1.0, &r, trace);
  EXPECT_EQ(s.stop_reason, StopReason::kDeviceFault) << StopReasonName(s.stop_reason) << ": " << s.stop_detail;
  for (const auto& w : GetParam().expected) EXPECT_NE(s.stop_detail.find(w), std::string::npos) << s.stop_detail;
  EXPECT_NE(s.stop_detail.find("bridge"), std::string::npos) << s.stop_detail;
  EXPECT_GT(s.ticks, 10);
  EXPECT_LT(s.ticks, 60);
  EXPECT_FALSE(r.stop_reason.empty());  // the driver was told to hold
  // The trace is on disk, and every torque it records (all that was sent) is finite.
  const DeployTrace t = ReadDeployTrace(::testing::TempDir() + "/" + trace);
  ASSERT_GT(t.rows, 10u);
  for (int j = 1; j <= 7; ++j) {
    const std::vector<double>* tau = t.get("tau" + std::to_string(j));
    ASSERT_NE(tau, nullptr);
    for (double v : *tau) EXPECT_TRUE(std::isfinite(v)) << "tau" << j;
  }
  ASSERT_EQ(r.last_tau.size(), 7);
  EXPECT_TRUE(r.last_tau.allFinite());
}

INSTANTIATE_TEST_SUITE_P(Values, BridgeValueFaults,
                         ::testing::Values(ValueCase{Inject::kNanQ, {"q3", "nan"}},
                                           ValueCase{Inject::kInfQdot, {"qdot5", "inf"}},
                                           ValueCase{Inject::kInfTime, {"time stamp", "inf"}},
                                           ValueCase{Inject::kTimeBackwards, {"time stamp", "behind"}},
                                           ValueCase{Inject::kAbsurdQ, {"q1", "range"}},
                                           ValueCase{Inject::kFrameCounts, {"E10 = 40000", "0..4095"}},
                                           ValueCase{Inject::kFrameNanTime, {"frame", "time stamp"}}));

TEST(BridgeDevice, KilledDriverProcessIsASafeStopWithTheTraceOnDisk) {
  Pair p;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(p.client);
    auto server = BridgeServer::FromConnectedSocket(p.server);
    try {
      server->Handshake(2.0);
      ServerResult r;
      ServeLoop(*server, Inject::kNone, 10.0, &r, /*kill_after_commands=*/75);  // about 150 ms at 2 ms
    } catch (...) {}
    _exit(0);
  }
  close(p.server);
  BridgeDeviceOptions bo;
  bo.arm_timeout_s = 0.5;  // the dead peer is seen by the socket closing, not by a timeout (host stalls aside)
  BridgeDevice device(p.client, bo);
  auto d = Deployment();
  const std::string trace = ::testing::TempDir() + "/killed_trace.csv";
  ExecutorOptions o = Options("killed_trace.csv");
  HardwareClockExecutor exec(*d, {&device, &device, nullptr}, o);
  const ExecutorStats s = exec.Run(5.0);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(s.stop_reason, StopReason::kDeviceFault);
  EXPECT_NE(s.stop_detail.find("closed the connection"), std::string::npos) << s.stop_detail;
  EXPECT_LT(s.run_wall_s, 1.0);
  const DeployTrace killed = ReadDeployTrace(trace);
  const std::vector<double>* t_s = killed.get("t_s");
  ASSERT_NE(t_s, nullptr);
  EXPECT_EQ(static_cast<long>(killed.rows), s.ticks_executed);
  // The trace runs up to the fault: the 75 commands the driver took (about 150 ms at 2 ms), and the ticks that
  // ran until the closed socket was seen.
  ASSERT_GE(killed.rows, 75u);
  EXPECT_GE(t_s->back(), 0.148);
  EXPECT_LT(t_s->back(), 0.5);
}

// A lockstep driver stand-in whose world is slow: each period takes step_s of wall time (longer than the real-time
// arm timeout), and it answers every torque command with exactly one new arm state (bridge_protocol.h's Lockstep).
void ServeLockstep(BridgeServer& server, double step_s, long max_states, ServerResult* out) {
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7), qdot = Eigen::VectorXd::Zero(7);
  BioTacFrame frame;
  frame.pdc = 2100;
  for (long k = 1; k <= max_states; ++k) {
    std::this_thread::sleep_for(std::chrono::duration<double>(step_s));  // the slow world step
    if (k % 5 == 0) {
      frame.sequence = static_cast<std::uint32_t>(k / 5);
      frame.t = 0.002 * static_cast<double>(k);
      server.SendFrame(frame);
    }
    if (!server.SendArmState(0.002 * static_cast<double>(k), q, qdot)) break;
    BridgeServer::Command c;
    do c = server.Poll(0.5);
    while (c.kind == BridgeServer::Command::Kind::kNone);
    out->torque_commands = c.torque_commands;
    if (c.kind == BridgeServer::Command::Kind::kStop) {
      out->stop_reason = c.text;
      break;
    }
    if (c.kind != BridgeServer::Command::Kind::kTorque) {
      out->closed = true;
      break;
    }
  }
}

// A lockstep driver (ServeLockstep) on its own thread, after the handshake.
std::thread StartLockstepDriver(const Pair& p, double step_s, long max_states, ServerResult* r,
                                std::unique_ptr<BridgeServer>* server) {
  BridgeServerOptions so;
  so.lockstep = true;
  *server = BridgeServer::FromConnectedSocket(p.server, so);
  BridgeServer* s = server->get();
  return std::thread([s, step_s, max_states, r] {
    s->Handshake(2.0);
    ServeLockstep(*s, step_s, max_states, r);
  });
}

TEST(BridgeDevice, LockstepToleratesASlowWorldAndKeepsItsTime) {
  Pair p;
  ServerResult r;
  std::unique_ptr<BridgeServer> server;
  std::thread driver = StartLockstepDriver(p, 0.03, 1000, &r, &server);
  BridgeDeviceOptions bo;
  bo.lockstep = true;
  BridgeDevice device(p.client, bo);
  auto d = Deployment();
  ExecutorOptions o = Options("lockstep_trace.csv");
  o.overrun_policy = OverrunPolicy::kCatchUp;
  o.watchdog_timeout_s = 2.0;
  HardwareClockExecutor exec(*d, {&device, &device, nullptr, &device}, o);
  // 40 ticks of world time (80 ms) at 30 ms of wall time each: every real-time check would have fired.
  const ExecutorStats s = exec.Run(0.08);
  driver.join();
  EXPECT_EQ(s.stop_reason, StopReason::kDurationElapsed) << s.stop_detail;
  EXPECT_EQ(r.stop_reason, "duration_elapsed");
  EXPECT_EQ(r.torque_commands, s.ticks_executed);  // one state per command, one command per tick
  EXPECT_GT(device.lockstep_waits(), 30);
  EXPECT_GT(s.run_wall_s, 40 * 0.03);
  // Tick k read the state of world period k + 1: the trace's drv_t_s is the world's clock, tick by tick.
  const DeployTrace trace = ReadDeployTrace(::testing::TempDir() + "/lockstep_trace.csv");
  const std::vector<double>* drv_t = trace.get("drv_t_s");
  ASSERT_NE(drv_t, nullptr);
  EXPECT_EQ(static_cast<long>(trace.rows), s.ticks_executed);
  for (std::size_t k = 0; k < trace.rows; ++k)
    EXPECT_NEAR((*drv_t)[k], 0.002 * static_cast<double>(k + 1), 1e-9) << "row " << k;
}

TEST(BridgeDevice, LockstepMustBeAgreedInTheHandshake) {
  for (const bool driver_lockstep : {true, false}) {
    Pair p;
    BridgeServerOptions so;
    so.lockstep = driver_lockstep;
    so.arm_period_s = 0.004;  // not the default, so that the device's reading of the ack is seen
    auto server = BridgeServer::FromConnectedSocket(p.server, so);
    std::thread driver([&] { server->Handshake(2.0); });
    BridgeDeviceOptions bo;
    bo.lockstep = !driver_lockstep;
    BridgeDevice device(p.client, bo);
    try {
      device.Configure();
      ADD_FAILURE() << "a " << (driver_lockstep ? "lockstep" : "real-time") << " driver was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("lockstep"), std::string::npos) << e.what();
    }
    // The driver's own mode, not the one asked for, and its arm period: read from the ack before the refusal.
    EXPECT_EQ(device.driver_lockstep(), driver_lockstep);
    EXPECT_DOUBLE_EQ(device.driver_arm_period(), 0.004);
    driver.join();
  }
}

TEST(BridgeDevice, LockstepDriverThatStopsAnsweringIsAFault) {
  Pair p;
  ServerResult r;
  std::unique_ptr<BridgeServer> server;
  std::thread driver = StartLockstepDriver(p, 0.0, 20, &r, &server);  // 20 states, then silent, socket open
  BridgeDeviceOptions bo;
  bo.lockstep = true;
  bo.lockstep_arm_timeout_s = 0.2;
  BridgeDevice device(p.client, bo);
  auto d = Deployment();
  ExecutorOptions o = Options("");
  o.overrun_policy = OverrunPolicy::kCatchUp;
  o.watchdog_timeout_s = 2.0;
  HardwareClockExecutor exec(*d, {&device, &device, nullptr}, o);
  const ExecutorStats s = exec.Run(5.0);
  driver.join();
  EXPECT_EQ(s.stop_reason, StopReason::kDeviceFault);
  EXPECT_NE(s.stop_detail.find("no new arm state"), std::string::npos) << s.stop_detail;
  EXPECT_EQ(s.ticks, 20);
}

}  // namespace
}  // namespace palpate
