// ArkodeErkIntegrator (systems/analysis/integrators/arkode_erk_integrator.h) through MakeIntegrator: "arkode-erk",
// the explicit Dormand-Prince 5(4) pair (7 stages, first same as last), no Jacobian; a Restart keeps the step size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "systems/analysis/integrator.h"
#include "tests/analysis/integrators/test_odes.h"

namespace palpate {
namespace {

TEST(ArkodeErkIntegratorTest, NameAndOneStep) {
  auto integrator = MakeIntegrator("arkode-erk");
  EXPECT_EQ(integrator->name(), "arkode-erk");
  EXPECT_TRUE(integrator->is_one_step());
}

TEST(ArkodeErkIntegratorTest, SixNewRightHandSidesPerStepAndNoJacobian) {
  test::HarmonicOscillator ode(M_PI);
  std::vector<double> x = {1.0, 0.0};
  auto integrator = MakeIntegrator("arkode-erk");
  IntegratorSettings s;
  s.rtol = 1e-8;
  s.atol = 1e-10;
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  ASSERT_EQ(integrator->Advance(10.0, 10.0).status, AdvanceStatus::kReachedTime);
  const IntegratorStats& st = integrator->stats();
  std::printf("arkode-erk oscillator [0, 10] s: %ld steps, %ld rejected, %ld rhs\n", (long)st.steps,
              (long)st.rejected_steps, (long)st.rhs_evals);
  EXPECT_NEAR(x[0], 1.0, 1e-6);  // cos(10 pi)
  EXPECT_EQ(st.jacobian_evals, 0);
  // First same as last: 7 stages, 6 new evaluations per attempted step (plus a few to pick the first step).
  const long attempts = st.steps + st.rejected_steps;
  EXPECT_GE(st.rhs_evals, 6 * st.steps);
  EXPECT_LE(st.rhs_evals, 6 * attempts + 12);
}

TEST(ArkodeErkIntegratorTest, ARestartKeepsTheStepSize) {
  double x_restarted = 0, x_kept = 0;
  const IntegratorStats restarted = test::RunDecayWindows("arkode-erk", 100, true, &x_restarted);
  const IntegratorStats kept = test::RunDecayWindows("arkode-erk", 100, false, &x_kept);
  std::printf(
      "arkode-erk, 100 windows of 10 ms: %ld steps %ld rhs with a restart in each, %ld steps %ld rhs "
      "without\n",
      (long)restarted.steps, (long)restarted.rhs_evals, (long)kept.steps, (long)kept.rhs_evals);
  EXPECT_NEAR(x_restarted, std::exp(-1.0), 1e-7);
  EXPECT_EQ(restarted.restarts, 100);
  // The same steps; a reset costs at most the one evaluation at the new start (the FSAL stage), not a new
  // first-step estimate.
  EXPECT_LE(restarted.steps, kept.steps + 5);
  EXPECT_LE(restarted.rhs_evals, kept.rhs_evals + 2 * 100);
}

}  // namespace
}  // namespace palpate
