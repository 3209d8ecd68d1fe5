// CvodeIntegrator (systems/analysis/integrators/cvode_integrator.h) through MakeIntegrator: "cvode-bdf" is BDF
// with Newton iteration on a finite-difference Jacobian, for stiff problems; "cvode-adams" is Adams-Moulton with
// fixed-point iteration (no Jacobian), for non-stiff ones; a Restart re-initializes the multistep history.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "systems/analysis/integrator.h"
#include "tests/analysis/integrators/test_odes.h"

namespace palpate {
namespace {

IntegratorStats Robertson(const std::string& name, double t_end, double* y0) {
  test::Robertson ode;
  std::vector<double> y = {1.0, 0.0, 0.0};
  auto integrator = MakeIntegrator(name);
  IntegratorSettings s;
  s.rtol = 1e-6;
  s.atol_per_state = {1e-10, 1e-14, 1e-10};
  s.max_steps_per_advance = 2000000;
  integrator->Initialize(&ode, 0.0, y.data(), s, {});
  EXPECT_EQ(integrator->Advance(t_end, t_end).status, AdvanceStatus::kReachedTime) << integrator->error_message();
  *y0 = y[0];
  return integrator->stats();
}

TEST(CvodeIntegratorTest, NamesAndMultistep) {
  for (const char* name : {"cvode-bdf", "cvode-adams"}) {
    auto integrator = MakeIntegrator(name);
    EXPECT_EQ(integrator->name(), name);
    EXPECT_FALSE(integrator->is_one_step());
  }
}

TEST(CvodeIntegratorTest, BdfUsesAJacobianAndStepsThroughStiffnessAdamsNeither) {
  double y_bdf = 0, y_adams = 0;
  const IntegratorStats bdf = Robertson("cvode-bdf", 4.0, &y_bdf);
  const IntegratorStats adams = Robertson("cvode-adams", 4.0, &y_adams);
  std::printf("Robertson [0, 4] s: cvode-bdf %ld steps %ld jac, cvode-adams %ld steps %ld jac\n", (long)bdf.steps,
              (long)bdf.jacobian_evals, (long)adams.steps, (long)adams.jacobian_evals);
  // Reference y1(4) = 0.9055186 (Hairer & Wanner II; CVODE's cvRoberts_dns).
  EXPECT_NEAR(y_bdf, 0.9055186, 1e-4);
  EXPECT_NEAR(y_adams, 0.9055186, 1e-4);
  EXPECT_GT(bdf.jacobian_evals, 0);
  EXPECT_EQ(adams.jacobian_evals, 0);  // fixed-point iteration: no Jacobian, no linear solve
  // Adams is held to |h lambda| of order one by the stiff eigenvalue (about -2e3 1/s here), BDF is not.
  EXPECT_GT(adams.steps, 10 * bdf.steps);
}

TEST(CvodeIntegratorTest, ARestartDropsTheHistory) {
  for (const char* name : {"cvode-bdf", "cvode-adams"}) {
    double x_restarted = 0, x_kept = 0;
    const IntegratorStats restarted = test::RunDecayWindows(name, 100, true, &x_restarted);
    const IntegratorStats kept = test::RunDecayWindows(name, 100, false, &x_kept);
    std::printf("%s, 100 windows of 10 ms: %ld steps %ld rhs with a restart in each, %ld steps %ld rhs without\n", name,
                (long)restarted.steps, (long)restarted.rhs_evals, (long)kept.steps, (long)kept.rhs_evals);
    EXPECT_NEAR(x_restarted, std::exp(-1.0), 1e-6) << name;
    EXPECT_NEAR(x_kept, std::exp(-1.0), 1e-6) << name;
    EXPECT_EQ(restarted.restarts, 100);
    EXPECT_EQ(kept.restarts, 0);
    // Each restart starts again at order 1 with a re-estimated first step: several steps per window instead of
    // about one.
    EXPECT_GT(restarted.steps, 2 * kept.steps) << name;
  }
}

}  // namespace
}  // namespace palpate
