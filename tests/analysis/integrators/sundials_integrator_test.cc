// The SUNDIALS integrators (cvode-bdf, cvode-adams, arkode-erk, arkode-dirk) against analytic solutions and
// published reference values; dense output; failures.

#include "systems/analysis/integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/analysis/integrators/test_odes.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using test::VariableStepNames;

// Max |x - x_exact| over outputs every 0.25 s of a 20 s run (read from the dense output: tstop = 20 s).
template <class Ode, class Exact>
double GlobalError(const std::string& name, Ode* ode, std::vector<double> x, double rtol, Exact exact,
                   IntegratorStats* stats) {
  auto integrator = MakeIntegrator(name);
  IntegratorSettings s;
  s.rtol = rtol;
  s.atol = 1e-2 * rtol;
  integrator->Initialize(ode, 0.0, x.data(), s, {});
  std::vector<double> xe(x.size());
  double err = 0.0;
  for (int k = 1; k <= 80; ++k) {
    const double t = 0.25 * k;
    const AdvanceResult r = integrator->Advance(t, 20.0);
    EXPECT_EQ(r.status, AdvanceStatus::kReachedTime) << name << ": " << integrator->error_message();
    EXPECT_EQ(r.t, t);
    exact(t, xe.data());
    for (size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(x[i] - xe[i]));
  }
  *stats = integrator->stats();
  return err;
}

TEST(SundialsIntegratorTest, ErrorFollowsToleranceOnDecayAndOscillator) {
  const double rtols[] = {1e-4, 1e-6, 1e-8, 1e-10};
  for (const std::string& name : VariableStepNames()) {
    for (int problem = 0; problem < 2; ++problem) {
      double errs[4];
      for (int k = 0; k < 4; ++k) {
        IntegratorStats st;
        if (problem == 0) {
          test::ExponentialDecay ode(1.0);
          errs[k] = GlobalError(
              name, &ode, {1.0}, rtols[k], [&](double t, double* xe) { xe[0] = ode.Exact(1.0, t); }, &st);
        } else {
          test::HarmonicOscillator ode(M_PI);
          errs[k] = GlobalError(
              name, &ode, {1.0, 0.0}, rtols[k], [&](double t, double* xe) { ode.Exact(t, xe); }, &st);
        }
        std::printf("%-12s %-11s rtol %.0e: global error %.3e  steps %ld  rhs %ld  jac %ld  rejected %ld\n",
                    name.c_str(), problem == 0 ? "decay" : "oscillator", rtols[k], errs[k], (long)st.steps,
                    (long)st.rhs_evals, (long)st.jacobian_evals, (long)st.rejected_steps);
        EXPECT_LT(errs[k], 1e4 * rtols[k]) << name << " problem " << problem << " rtol " << rtols[k];
      }
      EXPECT_GE(errs[0] / errs[3], 1e4) << name << " problem " << problem << ": error does not fall with rtol";
    }
  }
}

