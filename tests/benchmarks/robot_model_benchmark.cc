// deps: palpate_robot palpate_plant
// Cost per call of the two RobotModels (DhRobotModel: Eigen, allocation-free; SimbodyRobotModel) and of one
// WamMultibody derivative. Each benchmark also reports heap allocations per call.
#include <benchmark/benchmark.h>

#include <memory>

#include "plant/simbody_robot_model.h"
#include "plant/wam_multibody.h"
#include "systems/robot/dh_robot_model.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

std::unique_ptr<RobotModel> Make(int which) {
  if (which == 0) return std::make_unique<DhRobotModel>(DefaultWamConfig());
  return std::make_unique<SimbodyRobotModel>(DefaultWamConfig());
}

const char* Name(int which) { return which == 0 ? "DhRobotModel" : "SimbodyRobotModel"; }

void Report(benchmark::State& state, std::int64_t allocs_before, int which) {
  state.counters["allocs/call"] =
      static_cast<double>(palpate::test::ThreadAllocations() - allocs_before) / static_cast<double>(state.iterations());
  state.SetLabel(Name(which));
}

// SetState + pose + Jacobian of the facet frame (what an operational-space controller needs per tick).
void BM_SetStateFkJacobian(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  auto model = Make(which);
  const int facet = model->FrameIndex("facet");
  Eigen::VectorXd q = WamPressingPose(), v = Eigen::VectorXd::Constant(7, 0.1);
  Eigen::MatrixXd J(6, 7);
  const std::int64_t a0 = palpate::test::ThreadAllocations();
  for (auto _ : state) {
    q[0] += 1e-9;
    model->SetState(q, v);
    Eigen::Isometry3d X = model->CalcFramePose(facet);
    model->CalcFrameJacobian(facet, J);
    benchmark::DoNotOptimize(X);
    benchmark::DoNotOptimize(J.data());
  }
  Report(state, a0, which);
}

void BM_MassMatrix(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  auto model = Make(which);
  model->SetState(WamPressingPose(), Eigen::VectorXd::Constant(7, 0.1));
  Eigen::MatrixXd M(7, 7);
  const std::int64_t a0 = palpate::test::ThreadAllocations();
  for (auto _ : state) {
    model->CalcMassMatrix(M);
    benchmark::DoNotOptimize(M.data());
  }
  Report(state, a0, which);
}

void BM_BiasTorques(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  auto model = Make(which);
  model->SetState(WamPressingPose(), Eigen::VectorXd::Constant(7, 0.1));
  Eigen::VectorXd h(7);
  const std::int64_t a0 = palpate::test::ThreadAllocations();
  for (auto _ : state) {
    model->CalcBiasTorques(h);
    benchmark::DoNotOptimize(h.data());
  }
  Report(state, a0, which);
}

void BM_WamMultibodyDerivative(benchmark::State& state) {
  WamMultibody plant(DefaultWamConfig());
  Eigen::Matrix<double, 28, 1> x, xdot;
  Eigen::VectorXd tau(7);
  plant.MakeRestState(WamPressingPose(), x.data(), tau);
  x.segment<7>(7).setConstant(0.1);
  Eigen::Matrix<double, 6, 1> F;
  F << 0, 0, 0, 0, 0, 10;
  const std::int64_t a0 = palpate::test::ThreadAllocations();
  for (auto _ : state) {
    x[0] += 1e-9;
    plant.CalcDerivatives(x.data(), tau, F, xdot.data());
    benchmark::DoNotOptimize(xdot.data());
  }
  state.counters["allocs/call"] =
      static_cast<double>(palpate::test::ThreadAllocations() - a0) / static_cast<double>(state.iterations());
}

BENCHMARK(BM_SetStateFkJacobian)->Arg(0)->Arg(1);
BENCHMARK(BM_MassMatrix)->Arg(0)->Arg(1);
BENCHMARK(BM_BiasTorques)->Arg(0)->Arg(1);
BENCHMARK(BM_WamMultibodyDerivative);

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
