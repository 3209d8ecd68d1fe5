// deps: palpate_integrators
// Cost of palpate's integrators under a 500 Hz zero-order hold: a held input changes every 2 ms and the integrator
// restarts (CVODE re-initializes, ARKODE resets keeping its step), against the same 2 ms stops with a continuous input
// and no restarts; and the
// per-step overhead on a trivial 1-state ODE.
//
//   build-<you>/tests/benchmarks/integrator_benchmark --benchmark_counters_tabular=true
//
// Counters per 2 ms window: us_per_window (thread CPU time), steps, rhs, jac, new_per_window (operator new calls).
// Per-step benchmark: ns_per_step (thread CPU time), rhs_per_step.

#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <string>
#include <vector>

#include "systems/analysis/integrator.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

/// CPU time of this thread (the machine is shared: wall time would count other processes).
double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// The input: a 5 Hz sine, either through a zero-order hold updated every 2 ms (the integrator restarts at every
/// update) or continuous (the baseline: the same excitation and the same 2 ms stops, no restarts).
struct Drive {
  bool held = true;
  double u = 0.0;
  double operator()(double t) const { return held ? u : std::sin(2.0 * M_PI * 5.0 * t); }
};

/// A damped oscillator (2 states) driven by the input.
class SmallLinear : public OdeSystem {
 public:
  Drive drive;
  int num_states() const override { return 2; }
  bool CalcDerivatives(double t, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -400.0 * x[0] - 4.0 * x[1] + 400.0 * drive(t);
    return true;
  }
};

/// 14 masses of 0.1 kg in a chain of springs of 2.5e4 N/m and dampers of 5 N s/m, the first driven by the input:
/// 28 states with frequencies up to about 1000 rad/s (the scale of a stiff fit of the WAM's spring-coupled cable
/// drives, with eigenvalues near 930 1/s).
class OscillatorChain : public OdeSystem {
 public:
  static constexpr int kMasses = 14;
  Drive drive;
  int num_states() const override { return 2 * kMasses; }
  bool CalcDerivatives(double t, const double* x, double* xdot) override {
    const double m = 0.1, k = 2.5e4, c = 5.0;
    const double* p = x;
    const double* v = x + kMasses;
    for (int i = 0; i < kMasses; ++i) {
      double f = i == 0 ? 100.0 * drive(t) : 0.0;
      // The first mass hangs on a spring to the wall; neighbours are coupled.
      const double pl = i == 0 ? 0.0 : p[i - 1], vl = i == 0 ? 0.0 : v[i - 1];
      f += -k * (p[i] - pl) - c * (v[i] - vl);
      if (i + 1 < kMasses) f += -k * (p[i] - p[i + 1]) - c * (v[i] - v[i + 1]);
      xdot[i] = v[i];
      xdot[kMasses + i] = f / m;
    }
    return true;
  }
};

/// x' = -x: the right-hand side costs nothing, so the time is the integrator's own.
class Trivial : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  bool CalcDerivatives(double, const double* x, double* xdot) override {
    xdot[0] = -x[0];
    return true;
  }
};

template <class Ode>
void BM_EventsEvery2ms(benchmark::State& state, std::string name, bool restart) {
  constexpr int kWindows = 500;  // 1 s of simulated time per iteration
  Ode ode;
  ode.drive.held = restart;
  std::vector<double> x(ode.num_states(), 0.0);
  IntegratorSettings s;
  s.rtol = 1e-6;
  s.atol = 1e-8;
  s.fixed_step = 2.5e-4;
  auto integrator = MakeIntegrator(name);
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  double t = 0.0;
  std::int64_t windows = 0;
  const std::int64_t allocations_before = test::ThreadAllocations();
  const double start = ThreadSeconds();
  for (auto _ : state) {
    for (int w = 0; w < kWindows; ++w) {
      const double t_next = t + 0.002;
      const AdvanceResult r = integrator->Advance(t_next, t_next);
      if (r.status != AdvanceStatus::kReachedTime) {
        state.SkipWithError(integrator->error_message().c_str());
        return;
      }
      t = t_next;
      // The held input changes: the derivatives change, so the integrator must restart.
      if (restart) {
        ode.drive.u = std::sin(2.0 * M_PI * 5.0 * t);
        integrator->Restart(t);
      }
      ++windows;
    }
  }
  const double elapsed = ThreadSeconds() - start;
  const IntegratorStats& st = integrator->stats();
  const double n = static_cast<double>(windows);
  state.counters["us_per_window"] = 1e6 * elapsed / n;
  state.counters["steps"] = st.steps / n;
  state.counters["rhs"] = st.rhs_evals / n;
  state.counters["jac"] = st.jacobian_evals / n;
  state.counters["new_per_window"] = (test::ThreadAllocations() - allocations_before) / n;
}

void BM_PerStep(benchmark::State& state, std::string name) {
  Trivial ode;
  std::vector<double> x = {1.0};
  IntegratorSettings s;
  s.rtol = 1e-6;
  s.atol = 1e-8;
  s.max_step = 1e-4;  // forces about one step per 0.1 ms for the variable-step integrators
  s.fixed_step = 1e-4;
  auto integrator = MakeIntegrator(name);
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  double t = 0.0;
  const double start = ThreadSeconds();
  for (auto _ : state) {
    t += 0.1;
    if (integrator->Advance(t, t).status != AdvanceStatus::kReachedTime) {
      state.SkipWithError(integrator->error_message().c_str());
      return;
    }
    x[0] = 1.0;  // keep the state away from underflow
    integrator->Restart(t);
  }
  const double elapsed = ThreadSeconds() - start;
  const double steps = static_cast<double>(integrator->stats().steps);
  state.counters["ns_per_step"] = 1e9 * elapsed / steps;
  state.counters["rhs_per_step"] = integrator->stats().rhs_evals / steps;
}

void RegisterAll() {
  const std::vector<std::string> variable = {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"};
  for (const std::string& name : variable) {
    for (bool restart : {true, false}) {
      const std::string suffix = name + (restart ? "/restart" : "/no_restart");
      benchmark::RegisterBenchmark(("Events2ms/linear2/" + suffix).c_str(), BM_EventsEvery2ms<SmallLinear>, name,
                                   restart)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("Events2ms/chain28/" + suffix).c_str(), BM_EventsEvery2ms<OscillatorChain>, name,
                                   restart)
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const std::string& name : IntegratorNames()) {
    benchmark::RegisterBenchmark(("PerStep/trivial1/" + name).c_str(), BM_PerStep, name)->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace palpate

int main(int argc, char** argv) {
  palpate::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
