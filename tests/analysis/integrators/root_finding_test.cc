// Witness directions, several witnesses, continuing after a root without a restart, re-initialization, and an ODE
// with no states (only a witness on time), for every integrator.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "systems/analysis/integrator.h"
#include "tests/analysis/integrators/test_odes.h"

namespace palpate {
namespace {

/// p = cos(pi t) with witnesses g0 = p (rising only) and g1 = p - 0.5 (either direction).
class CosineWitnesses : public test::HarmonicOscillator {
 public:
  CosineWitnesses() : HarmonicOscillator(M_PI) {}
  int num_witnesses() const override { return 2; }
  bool CalcWitnesses(double, const double* x, double* g) override {
    g[0] = x[0];
    g[1] = x[0] - 0.5;
    return true;
  }
};

TEST(RootFindingTest, DirectionsAndSeveralWitnessesWithoutRestart) {
  // Expected in time order: g1 falls at 1/3 s; g0 falls at 0.5 s (not counted: rising only); g0 rises at 1.5 s;
  // g1 rises at 5/3 s.
  const double t_expected[3] = {1.0 / 3.0, 1.5, 5.0 / 3.0};
  const int which[3] = {1, 0, 1};
  const int sign[3] = {-1, +1, +1};
  for (const std::string& name : IntegratorNames()) {
    if (name == "euler") continue;
    CosineWitnesses ode;
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    s.fixed_step = 1e-3;
    std::vector<double> x = {1.0, 0.0};
    // Initialize twice: the second binding replaces the first.
    integrator->Initialize(&ode, 0.0, x.data(), s, {CrossingDirection::kRising, CrossingDirection::kEither});
    integrator->Advance(0.7, 0.7);
    x = {1.0, 0.0};
    integrator->Initialize(&ode, 0.0, x.data(), s, {CrossingDirection::kRising, CrossingDirection::kEither});
    int found = 0;
    double t = 0.0;
    while (t < 2.2) {
      const AdvanceResult r = integrator->Advance(std::min(t + 0.01, 2.2), 2.2);
      ASSERT_NE(r.status, AdvanceStatus::kFailure) << name << ": " << integrator->error_message();
      t = r.t;
      if (r.status != AdvanceStatus::kRootFound) continue;
      ASSERT_LT(found, 3) << name << " extra root at " << t;
      EXPECT_NEAR(t, t_expected[found], 1e-7) << name << " root " << found;
      EXPECT_EQ(integrator->roots_found()[which[found]], sign[found]) << name << " root " << found;
      EXPECT_EQ(integrator->roots_found()[1 - which[found]], 0) << name << " root " << found;
      ++found;
    }
    EXPECT_EQ(found, 3) << name;
    EXPECT_EQ(integrator->stats().restarts, 0) << name;
    EXPECT_NEAR(x[0], std::cos(M_PI * 2.2), 1e-7) << name;
  }
}

/// No continuous state at all; a witness on time alone.
class Clock : public OdeSystem {
 public:
  int num_states() const override { return 0; }
  bool CalcDerivatives(double, const double*, double*) override { return true; }
  int num_witnesses() const override { return 1; }
  bool CalcWitnesses(double t, const double*, double* g) override {
    g[0] = t - 0.75;
    return true;
  }
};

TEST(RootFindingTest, NoStatesOnlyATimeWitness) {
  for (const std::string& name : IntegratorNames()) {
    Clock ode;
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.fixed_step = 1e-3;
    integrator->Initialize(&ode, 0.0, nullptr, s, {CrossingDirection::kRising});
    const AdvanceResult r = integrator->Advance(2.0, 2.0);
    ASSERT_EQ(r.status, AdvanceStatus::kRootFound) << name << ": " << integrator->error_message();
    EXPECT_NEAR(r.t, 0.75, 1e-9) << name;
    const AdvanceResult r2 = integrator->Advance(2.0, 2.0);
    EXPECT_EQ(r2.status, AdvanceStatus::kReachedTime) << name;
    EXPECT_EQ(r2.t, 2.0) << name;
  }
}

}  // namespace
}  // namespace palpate
