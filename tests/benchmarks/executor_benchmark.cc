// deps: palpate_hardware palpate_primitives
// The hardware-clock executor on this machine: tick compute time and period jitter (p50, p99, max) at 2 ms and
// 1 ms periods, for (a) a small primitives diagram and (b) the whole exploration controller chain
// (MakeExplorationController + ForceEstimatorSystem between the device blocks), against still in-process devices
// (an arm at the pressing pose, a BioTac sending resting frames at 100 Hz), so the numbers are the executor's and
// the controller's, not a device's. A plain main() printing a table:
//   executor_benchmark [seconds per run, default 3]

#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "hardware/deployment_diagram.h"
#include "hardware/hardware_clock_executor.h"
#include "systems/controllers/exploration_controller.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/saturation.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/robot/dh_robot_model.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

double Now() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class StillArm final : public ArmDevice {
 public:
  explicit StillArm(const Eigen::VectorXd& q) : q_(q) {}
  std::string name() const override { return "still_arm"; }
  void Configure() override { set_state(DeviceState::kConfigured); }
  void Activate() override { set_state(DeviceState::kActive); }
  void Deactivate() override { set_state(DeviceState::kConfigured); }
  const char* fault() const noexcept override { return nullptr; }
  int num_joints() const override { return static_cast<int>(q_.size()); }
  bool ReadArm(ArmReading* out) noexcept override {
    out->q = q_;
    out->qdot.setZero();
    return true;
  }
  bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>&) noexcept override { return true; }
  void SafeStop(const char*) noexcept override {}

 private:
  Eigen::VectorXd q_;
};

class RestingBioTac final : public TactileDevice {
 public:
  std::string name() const override { return "resting_biotac"; }
  void Configure() override { set_state(DeviceState::kConfigured); }
  void Activate() override {
    start_ = Now();
    set_state(DeviceState::kActive);
  }
  void Deactivate() override { set_state(DeviceState::kConfigured); }
  const char* fault() const noexcept override { return nullptr; }
  double frame_period() const override { return 0.01; }
  bool ReadFrame(TactileReading* out) noexcept override {
    const auto seq = static_cast<std::uint32_t>((Now() - start_) / 0.01) + 1;
    if (!out->valid || out->frame.sequence != seq) {
      out->frame.sequence = seq;
      out->frame.electrodes.fill(3200);
      out->frame.pdc = 2000;
      out->frame.pac.fill(2048);
      out->frame.tdc = 2500;
      out->received_s = Now();
      out->valid = true;
    }
    return true;
  }

 private:
  double start_ = 0.0;
};

std::unique_ptr<Diagram> SmallDiagram() {
  DiagramBuilder b;
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.002, 7);
  auto& gain = b.AddSystem<Gain>("gain", 7, -0.5);
  auto& sat = b.AddSystem<Saturation>("sat", Eigen::VectorXd::Constant(7, -1.0), Eigen::VectorXd::Constant(7, 1.0));
  auto& zoh2 = b.AddSystem<ZeroOrderHold>("zoh2", 0.002, 7);
  b.Connect(zoh.output("y"), gain.input("u"));
  b.Connect(gain.output("y"), sat.input("u"));
  b.Connect(sat.output("y"), zoh2.input("u"));
  b.Connect(zoh2.output("y"), zoh.input("u"));
  b.ExportOutput(zoh2.output("y"), "y");
  return b.Build("small");
}

// Heap allocations inside the real-time thread's ticks (the tick hook brackets each tick body).
long g_allocs = 0;
std::int64_t g_start = 0;
void CountAllocations(void*, int phase) {
  if (phase == 0)
    g_start = test::ThreadAllocations();
  else
    g_allocs += static_cast<long>(test::ThreadAllocations() - g_start);
}

void PrintRow(const char* what, const ExecutorStats& s) {
  std::printf("%-22s %6.1f %7lld %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %6lld %6lld %6ld  %s%s %s\n", what,
              s.period_s * 1e3, static_cast<long long>(s.ticks), s.tick_compute.p50_us, s.tick_compute.p99_us,
              s.tick_compute.max_us, s.jitter.p50_us, s.jitter.p99_us, s.jitter.max_us,
              static_cast<long long>(s.overruns), static_cast<long long>(s.missed_deadlines), g_allocs,
              s.sched_fifo ? "fifo" : "normal", s.memory_locked ? ",locked" : "", StopReasonName(s.stop_reason));
  g_allocs = 0;
}

}  // namespace
}  // namespace palpate

int main(int argc, char** argv) {
  using namespace palpate;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  std::printf("%-22s %6s %7s %8s %8s %8s %8s %8s %8s %6s %6s %6s  %s\n", "diagram", "T_ms", "ticks", "cmp_p50",
              "cmp_p99", "cmp_max", "jit_p50", "jit_p99", "jit_max", "overr", "missed", "allocs", "sched stop");
  std::printf("%-22s %6s %7s %8s %8s %8s %8s %8s %8s\n", "", "", "", "us", "us", "us", "us", "us", "us");
  for (double period : {0.002, 0.001}) {
    auto d = SmallDiagram();
    ExecutorOptions o;
    o.period_s = period;
    o.quiet = true;
    o.tick_hook = &CountAllocations;
    HardwareClockExecutor exec(*d, {}, o);
    PrintRow("primitives (4 blocks)", exec.Run(seconds));
  }
  for (double period : {0.002, 0.001}) {
    auto model = std::make_shared<DhRobotModel>(DefaultWamConfig(), DhRobotModelOptions{true});
    ExplorationControllerConfig cc;
    auto ctrl = MakeExplorationController(cc, model);
    ForceEstimatorConfig fe;
    // Timing only: any finite scales do (the frames are resting frames, the estimate stays zero).
    fe.calibration.S = Eigen::Vector3d(0.01, 0.01, 0.01);
    auto d = BuildDeploymentDiagram(std::move(ctrl), DeploymentPorts{}, fe);
    Eigen::VectorXd q = WamPressingPose();
    StillArm arm(q);
    RestingBioTac biotac;
    ExecutorOptions o;
    o.period_s = period;
    o.quiet = true;
    o.force_output = "force_P";
    // The still arm never follows the controller, whose limiter then clips J2 for good: the torque-limit stop would
    // end the run after 50 ms. Timing only here, so the allowed time is made long.
    o.safety = SafetyLimits::ForWam(DefaultWamConfig());
    o.safety->torque_over_limit_s = 1e9;
    o.tick_hook = &CountAllocations;
    DhRobotModel hold_model(DefaultWamConfig());  // the safe-stop hold's own model: the controller's is shared
    HardwareClockExecutor exec(*d, {&arm, &biotac, &hold_model}, o);
    PrintRow("exploration controller", exec.Run(seconds));
  }
  return 0;
}