TEST(SundialsIntegratorTest, RobertsonStiffKineticsImplicitFarFewerStepsThanExplicit) {
  // Reference at t = 40 (Hairer & Wanner II; CVODE's cvRoberts_dns example prints the same to 7 digits).
  const double ref[3] = {0.7158270687, 9.185534765e-6, 0.2841637457};
  IntegratorSettings s;
  s.rtol = 1e-6;
  // y2 stays below 4e-5: its absolute tolerance must be far below that, or it is integrated with no accuracy.
  s.atol_per_state = {1e-10, 1e-14, 1e-10};
  s.max_steps_per_advance = 2000000;
  long steps[3] = {0, 0, 0};
  const char* names[3] = {"cvode-bdf", "arkode-dirk", "arkode-erk"};
  for (int k = 0; k < 3; ++k) {
    test::Robertson ode;
    std::vector<double> y = {1.0, 0.0, 0.0};
    auto integrator = MakeIntegrator(names[k]);
    integrator->Initialize(&ode, 0.0, y.data(), s, {});
    const AdvanceResult r = integrator->Advance(40.0, 40.0);
    ASSERT_EQ(r.status, AdvanceStatus::kReachedTime) << names[k] << ": " << integrator->error_message();
    steps[k] = integrator->stats().steps;
    std::printf("%-12s Robertson t=40: y = %.10f %.10e %.10f  steps %ld  rhs %ld  jac %ld  rejected %ld\n", names[k],
                y[0], y[1], y[2], steps[k], (long)integrator->stats().rhs_evals,
                (long)integrator->stats().jacobian_evals, (long)integrator->stats().rejected_steps);
    EXPECT_NEAR(y[0], ref[0], 1e-4 * ref[0]) << names[k];
    EXPECT_NEAR(y[1], ref[1], 1e-3 * ref[1]) << names[k];
    EXPECT_NEAR(y[2], ref[2], 1e-4 * ref[2]) << names[k];
  }
  // Steps per unit time on the same interval [0, 40] s and tolerances: the explicit pair is held to |h lambda| of a
  // few by the stiff eigenvalue (about -3e3 1/s), the L-stable implicit methods step by the accuracy of the slow
  // solution (arkode-dirk is also 1e3 times more accurate here than cvode-bdf, hence its extra steps).
  EXPECT_GT(steps[2], 10 * steps[0]);
  EXPECT_GT(steps[2], 10 * steps[1]);
  // After the transient the gap opens: from the state at t = 40, steps per second over [40, 400] s for the implicit
  // methods and over [40, 42] s for the explicit one (it would need about 3e5 steps for the whole 360 s).
  double rate[3];
  for (int k = 0; k < 3; ++k) {
    test::Robertson ode;
    std::vector<double> y(ref, ref + 3);
    auto integrator = MakeIntegrator(names[k]);
    integrator->Initialize(&ode, 40.0, y.data(), s, {});
    const double t_end = k == 2 ? 42.0 : 400.0;
    const AdvanceResult r = integrator->Advance(t_end, t_end);
    ASSERT_EQ(r.status, AdvanceStatus::kReachedTime) << names[k] << ": " << integrator->error_message();
    rate[k] = integrator->stats().steps / (t_end - 40.0);
    std::printf("%-12s Robertson [40, %g] s: %ld steps, %.3g steps/s, y = %.8f %.6e %.8f\n", names[k], t_end,
                (long)integrator->stats().steps, rate[k], y[0], y[1], y[2]);
    EXPECT_NEAR(y[0] + y[1] + y[2], 1.0, 1e-6) << names[k];  // mass is conserved
  }
  EXPECT_GT(rate[2], 100 * rate[0]);
  EXPECT_GT(rate[2], 100 * rate[1]);
}

TEST(SundialsIntegratorTest, IntermediateToutsChangeNothingAndCauseNoRestarts) {
  // A 100 Hz zero-order hold restarts the integrator every 10 ms; a 2200 Hz sampler reads the state in between.
  for (const std::string& name : IntegratorNames()) {
    std::vector<double> ends[2];
    IntegratorStats stats[2];
    for (int with_samples = 0; with_samples < 2; ++with_samples) {
      test::DrivenOscillator ode;
      std::vector<double> x = {0.01, 0.0};
      auto integrator = MakeIntegrator(name);
      IntegratorSettings s;
      s.rtol = 1e-8;
      s.atol = 1e-10;
      s.fixed_step = 2.5e-4;
      integrator->Initialize(&ode, 0.0, x.data(), s, {});
      int sample = 1;
      for (int w = 1; w <= 50; ++w) {
        const double t_end = 0.01 * w;
        for (; with_samples && sample / 2200.0 < t_end; ++sample) {
          const AdvanceResult r = integrator->Advance(sample / 2200.0, t_end);
          ASSERT_EQ(r.status, AdvanceStatus::kReachedTime) << name << integrator->error_message();
        }
        const AdvanceResult r = integrator->Advance(t_end, t_end);
        ASSERT_EQ(r.status, AdvanceStatus::kReachedTime) << name << integrator->error_message();
        ASSERT_EQ(r.t, t_end);
        ends[with_samples].insert(ends[with_samples].end(), x.begin(), x.end());
        ode.u = (w % 2) ? 4.0 : -1.0;
        integrator->Restart(t_end);
      }
      stats[with_samples] = integrator->stats();
    }
    double diff = 0.0;
    for (size_t i = 0; i < ends[0].size(); ++i) diff = std::max(diff, std::abs(ends[0][i] - ends[1][i]));
    std::printf("%-12s with/without 2200 Hz touts: max state difference %.3e, steps %ld / %ld, restarts %ld / %ld\n",
                name.c_str(), diff, (long)stats[1].steps, (long)stats[0].steps, (long)stats[1].restarts,
                (long)stats[0].restarts);
    EXPECT_LE(diff, 1e-10) << name;
    EXPECT_EQ(stats[0].restarts, 50) << name;
    EXPECT_EQ(stats[1].restarts, stats[0].restarts) << name;
    EXPECT_EQ(stats[1].steps, stats[0].steps) << name;
  }
}

double TimeInMessage(const std::string& message) {
  const size_t at = message.find("t = ");
  return at == std::string::npos ? -1.0 : std::strtod(message.c_str() + at + 4, nullptr);
}

