// ArkodeErkIntegrator (systems/analysis/integrators/arkode_erk_integrator.h) through MakeIntegrator: "arkode-erk",
// the explicit Dormand-Prince 5(4) pair (7 stages, first same as last), "arkode-erk3", Bogacki-Shampine 3(2) (4
// stages, first same as last); no Jacobian; a Restart keeps the step size.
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

// The lower-order pair: its right-hand sides per step, and an error that falls with the tolerance at the rate of
// their order (the global error of a pair run at tolerance tol scales about as tol, whatever the order; the steps
// it takes for that grow as tol^(-1/p)).
TEST(ArkodeErkIntegratorTest, BogackiShampineTakesThreeRightHandSidesPerStep) {
  struct Case {
    const char* name;
    int order;
    double rhs_per_step;  // new evaluations per attempted step
  };
  for (const Case& c : {Case{"arkode-erk3", 3, 3.0}}) {
    auto integrator = MakeIntegrator(c.name);
    EXPECT_EQ(integrator->name(), c.name);
    EXPECT_TRUE(integrator->is_one_step());
    long steps[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      test::HarmonicOscillator ode(M_PI);
      std::vector<double> x = {1.0, 0.0};
      IntegratorSettings s;
      s.rtol = k == 0 ? 1e-6 : 1e-8;
      s.atol = s.rtol * 1e-2;
      integrator->Initialize(&ode, 0.0, x.data(), s, {});
      ASSERT_EQ(integrator->Advance(10.0, 10.0).status, AdvanceStatus::kReachedTime) << c.name;
      const IntegratorStats& st = integrator->stats();
      std::printf("%s oscillator [0, 10] s, rtol %g: %ld steps, %ld rejected, %ld rhs, x(10) - 1 = %.2e\n", c.name,
                  s.rtol, (long)st.steps, (long)st.rejected_steps, (long)st.rhs_evals, x[0] - 1.0);
      EXPECT_NEAR(x[0], 1.0, 5e3 * s.rtol) << c.name;  // cos(10 pi)
      EXPECT_EQ(st.jacobian_evals, 0);
      const long attempts = st.steps + st.rejected_steps;
      EXPECT_GE(st.rhs_evals, static_cast<long>(c.rhs_per_step * st.steps) - 1) << c.name;
      EXPECT_LE(st.rhs_evals, static_cast<long>((c.rhs_per_step + 1) * attempts) + 12) << c.name;
      steps[k] = st.steps;
    }
    // 100 times tighter: about 100^(1/order) times the steps (4.6 for order 3).
    const double ratio = static_cast<double>(steps[1]) / steps[0];
    EXPECT_GT(ratio, 0.6 * std::pow(100.0, 1.0 / c.order)) << c.name;
    EXPECT_LT(ratio, 1.6 * std::pow(100.0, 1.0 / c.order)) << c.name;
  }
}

// On a smooth problem whose steps no event bounds, the fifth-order pair needs fewer right-hand sides at a tight
// tolerance: why the Simulator's default stays "arkode-erk" while the press (steps bounded by its 2 ms ticks, a
// loose tolerance) uses "arkode-erk3".
TEST(ArkodeErkIntegratorTest, DormandPrinceIsCheaperOnASmoothProblemAtTightTolerance) {
  long rhs[2] = {0, 0};
  const char* names[2] = {"arkode-erk", "arkode-erk3"};
  for (int i = 0; i < 2; ++i) {
    test::HarmonicOscillator ode(M_PI);
    std::vector<double> x = {1.0, 0.0};
    auto integrator = MakeIntegrator(names[i]);
    IntegratorSettings s;
    s.rtol = 1e-6;
    s.atol = 1e-8;
    integrator->Initialize(&ode, 0.0, x.data(), s, {});
    ASSERT_EQ(integrator->Advance(10.0, 10.0).status, AdvanceStatus::kReachedTime);
    EXPECT_NEAR(x[0], 1.0, 1e-3) << names[i];
    rhs[i] = integrator->stats().rhs_evals;
  }
  std::printf("oscillator [0, 10] s at rtol 1e-6: arkode-erk %ld rhs, arkode-erk3 %ld rhs\n", rhs[0], rhs[1]);
  EXPECT_LT(1.5 * rhs[0], rhs[1]);
}

TEST(ArkodeErkIntegratorTest, BogackiShampineRestartKeepsTheStepSize) {
  double x_restarted = 0, x_kept = 0;
  const IntegratorStats restarted = test::RunDecayWindows("arkode-erk3", 100, true, &x_restarted);
  const IntegratorStats kept = test::RunDecayWindows("arkode-erk3", 100, false, &x_kept);
  EXPECT_NEAR(x_restarted, std::exp(-1.0), 1e-6);
  EXPECT_EQ(restarted.restarts, 100);
  EXPECT_LE(restarted.steps, kept.steps + 5);
  EXPECT_LE(restarted.rhs_evals, kept.rhs_evals + 2 * 100);
}

}  // namespace
}  // namespace palpate
