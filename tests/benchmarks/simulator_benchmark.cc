// deps: palpate_analysis palpate_primitives
// The Simulator's own overhead: per integrator step on a trivial diagram (one IntegratorBlock fed by a Constant),
// per periodic discrete event (a 500 Hz ZeroOrderHold into that integrator: a restart every event), and per read-only
// event (a 2200 Hz sampler that costs no restart). Simulated 1 s per iteration; counter per_unit is the CPU time per step or per event.
#include <benchmark/benchmark.h>

#include "systems/analysis/simulator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/integrator_block.h"
#include "systems/primitives/zero_order_hold.h"

namespace palpate {
namespace {

class Sampler : public LeafSystem {
 public:
  explicit Sampler(double period) {
    DeclareVectorInputPort("x", 1);
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(
        period, 0.0, [this](const LeafContext& c, State& next) { next.discrete() = EvalVectorInput(c, 0); });
  }
};

enum class Kind { kSteps, kRestartingEvents, kReadOnlyEvents };

std::unique_ptr<Diagram> Make(Kind kind) {
  DiagramBuilder b;
  auto& c = b.AddSystem<Constant>("c", Eigen::VectorXd::Constant(1, 1.0));
  auto& integ = b.AddSystem<IntegratorBlock>("x", 1);
  if (kind == Kind::kRestartingEvents) {
    auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.002, 1);
    b.Connect(c.output("y"), zoh.input("u"));
    b.Connect(zoh.output("y"), integ.input("u"));
  } else {
    b.Connect(c.output("y"), integ.input("u"));
  }
  if (kind == Kind::kReadOnlyEvents) {
    auto& s = b.AddSystem<Sampler>("sampler", 1.0 / 2200.0);
    b.Connect(integ.output("y"), s.input("x"));
  }
  return b.Build("trivial");
}

void Run(benchmark::State& state, Kind kind, const std::string& integrator) {
  auto d = Make(kind);
  std::int64_t steps = 0, events = 0;
  for (auto _ : state) {
    // A step cap forces many steps on this trivial ODE, so the per-step cost is what is measured.
    SimulatorOptions options;
    options.integrator = integrator;
    options.rtol = 1e-6;
    options.max_step = kind == Kind::kSteps ? 1e-4 : 0.0;
    Simulator sim(*d, options);
    sim.AdvanceTo(1.0);
    const SimulatorStats s = sim.stats();
    steps += s.steps;
    events += s.discrete_updates;
  }
  state.counters["steps_per_run"] = static_cast<double>(steps) / state.iterations();
  state.counters["events_per_run"] = static_cast<double>(events) / state.iterations();
  const double per = kind == Kind::kSteps ? static_cast<double>(steps) : static_cast<double>(events);
  // CPU seconds per step (kSteps) or per event (the others), printed with an SI prefix.
  state.counters["per_unit"] = benchmark::Counter(per, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_StepOverhead_ERK(benchmark::State& s) { Run(s, Kind::kSteps, "arkode-erk"); }
void BM_StepOverhead_RK4(benchmark::State& s) { Run(s, Kind::kSteps, "rk4"); }
void BM_RestartingEvent_ERK(benchmark::State& s) { Run(s, Kind::kRestartingEvents, "arkode-erk"); }
void BM_RestartingEvent_CVODE_BDF(benchmark::State& s) { Run(s, Kind::kRestartingEvents, "cvode-bdf"); }
void BM_ReadOnlyEvent_ERK(benchmark::State& s) { Run(s, Kind::kReadOnlyEvents, "arkode-erk"); }
void BM_ReadOnlyEvent_CVODE_BDF(benchmark::State& s) { Run(s, Kind::kReadOnlyEvents, "cvode-bdf"); }
BENCHMARK(BM_StepOverhead_ERK)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepOverhead_RK4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RestartingEvent_ERK)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RestartingEvent_CVODE_BDF)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadOnlyEvent_ERK)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadOnlyEvent_CVODE_BDF)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
