#include "hardware/safety_monitor.h"

#include <atomic>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hardware/deployment_diagram.h"
#include "hardware/hardware_clock_executor.h"
#include "tests/hardware/executor_test_options.h"
#include "tests/hardware/mock_devices.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

TEST(SafetyMonitor, TorqueOverLimitStopsOnlyAfterTheAllowedTime) {
  SafetyLimits l = SafetyLimits::Uniform(2, 5.0, 10.0, 1.0);
  l.torque_over_limit_s = 0.01;
  l.require_tactile = false;
  SafetyMonitor m(l, 0.01);
  m.Reset(0.0);
  Eigen::VectorXd tau(2);
  // 8 ms over the limit, then back under: saturated, never stopped.
  for (int k = 0; k <= 4; ++k) {
    tau << 6.0, -1.0;
    EXPECT_EQ(m.CheckAndSaturateTorque(0.002 * k, tau), StopReason::kNone) << k;
    EXPECT_DOUBLE_EQ(tau[0], 5.0);
  }
  tau << 1.0, 1.0;
  EXPECT_EQ(m.CheckAndSaturateTorque(0.010, tau), StopReason::kNone);
  EXPECT_DOUBLE_EQ(m.over_limit_time()[0], 0.0);
  // Now joint 2 asks for -7 N m for 10 ms: the sixth tick (t = 22 ms, 10 ms after the first) stops.
  for (int k = 6; k <= 10; ++k) {
    tau << 0.0, -7.0;
    EXPECT_EQ(m.CheckAndSaturateTorque(0.002 * k, tau), StopReason::kNone) << k;
    EXPECT_DOUBLE_EQ(tau[1], -5.0);
  }
  tau << 0.0, -7.0;
  EXPECT_EQ(m.CheckAndSaturateTorque(0.022, tau), StopReason::kTorqueLimit);
  EXPECT_NE(std::string(m.detail()).find("joint 2"), std::string::npos) << m.detail();
}

TEST(SafetyMonitor, StaleAfterThreeFramePeriods) {
  SafetyLimits l = SafetyLimits::Uniform(1, 5.0, 10.0, 1.0);
  SafetyMonitor m(l, 0.01);
  EXPECT_DOUBLE_EQ(m.stale_limit_s(), 0.03);
  m.Reset(0.0);
  TactileReading r;
  r.valid = true;
  r.frame.sequence = 1;
  EXPECT_EQ(m.CheckFrame(0.0, r), StopReason::kNone);
  EXPECT_EQ(m.CheckFrame(0.030, r), StopReason::kNone);  // exactly 3 periods: still fine
  EXPECT_EQ(m.CheckFrame(0.032, r), StopReason::kStaleSensor);
  r.frame.sequence = 2;  // a new frame resets it
  EXPECT_EQ(m.CheckFrame(0.034, r), StopReason::kNone);
  EXPECT_EQ(m.CheckFrame(0.060, r), StopReason::kNone);
}

