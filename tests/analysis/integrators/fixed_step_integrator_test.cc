// Fixed-step Euler and RK4: observed order, landing on tstop, no heap allocation in Advance.

#include "systems/analysis/integrators/fixed_step_integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/analysis/integrators/test_odes.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

double OscillatorError(const std::string& name, double h, double t_final) {
  test::HarmonicOscillator ode(1.0);
  std::vector<double> x = {1.0, 0.0};
  auto integrator = MakeIntegrator(name);
  IntegratorSettings s;
  s.fixed_step = h;
  s.max_steps_per_advance = 10000000;
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  const AdvanceResult r = integrator->Advance(t_final, t_final);
  EXPECT_EQ(r.status, AdvanceStatus::kReachedTime);
  EXPECT_EQ(r.t, t_final);
  EXPECT_NEAR(static_cast<double>(integrator->stats().steps), t_final / h, 1.0);
  double xe[2];
  ode.Exact(t_final, xe);
  return std::hypot(x[0] - xe[0], x[1] - xe[1]);
}

TEST(FixedStepIntegratorTest, ConvergesAtItsOrder) {
  struct Case {
    const char* name;
    double h0, t_final, order;
  };
  for (const Case& c : {Case{"euler", 1e-3, 2.0, 1.0}, Case{"rk4", 0.04, 20.0, 4.0}}) {
    double previous = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double h = c.h0 / (1 << k);
      const double err = OscillatorError(c.name, h, c.t_final);
      if (k > 0) {
        const double observed = std::log2(previous / err);
        std::printf("%-6s h %.6f: error %.4e, observed order %.3f\n", c.name, h, err, observed);
        EXPECT_NEAR(observed, c.order, 0.1) << c.name << " h " << h;
      } else {
        std::printf("%-6s h %.6f: error %.4e\n", c.name, h, err);
      }
      previous = err;
    }
  }
}

TEST(FixedStepIntegratorTest, ShortensTheLastStepToLandOnTstop) {
  test::ExponentialDecay ode(1.0);
  std::vector<double> x = {1.0};
  auto integrator = MakeIntegrator("rk4");
  IntegratorSettings s;
  s.fixed_step = 0.003;
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  const AdvanceResult r = integrator->Advance(0.01, 0.01);  // 3 full steps and one of 1 ms
  EXPECT_EQ(r.t, 0.01);
  EXPECT_EQ(integrator->stats().steps, 4);
  EXPECT_NEAR(x[0], std::exp(-0.01), 1e-12);
}

TEST(FixedStepIntegratorTest, AdvanceAllocatesNothing) {
  for (const char* name : {"euler", "rk4"}) {
    test::FallingBall ode;
    std::vector<double> x = {1.0, 0.0};
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.fixed_step = 1e-3;
    integrator->Initialize(&ode, 0.0, x.data(), s, {CrossingDirection::kFalling});
    int roots = 0;
    test::AllocationCounter counter;
    double t = 0.0;
    while (t < 3.0) {
      const AdvanceResult r = integrator->Advance(std::min(3.0, t + 0.00045), std::min(3.0, t + 0.002));
      ASSERT_NE(r.status, AdvanceStatus::kFailure);
      t = r.t;
      if (r.status == AdvanceStatus::kRootFound) {
        ++roots;
        x[1] = -0.9 * x[1];
        integrator->Restart(t);
      }
    }
    EXPECT_EQ(counter.count(), 0) << name;
    EXPECT_GE(roots, 2) << name;
  }
}

}  // namespace
}  // namespace palpate
