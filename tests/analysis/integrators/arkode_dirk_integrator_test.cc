// ArkodeDirkIntegrator (systems/analysis/integrators/arkode_dirk_integrator.h) through MakeIntegrator:
// "arkode-dirk", an L-stable SDIRK with Newton iteration on a finite-difference Jacobian: it steps a stiff problem by
// the accuracy of its solution, not by its fastest eigenvalue; a Restart keeps the step size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "systems/analysis/integrator.h"
#include "tests/analysis/integrators/test_odes.h"

namespace palpate {
namespace {

// x' = -1e5 (x - cos t): x follows cos t after a 10 us transient; explicit methods need |h| < ~3e-5 s throughout.
class StiffFollower : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  bool CalcDerivatives(double t, const double* x, double* xdot) override {
    xdot[0] = -1e5 * (x[0] - std::cos(t));
    return true;
  }
};

IntegratorStats Follow(const std::string& name, double t_end, double* x_end) {
  StiffFollower ode;
  std::vector<double> x = {0.0};
  auto integrator = MakeIntegrator(name);
  IntegratorSettings s;
  s.rtol = 1e-6;
  s.atol = 1e-8;
  s.max_steps_per_advance = 10000000;
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  EXPECT_EQ(integrator->Advance(t_end, t_end).status, AdvanceStatus::kReachedTime) << integrator->error_message();
  *x_end = x[0];
  return integrator->stats();
}

TEST(ArkodeDirkIntegratorTest, NameAndOneStep) {
  auto integrator = MakeIntegrator("arkode-dirk");
  EXPECT_EQ(integrator->name(), "arkode-dirk");
  EXPECT_TRUE(integrator->is_one_step());
}

TEST(ArkodeDirkIntegratorTest, StepsAStiffProblemByAccuracyWithAJacobian) {
  double x_dirk = 0, x_erk = 0;
  const IntegratorStats dirk = Follow("arkode-dirk", 2.0, &x_dirk);
  const IntegratorStats erk = Follow("arkode-erk", 2.0, &x_erk);
  std::printf("x' = -1e5 (x - cos t), [0, 2] s: arkode-dirk %ld steps %ld jac, arkode-erk %ld steps\n",
              (long)dirk.steps, (long)dirk.jacobian_evals, (long)erk.steps);
  // After the transient x = cos t + sin t / 1e5 to first order.
  const double x_exact = std::cos(2.0) + std::sin(2.0) * 1e-5;
  EXPECT_NEAR(x_dirk, x_exact, 1e-5);
  EXPECT_NEAR(x_erk, x_exact, 1e-5);
  EXPECT_GT(dirk.jacobian_evals, 0);
  // The explicit pair is held to |h lambda| < ~3.3 (h < 3.3e-5 s: about 6e4 steps); the implicit method's steps
  // follow the accuracy of x = cos t (about 3e3 at these tolerances).
  EXPECT_GT(erk.steps, 40000);
  EXPECT_GT(erk.steps, 10 * dirk.steps);
}

TEST(ArkodeDirkIntegratorTest, ARestartKeepsTheStepSize) {
  double x_restarted = 0, x_kept = 0;
  const IntegratorStats restarted = test::RunDecayWindows("arkode-dirk", 100, true, &x_restarted);
  const IntegratorStats kept = test::RunDecayWindows("arkode-dirk", 100, false, &x_kept);
  std::printf("arkode-dirk, 100 windows of 10 ms: %ld steps with a restart in each, %ld without\n",
              (long)restarted.steps, (long)kept.steps);
  EXPECT_NEAR(x_restarted, std::exp(-1.0), 1e-7);
  EXPECT_EQ(restarted.restarts, 100);
  EXPECT_LE(restarted.steps, kept.steps + 5);
}

}  // namespace
}  // namespace palpate