TEST(SafetyMonitor, ForceLimitAndHoldTorque) {
  SafetyLimits l = SafetyLimits::Uniform(2, 5.0, 100.0, 10.0);
  l.force_limit_N = 15.0;
  SafetyMonitor m(l, 0.01);
  EXPECT_EQ(m.CheckForce(10.0), StopReason::kNone);
  EXPECT_EQ(m.CheckForce(15.5), StopReason::kForceLimit);
  Eigen::Vector2d q_hold(0.1, 0.2), q(0.11, 0.1), qdot(0.05, 0.0);
  Eigen::VectorXd tau(2);
  m.CalcHoldTorque(q_hold, q, qdot, nullptr, tau);
  EXPECT_NEAR(tau[0], 100.0 * -0.01 - 10.0 * 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(tau[1], 5.0);  // 10 N m asked, saturated
}

TEST(SafetyMonitor, WamDefaults) {
  const SafetyLimits l = SafetyLimits::ForWam(DefaultWamConfig());
  EXPECT_DOUBLE_EQ(l.torque_limit[1], 84.2);
  EXPECT_DOUBLE_EQ(l.hold_kp[0], 900.0);
}

// --- The checks in the executor's loop, between mock devices ---------------------------------------------------------

std::unique_ptr<Diagram> Deployment(double bias) {
  DiagramBuilder b;
  auto& ctrl = b.AddSystem<test::TestController>("ctrl", 3, 1.0, bias);
  b.ExportInput(ctrl.input("encoders"), "encoders");
  b.ExportInput(ctrl.input("frame"), "frame");
  b.ExportOutput(ctrl.output("torque"), "torque");
  b.ExportOutput(ctrl.output("force"), "force");
  DeploymentPorts ports;
  ports.num_joints = 3;
  return BuildDeploymentDiagram(b.Build("controller"), ports);
}

ExecutorOptions Options(const std::string& trace) {
  ExecutorOptions o = test::TestExecutorOptions();
  o.sched_fifo_priority = 0;
  o.hold_s = 0.02;
  o.force_output = "force";
  o.safety = SafetyLimits::Uniform(3, 10.0, 50.0, 2.0);
  o.safety->torque_over_limit_s = 0.02;
  o.safety->force_limit_N = 20.0;
  o.trace_csv_path = ::testing::TempDir() + "/" + trace;
  return o;
}

TEST(SafetyInExecutor, TorqueLimitStops) {
  auto d = Deployment(15.0);  // asks for 15 N m on every joint: limit 10
  test::MockArm arm(3);
  test::MockTactile biotac(0.01);
  HardwareClockExecutor exec(*d, {&arm, &biotac, nullptr}, Options("torque_trace.csv"));
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kTorqueLimit);
  EXPECT_NE(s.stop_detail.find("above its limit"), std::string::npos) << s.stop_detail;
  // The first command reaches the controller's output one tick after the first update; 20 ms = 10 periods later.
  // Under kSkip a loaded machine drops periods (diagram time jumps to the wall clock), so count those too: on a
  // machine busy with a build and two simulations CI saw 9 ticks run.
  EXPECT_GE(s.ticks + s.skipped_ticks, 11) << s.ticks << " ticks, " << s.skipped_ticks << " skipped";
  EXPECT_LE(s.ticks, 14);
  EXPECT_GT(s.hold_ticks, 5);  // 20 ms of PD hold about the last position
  EXPECT_LE(arm.tau_.cwiseAbs().maxCoeff(), 10.0);
  EXPECT_NEAR(arm.tau_.norm(), 0.0, 1e-12);  // holding at q_hold = q: zero torque
  EXPECT_EQ(arm.safe_stops.load(), 1);
}

TEST(SafetyInExecutor, StaleSensorStops) {
  auto d = Deployment(0.0);
  test::MockArm arm(3);
  test::MockTactile biotac(0.01, /*stop_after_s=*/0.05);
  HardwareClockExecutor exec(*d, {&arm, &biotac, nullptr}, Options("stale_trace.csv"));
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kStaleSensor);
  // The mock's frames stop 50 ms after the mock was made, which is a little before the executor's time 0 (its setup
  // takes a few ms, more on a loaded machine): the stop comes 30 ms (3 frame periods) after the last frame, so
  // between 30 + 10 ms and 80 ms + a tick of the executor's start, never before the frames stopped.
  // A host that stalls the VM delays the executor's start further (CI once saw the stop at 0.1 s): the upper bound
  // is loose, the lower one (never before the frames stopped plus 3 periods) is not.
  const double t_stop = (s.ticks + s.skipped_ticks) * 0.002;
  EXPECT_GE(t_stop, 0.04);
  EXPECT_LE(t_stop, 0.3);
  EXPECT_NE(s.stop_detail.find("no new BioTac frame"), std::string::npos) << s.stop_detail;
}

TEST(SafetyInExecutor, ForceLimitStops) {
  auto d = Deployment(0.0);
  test::MockArm arm(3);
  test::MockTactile biotac(0.01);
  biotac.force_counts = 2050;  // 20.5 N (PDC 4050: a frame within the 12-bit range)
  HardwareClockExecutor exec(*d, {&arm, &biotac, nullptr}, Options("force_trace.csv"));
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kForceLimit);
  EXPECT_LE(s.ticks, 3);
}

TEST(SafetyInExecutor, DeviceFaultStopsWithoutHold) {
  auto d = Deployment(0.0);
  test::MockArm arm(3);
  arm.fault_at_read = 20;
  test::MockTactile biotac(0.01);
  HardwareClockExecutor exec(*d, {&arm, &biotac, nullptr}, Options("fault_trace.csv"));
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kDeviceFault);
  EXPECT_EQ(s.stop_detail, "mock fault");
  EXPECT_EQ(s.ticks, 20);
  EXPECT_EQ(s.hold_ticks, 0);  // a faulted arm is not commanded further
  EXPECT_EQ(arm.writes, 20);
  EXPECT_EQ(arm.safe_stops.load(), 1);
}

}  // namespace
}  // namespace palpate

