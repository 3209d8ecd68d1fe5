// deps: palpate_controllers palpate_robot
// Time per 2 ms tick (ns) of the exploration controller chain on the WAM model (DhRobotModel with reflected
// inertias): supervisor, orientation servo, operational-space controller, force controller and torque limiter,
// pressing (phase "press"), with the encoders moving slightly between ticks. Also each heavy block alone. The
// "allocs" counter is the number of heap allocations over the whole timed loop (it must be 0).
#include <benchmark/benchmark.h>

#include <memory>

#include "systems/controllers/exploration_controller.h"
#include "systems/framework/compiled_model.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/robot/wam_parameters.h"
#include "systems/sensors/biotac_frame.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

std::shared_ptr<DhRobotModel> WamModel() {
  DhRobotModel::Options options;
  options.include_reflected_inertia = true;
  return std::make_shared<DhRobotModel>(DefaultWamConfig(), options);
}

void Tick(Context& ctx, double t) {
  ctx.SetTime(t);
  const auto& ev = ctx.model().periodic_events;
  ctx.RunUpdates(ev.data(), static_cast<int>(ev.size()));
}

// Runs `system` (a block or the controller diagram) with fixed inputs set by `fix`, timing one tick plus reading
// the output `port`.
template <typename Fix>
void RunTicks(benchmark::State& state, const System& system, Fix fix, const char* port) {
  auto ctx = system.CreateDefaultContext();
  Eigen::VectorXd enc = Eigen::VectorXd::Zero(14);
  enc.head<7>() = WamPressingPose();
  fix(*ctx, enc);
  double t = 0;
  for (int i = 0; i < 10; ++i, t += 0.002) Tick(*ctx, t);  // into the press phase
  const int out = system.output(port).index;
  const int enc_port = system.input("encoders").index;
  long it = 0;
  const std::int64_t before = test::ThreadAllocations();
  for (auto _ : state) {
    enc[0] = WamPressingPose()[0] + ((it & 1) ? 1e-5 : -1e-5);
    ctx->FixInputPort(enc_port, enc);
    Tick(*ctx, t);
    t += 0.002;
    benchmark::DoNotOptimize(ctx->EvalVectorOutput(out).data());
    ++it;
  }
  state.counters["allocs"] = static_cast<double>(test::ThreadAllocations() - before);
}

BioTacFrame PressFrame() {
  BioTacFrame f;
  f.electrodes.fill(3000);
  f.electrodes[7] = 2950;  // E8 more compressed than E9: the servo steps
  f.pdc = 2100;
  return f;
}

void BM_ExplorationControllerTick(benchmark::State& state) {
  ExplorationControllerConfig config;
  config.supervisor.approach_pose = WamPressingFacetPose();
  config.supervisor.reach_duration_s = 0.01;
  config.supervisor.force_rate_N_per_s = 1e-6;  // stays in "press" (servo, OSC and force loop all on) while timed
  config.osc.q_post = WamPressingPose();
  auto ctrl = MakeExplorationController(config, WamModel());
  RunTicks(
      state, *ctrl,
      [&](Context& ctx, const Eigen::VectorXd& enc) {
        ctx.FixInputPort(ctrl->input("encoders").index, enc);
        ctx.FixInputPort(ctrl->input("frame").index, PressFrame());
        ctx.FixInputPort(ctrl->input("force").index, Eigen::VectorXd(Eigen::Vector3d(0.1, 0, 1.0)));
      },
      "torque");
}
BENCHMARK(BM_ExplorationControllerTick);

void BM_OperationalSpaceControllerTick(benchmark::State& state) {
  OperationalSpaceControllerConfig config;
  config.q_post = WamPressingPose();
  OperationalSpaceController osc(config, WamModel());
  const Eigen::Isometry3d X = WamPressingFacetPose();
  const Eigen::Quaterniond q(X.rotation());
  RunTicks(
      state, osc,
      [&](Context& ctx, const Eigen::VectorXd& enc) {
        ctx.FixInputPort(osc.input("encoders").index, enc);
        ctx.FixInputPort(osc.input("position_d").index, Eigen::VectorXd(X.translation()));
        ctx.FixInputPort(osc.input("velocity_d").index, Eigen::VectorXd(Eigen::Vector3d::Zero()));
        ctx.FixInputPort(osc.input("orientation_d").index,
                         Eigen::VectorXd(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())));
        ctx.FixInputPort(osc.input("omega_d").index, Eigen::VectorXd(Eigen::Vector3d::Zero()));
        ctx.FixInputPort(osc.input("compliant_axis").index, Eigen::VectorXd(Eigen::Vector3d(0, 0, -1)));
      },
      "tau");
}
BENCHMARK(BM_OperationalSpaceControllerTick);

void BM_ForceControllerTick(benchmark::State& state) {
  ForceController fc({}, WamModel());
  RunTicks(
      state, fc,
      [&](Context& ctx, const Eigen::VectorXd& enc) {
        ctx.FixInputPort(fc.input("encoders").index, enc);
        ctx.FixInputPort(fc.input("force").index, Eigen::VectorXd(Eigen::Vector3d(0.1, 0, 9.0)));
        ctx.FixInputPort(fc.input("force_d").index, Eigen::VectorXd(Eigen::Vector3d(0, 0, 10.0)));
        ctx.FixInputPort(fc.input("enable").index, Eigen::VectorXd::Constant(1, 1.0));
      },
      "tau");
}
BENCHMARK(BM_ForceControllerTick);

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
