// deps: palpate_framework palpate_primitives
// Output evaluation and discrete update of two diagrams: a chain of 100 Gains and the 20-block mixed diagram of
// tests/support/test_diagrams.h. Reports the time per evaluation and per block (counter "per_block", CPU s).
#include <benchmark/benchmark.h>

#include "systems/framework/compiled_model.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/test_diagrams.h"

namespace palpate {
namespace {

void Report(benchmark::State& state, int blocks, std::int64_t allocations) {
  state.counters["blocks"] = blocks;
  // Seconds of CPU time per block per evaluation (printed with an SI prefix: "10n" is 10 ns).
  state.counters["per_block"] =
      benchmark::Counter(blocks, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs"] = static_cast<double>(allocations);
}

void BM_GainChainOutput(benchmark::State& state) {
  auto d = test::MakeGainChain(100);
  auto ctx = d->CreateDefaultContext();
  ctx->EvalVectorOutput(0);
  const std::int64_t before = test::ThreadAllocations();
  double t = 0;
  for (auto _ : state) {
    ctx->SetTime(t += 1e-3);  // invalidates: every Gain is recomputed
    benchmark::DoNotOptimize(ctx->EvalVectorOutput(0)[0]);
  }
  Report(state, 101, test::ThreadAllocations() - before);
}
BENCHMARK(BM_GainChainOutput);

void BM_MixedOutput(benchmark::State& state) {
  auto d = test::MakeMixedDiagram();
  auto ctx = d->CreateDefaultContext();
  ctx->EvalVectorOutput(0);
  ctx->EvalVectorOutput(1);
  const std::int64_t before = test::ThreadAllocations();
  double t = 0;
  for (auto _ : state) {
    ctx->SetTime(t += 1e-3);
    benchmark::DoNotOptimize(ctx->EvalVectorOutput(0)[0]);
    benchmark::DoNotOptimize(ctx->EvalVectorOutput(1)[0]);
  }
  Report(state, 20, test::ThreadAllocations() - before);
}
BENCHMARK(BM_MixedOutput);

void BM_MixedDiscreteUpdate(benchmark::State& state) {
  auto d = test::MakeMixedDiagram();
  auto ctx = d->CreateDefaultContext();
  const auto& events = d->compiled_model().periodic_events;
  ctx->RunUpdates(events.data(), static_cast<int>(events.size()));
  const std::int64_t before = test::ThreadAllocations();
  for (auto _ : state) {
    // Both holds sample: their inputs are re-evaluated through the schedule, then committed.
    ctx->RunUpdates(events.data(), static_cast<int>(events.size()));
  }
  Report(state, 20, test::ThreadAllocations() - before);
}
BENCHMARK(BM_MixedDiscreteUpdate);

void BM_MixedDerivatives(benchmark::State& state) {
  auto d = test::MakeMixedDiagram();
  auto ctx = d->CreateDefaultContext();
  Eigen::VectorXd xdot(d->num_continuous_states());
  double t = 0;
  for (auto _ : state) {
    ctx->SetTime(t += 1e-3);
    ctx->CalcTimeDerivatives(xdot);
    benchmark::DoNotOptimize(xdot[0]);
  }
  Report(state, 20, 0);
}
BENCHMARK(BM_MixedDerivatives);

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