TEST(SundialsIntegratorTest, NanDerivativeOrFailingOdeStopsWithTheTime) {
  for (const std::string& name : IntegratorNames()) {
    for (bool report_failure : {false, true}) {
      test::TurnsBad ode(1.0, report_failure);
      std::vector<double> x = {1.0};
      auto integrator = MakeIntegrator(name);
      IntegratorSettings s;
      s.fixed_step = 1e-2;
      integrator->Initialize(&ode, 0.0, x.data(), s, {});
      const AdvanceResult r = integrator->Advance(2.0, 2.0);
      const std::string& m = integrator->error_message();
      std::printf("%-12s %s\n", name.c_str(), m.c_str());
      EXPECT_EQ(r.status, AdvanceStatus::kFailure) << name;
      EXPECT_NE(m.find(name), std::string::npos) << m;
      EXPECT_NE(m.find(report_failure ? "CalcDerivatives failed" : "state 0 is nan"), std::string::npos) << m;
      const double t_fail = TimeInMessage(m);
      EXPECT_GT(t_fail, 1.0) << m;
      EXPECT_LT(t_fail, 1.5) << m;
      // A failed integrator stays failed until restarted.
      EXPECT_EQ(integrator->Advance(2.0, 2.0).status, AdvanceStatus::kFailure);
    }
  }
}

TEST(SundialsIntegratorTest, RejectsBadSettings) {
  test::HarmonicOscillator ode(1.0);
  std::vector<double> x = {1.0, 0.0};
  for (const std::string& name : VariableStepNames()) {
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.atol_per_state = {1e-8};  // one for two states
    EXPECT_THROW(integrator->Initialize(&ode, 0.0, x.data(), s, {}), std::invalid_argument) << name;
    s.atol_per_state.clear();
    s.rtol = 0.0;
    EXPECT_THROW(integrator->Initialize(&ode, 0.0, x.data(), s, {}), std::invalid_argument) << name;
    s.rtol = 1e-6;
    EXPECT_THROW(integrator->Initialize(&ode, 0.0, x.data(), s, {CrossingDirection::kRising}), std::invalid_argument);
  }
}

TEST(SundialsIntegratorTest, StopsExactlyAtTstopAndCountsRestarts) {
  for (const std::string& name : VariableStepNames()) {
    test::ExponentialDecay ode(1.0);
    std::vector<double> x = {1.0};
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    integrator->Initialize(&ode, 0.0, x.data(), s, {});
    double t = 0.0;
    test::AllocationCounter counter;  // operator new only: SUNDIALS' own malloc is not counted
    for (int k = 1; k <= 500; ++k) {
      const double t_event = 0.002 * k;
      const AdvanceResult r = integrator->Advance(t_event, t_event);
      ASSERT_EQ(r.status, AdvanceStatus::kReachedTime);
      EXPECT_EQ(r.t, t_event);
      t = r.t;
      integrator->Restart(t);
    }
    EXPECT_EQ(counter.count(), 0) << name;
    // CVODE restarts at order 1 in every 2 ms window, and the local errors of 500 windows add up.
    EXPECT_NEAR(x[0], std::exp(-1.0), 1e-7) << name;
    EXPECT_EQ(integrator->stats().restarts, 500);
    EXPECT_GT(integrator->stats().steps, 500);
    EXPECT_GE(integrator->stats().rhs_evals, integrator->stats().steps);
    EXPECT_EQ(integrator->is_one_step(), name.rfind("arkode", 0) == 0) << name;
  }
}

TEST(SundialsIntegratorTest, HonoursMaxStepInitialStepAndMaxSteps) {
  for (const std::string& name : VariableStepNames()) {
    test::ExponentialDecay ode(1.0);
    std::vector<double> x = {1.0};
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.max_step = 1e-3;
    s.initial_step = 1e-5;
    integrator->Initialize(&ode, 0.0, x.data(), s, {});
    ASSERT_EQ(integrator->Advance(1.0, 1.0).status, AdvanceStatus::kReachedTime) << name;
    EXPECT_GE(integrator->stats().steps, 1000) << name;
    EXPECT_LE(integrator->stats().steps, 1100) << name;
    s.max_step = 0.0;
    s.max_steps_per_advance = 10;
    x = {1.0};
    integrator->Initialize(&ode, 0.0, x.data(), s, {});
    EXPECT_EQ(integrator->Advance(1e3, 1e3).status, AdvanceStatus::kFailure) << name;
    EXPECT_NE(integrator->error_message().find("more than 10 steps"), std::string::npos) << integrator->error_message();
  }
}

}  // namespace
}  // namespace palpate
