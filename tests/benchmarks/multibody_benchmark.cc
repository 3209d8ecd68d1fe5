// deps: palpate_plant
// The plant's multibody hot path: Simbody's realization against the compiled recursion (ArticulatedBodyDynamics)
// on the WAM with its hand and BioTac body.
//   - Rhs/*: what one right-hand side of WamBioTacPlant asks of WamMultibody at a new state: the BioTac pose and
//     velocity (for the contact), then the 28 derivatives with the contact force applied. The state moves at every
//     iteration, so no cached realization is reused.
//   - Recursion/*: the recursion's parts alone: kinematics (SetState), forward dynamics by the articulated-body
//     algorithm and by the mass matrix + Cholesky, the mass matrix, the bias forces and a frame Jacobian.
//   - Simbody/*: the corresponding Simbody calls (realize to Acceleration, calcM, calcFrameJacobian).
// Run: build/tests/benchmarks/multibody_benchmark [--benchmark_repetitions=5 --benchmark_report_aggregates_only]
#include <benchmark/benchmark.h>

#include "plant/articulated_body_dynamics.h"
#include "plant/wam_multibody.h"
#include "plant/wam_simbody_model.h"

namespace palpate {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// A rest state in the pressing pose, moving, with a 10 N press on the BioTac.
struct RhsFixture {
  explicit RhsFixture(WamDynamics dynamics) : plant(DefaultWamConfig(), MakeOptions(dynamics)), tau(7) {
    plant.MakeRestState(WamPressingPose(), x.data(), tau);
    for (int j = 0; j < 7; ++j) x[7 + j] = 0.05 * (j + 1);
    F << 0.0, 0.02, 0.0, 0.5, -0.3, 10.0;
  }
  static WamMultibodyOptions MakeOptions(WamDynamics dynamics) {
    WamMultibodyOptions o;
    o.dynamics = dynamics;
    return o;
  }
  WamMultibody plant;
  Eigen::Matrix<double, 28, 1> x, xdot;
  Eigen::VectorXd tau;
  Vector6d F;
};

void RunRhs(benchmark::State& state, WamDynamics dynamics) {
  RhsFixture f(dynamics);
  Eigen::Isometry3d X_WB;
  Vector6d V_WB;
  double dq = 1e-9;
  for (auto _ : state) {
    f.x[3] += dq;
    dq = -dq;
    f.plant.CalcBioTacKinematics(f.x.data(), &X_WB, &V_WB);
    f.plant.CalcDerivatives(f.x.data(), f.tau, f.F, f.xdot.data());
    benchmark::DoNotOptimize(f.xdot.data());
    benchmark::DoNotOptimize(X_WB.data());
  }
}
void BM_RhsSimbody(benchmark::State& state) { RunRhs(state, WamDynamics::kSimbody); }
void BM_RhsFast(benchmark::State& state) { RunRhs(state, WamDynamics::kFast); }
BENCHMARK(BM_RhsSimbody)->Name("Rhs/simbody");
BENCHMARK(BM_RhsFast)->Name("Rhs/fast");

struct RecursionFixture {
  RecursionFixture() : model(DefaultWamConfig()), abd(model), frame(abd.FrameIndex("biotac")) {
    const Eigen::Matrix<double, 7, 1> q0 = WamPressingPose();
    for (int j = 0; j < 7; ++j) {
      q[j] = q0[j];
      u[j] = 0.05 * (j + 1);
      tau[j] = 0.5 * (j - 3);
    }
    F << 0.0, 0.02, 0.0, 0.5, -0.3, 10.0;
  }
  WamSimbodyModel model;
  ArticulatedBodyDynamics abd;
  int frame;
  double q[7], u[7], tau[7], udot[7];
  Vector6d F;
};

void BM_Kinematics(benchmark::State& state) {
  RecursionFixture f;
  for (auto _ : state) {
    f.q[3] += 1e-12;
    f.abd.SetState(f.q, f.u);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kinematics)->Name("Recursion/kinematics");

void BM_Aba(benchmark::State& state) {
  RecursionFixture f;
  for (auto _ : state) {
    f.q[3] += 1e-12;
    f.abd.SetState(f.q, f.u);
    f.abd.CalcForwardDynamics(f.tau, f.frame, f.F, f.udot);
    benchmark::DoNotOptimize(f.udot);
  }
}
BENCHMARK(BM_Aba)->Name("Recursion/kinematics+forward_dynamics_ABA");

void BM_Crb(benchmark::State& state) {
  RecursionFixture f;
  for (auto _ : state) {
    f.q[3] += 1e-12;
    f.abd.SetState(f.q, f.u);
    f.abd.CalcForwardDynamicsCrb(f.tau, f.frame, f.F, f.udot);
    benchmark::DoNotOptimize(f.udot);
  }
}
BENCHMARK(BM_Crb)->Name("Recursion/kinematics+forward_dynamics_CRB+Cholesky");

void BM_MassMatrix(benchmark::State& state) {
  RecursionFixture f;
  f.abd.SetState(f.q, f.u);
  ArticulatedBodyDynamics::MatrixNd M;
  for (auto _ : state) {
    f.abd.CalcMassMatrix(&M);
    benchmark::DoNotOptimize(M.data());
  }
}
BENCHMARK(BM_MassMatrix)->Name("Recursion/mass_matrix");

void BM_Bias(benchmark::State& state) {
  RecursionFixture f;
  f.abd.SetState(f.q, f.u);
  ArticulatedBodyDynamics::VectorNd h;
  for (auto _ : state) {
    f.abd.CalcBiasForces(&h);
    benchmark::DoNotOptimize(h.data());
  }
}
BENCHMARK(BM_Bias)->Name("Recursion/bias_forces");

void BM_Jacobian(benchmark::State& state) {
  RecursionFixture f;
  f.abd.SetState(f.q, f.u);
  ArticulatedBodyDynamics::Matrix6Nd J;
  for (auto _ : state) {
    f.abd.CalcFrameJacobian(f.frame, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_Jacobian)->Name("Recursion/frame_jacobian");

void BM_SimbodyRealize(benchmark::State& state) {
  RecursionFixture f;
  SimTK::State& s = f.model.state();
  for (auto _ : state) {
    f.q[3] += 1e-12;
    for (int j = 0; j < 7; ++j) {
      s.updQ()[j] = f.q[j];
      s.updU()[j] = f.u[j];
    }
    f.model.system().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}
BENCHMARK(BM_SimbodyRealize)->Name("Simbody/set_state+realize_acceleration");

void BM_SimbodyMassMatrix(benchmark::State& state) {
  RecursionFixture f;
  f.model.system().realize(f.model.state(), SimTK::Stage::Velocity);
  SimTK::Matrix M;
  for (auto _ : state) {
    f.model.matter().calcM(f.model.state(), M);
    benchmark::DoNotOptimize(M(0, 0));
  }
}
BENCHMARK(BM_SimbodyMassMatrix)->Name("Simbody/calcM");

void BM_SimbodyJacobian(benchmark::State& state) {
  RecursionFixture f;
  f.model.system().realize(f.model.state(), SimTK::Stage::Velocity);
  SimTK::RowVector_<SimTK::SpatialVec> J;
  for (auto _ : state) {
    f.model.matter().calcFrameJacobian(f.model.state(), f.model.biotac_body(), SimTK::Vec3(0), J);
    benchmark::DoNotOptimize(J[0][0][0]);
  }
}
BENCHMARK(BM_SimbodyJacobian)->Name("Simbody/calcFrameJacobian");

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