namespace palpate {
namespace {

TEST(SafetyMonitor, UpstreamSaturationFlagsCountAsOverTheLimit) {
  SafetyLimits l = SafetyLimits::Uniform(2, 5.0, 10.0, 1.0);
  l.torque_over_limit_s = 0.004;
  l.require_tactile = false;
  SafetyMonitor m(l, 0.01);
  m.Reset(0.0);
  Eigen::VectorXd tau(2);
  const double flags[2] = {0.0, -1.0};  // joint 2 was clipped at its lower limit by the controller
  for (int k = 0; k < 2; ++k) {
    tau << 1.0, -5.0;
    EXPECT_EQ(m.CheckAndSaturateTorque(0.002 * k, tau, flags), StopReason::kNone);
  }
  tau << 1.0, -5.0;
  EXPECT_EQ(m.CheckAndSaturateTorque(0.004, tau, flags), StopReason::kTorqueLimit);
  EXPECT_NE(std::string(m.detail()).find("clipped by the controller"), std::string::npos) << m.detail();
  EXPECT_DOUBLE_EQ(tau[1], -5.0);
}

// Device values: a reading that cannot be right is a device fault whose detail names the device and the field.
TEST(SafetyMonitor, ArmReadingsMustBeFiniteWithinTheJointsAndInTimeOrder) {
  SafetyMonitor m(SafetyLimits::ForWam(DefaultWamConfig()), 0.01);
  m.Reset(0.0);
  ArmReading r;
  r.q = Eigen::VectorXd::Zero(7);
  r.qdot = Eigen::VectorXd::Zero(7);
  r.t = 1.0;
  EXPECT_EQ(m.CheckArmReading("dev", r), StopReason::kNone);
  r.t = 1.0;  // the same state read again (a tick faster than the arm): fine
  EXPECT_EQ(m.CheckArmReading("dev", r), StopReason::kNone);
  auto fails = [&](ArmReading bad, const std::vector<std::string>& words) {
    SafetyMonitor fresh(SafetyLimits::ForWam(DefaultWamConfig()), 0.01);
    fresh.Reset(0.0);
    ArmReading ok = r;
    ok.t = 0.5;
    EXPECT_EQ(fresh.CheckArmReading("bridge:/tmp/x.sock", ok), StopReason::kNone);
    EXPECT_EQ(fresh.CheckArmReading("bridge:/tmp/x.sock", bad), StopReason::kDeviceFault) << words[0];
    const std::string d = fresh.detail();
    EXPECT_NE(d.find("bridge:/tmp/x.sock"), std::string::npos) << d;
    for (const auto& w : words) EXPECT_NE(d.find(w), std::string::npos) << w << " in: " << d;
  };
  ArmReading b = r;
  b.q[2] = std::nan("");
  fails(b, {"q3", "nan"});
  b = r;
  b.q[0] = -std::numeric_limits<double>::infinity();
  fails(b, {"q1", "inf"});
  b = r;
  b.q[3] = 40.0;  // J4 stops at 3.1 rad
  fails(b, {"q4", "40", "range"});
  b = r;
  b.qdot[6] = std::numeric_limits<double>::infinity();
  fails(b, {"qdot7", "inf"});
  b = r;
  b.qdot[1] = -1e6;
  fails(b, {"qdot2", "faster"});
  b = r;
  b.t = std::numeric_limits<double>::infinity();
  fails(b, {"time stamp", "inf"});
  b = r;
  b.t = 0.25;  // behind the 0.5 s before it
  fails(b, {"time stamp", "behind", "0.5"});
  // Uniform limits (tests, small arms) have no angle bounds but still want finite values.
  SafetyLimits u = SafetyLimits::Uniform(1, 5.0, 10.0, 1.0);
  u.require_tactile = false;
  SafetyMonitor mu(u, 0.01);
  ArmReading one;
  one.q = Eigen::VectorXd::Constant(1, 100.0);
  one.qdot = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(mu.CheckArmReading("m", one), StopReason::kNone);
  one.q[0] = std::nan("");
  EXPECT_EQ(mu.CheckArmReading("m", one), StopReason::kDeviceFault);
}

TEST(SafetyMonitor, FramesMustHaveFiniteTimesAndTwelveBitCounts) {
  SafetyMonitor m(SafetyLimits::ForWam(DefaultWamConfig()), 0.01);
  TactileReading r;
  r.valid = false;
  r.frame.electrodes[6] = 60000;
  EXPECT_EQ(m.CheckTactileReading("bt", r), StopReason::kNone);  // no frame yet: nothing to check
  r.valid = true;
  r.frame.electrodes.fill(3000);
  r.frame.pac.fill(2048);
  r.frame.pdc = 2100;
  r.frame.t = 0.01;
  r.frame.sequence = 4;
  EXPECT_EQ(m.CheckTactileReading("bt", r), StopReason::kNone);
  TactileReading b = r;
  b.frame.electrodes[6] = 4096;
  EXPECT_EQ(m.CheckTactileReading("bt", b), StopReason::kDeviceFault);
  EXPECT_NE(std::string(m.detail()).find("E7 = 4096"), std::string::npos) << m.detail();
  EXPECT_NE(std::string(m.detail()).find("'bt'"), std::string::npos) << m.detail();
  b = r;
  b.frame.pac[21] = 65535;
  EXPECT_EQ(m.CheckTactileReading("bt", b), StopReason::kDeviceFault);
  EXPECT_NE(std::string(m.detail()).find("PAC22"), std::string::npos) << m.detail();
  b = r;
  b.frame.pdc = 5000;
  EXPECT_EQ(m.CheckTactileReading("bt", b), StopReason::kDeviceFault);
  EXPECT_NE(std::string(m.detail()).find("PDC"), std::string::npos) << m.detail();
  b = r;
  b.frame.t = std::nan("");
  EXPECT_EQ(m.CheckTactileReading("bt", b), StopReason::kDeviceFault);
  EXPECT_NE(std::string(m.detail()).find("time stamp"), std::string::npos) << m.detail();
}

TEST(SafetyMonitor, DeviceValueChecksAllocateNothing) {
  SafetyMonitor m(SafetyLimits::ForWam(DefaultWamConfig()), 0.01);
  ArmReading r;
  r.q = Eigen::VectorXd::Zero(7);
  r.qdot = Eigen::VectorXd::Zero(7);
  TactileReading f;
  f.valid = true;
  ArmReading bad = r;
  bad.q[4] = std::nan("");
  TactileReading bad_frame = f;
  bad_frame.frame.tdc = 9999;
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    r.t = 0.002 * k;
    m.CheckArmReading("dev", r);
    m.CheckTactileReading("dev", f);
  }
  m.CheckArmReading("dev", bad);
  m.CheckTactileReading("dev", bad_frame);
  EXPECT_EQ(counter.count(), 0);
}

// The executor checks every reading before the diagram runs: an arm that reads NaN from tick 10 on stops the run
// at tick 10 as a device fault naming q2, the controller never computed from it, the arm went to its own hold.
class GlitchArm final : public ArmDevice {
 public:
  std::string name() const override { return "glitch_arm"; }
  void Configure() override { set_state(DeviceState::kConfigured); }
  void Activate() override { set_state(DeviceState::kActive); }
  void Deactivate() override { set_state(DeviceState::kConfigured); }
  const char* fault() const noexcept override { return nullptr; }
  int num_joints() const override { return 3; }
  bool ReadArm(ArmReading* out) noexcept override {
    out->t = 0.002 * static_cast<double>(reads);
    out->q.setConstant(0.1);
    out->qdot.setZero();
    if (reads >= glitch_from) out->q[1] = value;
    ++reads;
    return true;
  }
  bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept override {
    finite = finite && tau.allFinite();
    ++writes;
    return true;
  }
  void SafeStop(const char*) noexcept override { safe_stops.fetch_add(1); }
  long reads = 0, writes = 0, glitch_from = 10;
  double value = std::nan("");
  bool finite = true;
  std::atomic<int> safe_stops{0};
};

TEST(SafetyInExecutor, NonFiniteArmReadingIsADeviceFaultBeforeTheController) {
  for (double value : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto d = Deployment(0.0);
    GlitchArm arm;
    arm.value = value;
    test::MockTactile biotac(0.01);
    biotac.new_each_read = true;
    ExecutorOptions o = Options("glitch_trace.csv");
    HardwareClockExecutor exec(*d, {&arm, &biotac, nullptr}, o);
    exec.Start(1.0);
    while (exec.Tick()) {}
    const ExecutorStats s = exec.Finish();
    EXPECT_EQ(s.stop_reason, StopReason::kDeviceFault) << StopReasonName(s.stop_reason) << ": " << s.stop_detail;
    EXPECT_NE(s.stop_detail.find("glitch_arm"), std::string::npos) << s.stop_detail;
    EXPECT_NE(s.stop_detail.find("q2"), std::string::npos) << s.stop_detail;
    EXPECT_EQ(s.ticks, 10);      // ticks 0..9 ran the diagram; tick 10 read the glitch and ran none
    EXPECT_EQ(s.hold_ticks, 0);  // no PD hold on readings that cannot be trusted: the arm's own hold
    EXPECT_EQ(arm.safe_stops.load(), 1);
    EXPECT_EQ(arm.writes, 10);  // nothing written from the faulty tick on
    EXPECT_TRUE(arm.finite);
  }
}

}  // namespace
}  // namespace palpate
