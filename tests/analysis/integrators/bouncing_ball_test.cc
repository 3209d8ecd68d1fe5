// A bouncing ball at integrator level: a falling witness on the height, a velocity reset and Restart at each root.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "systems/analysis/integrator.h"
#include "tests/analysis/integrators/test_odes.h"

namespace palpate {
namespace {

TEST(BouncingBallTest, BounceTimesMatchTheAnalyticOnes) {
  const double h0 = 1.0, e = 0.8, g = test::FallingBall::kG;
  // Analytic impacts: the first after sqrt(2 h0 / g); each flight after takes 2 e^k v1 / g.
  const int kBounces = 6;
  double t_exact[kBounces];
  double speed = std::sqrt(2.0 * g * h0);
  t_exact[0] = speed / g;
  for (int k = 1; k < kBounces; ++k) {
    speed *= e;
    t_exact[k] = t_exact[k - 1] + 2.0 * speed / g;
  }
  for (const std::string& name : IntegratorNames()) {
    if (name == "euler") continue;  // first order: not exact on a parabola, its bounce times are off by O(h)
    test::FallingBall ode;
    std::vector<double> x = {h0, 0.0};
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    s.fixed_step = 1e-3;
    integrator->Initialize(&ode, 0.0, x.data(), s, {CrossingDirection::kFalling});
    double worst = 0.0;
    int k = 0;
    double t = 0.0;
    // Events every 2 ms (tout = tstop), as the Simulator drives it.
    while (k < kBounces && t < 10.0) {
      const AdvanceResult r = integrator->Advance(t + 0.002, t + 0.002);
      ASSERT_NE(r.status, AdvanceStatus::kFailure) << name << ": " << integrator->error_message();
      t = r.t;
      if (r.status == AdvanceStatus::kRootFound) {
        ASSERT_EQ(integrator->roots_found().size(), 1u);
        EXPECT_EQ(integrator->roots_found()[0], -1) << name;
        worst = std::max(worst, std::abs(t - t_exact[k]));
        EXPECT_NEAR(t, t_exact[k], 1e-8) << name << " bounce " << k;
        EXPECT_NEAR(x[0], 0.0, 1e-8) << name;
        x[1] = -e * x[1];
        integrator->Restart(t);
        ++k;
      }
    }
    EXPECT_EQ(k, kBounces) << name;
    std::printf("%-12s %d bounces: worst bounce-time error %.3e s, steps %ld, restarts %ld, root evals %ld\n",
                name.c_str(), k, worst, (long)integrator->stats().steps, (long)integrator->stats().restarts,
                (long)integrator->stats().root_evals);
  }
}

TEST(BouncingBallTest, RootBeyondAnIntermediateToutComesAfterIt) {
  // Read-only outputs every 0.37 ms with tstop far ahead: x(tout) first, the root later, times in order.
  for (const std::string& name : IntegratorNames()) {
    if (name == "euler") continue;
    test::FallingBall ode;
    std::vector<double> x = {1.0, 0.0};
    auto integrator = MakeIntegrator(name);
    IntegratorSettings s;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    s.fixed_step = 1e-3;
    integrator->Initialize(&ode, 0.0, x.data(), s, {CrossingDirection::kFalling});
    const double t_hit = std::sqrt(2.0 / test::FallingBall::kG);
    double t = 0.0;
    bool hit = false;
    for (int j = 1; j < 3000 && !hit; ++j) {
      const AdvanceResult r = integrator->Advance(3.7e-4 * j, 1.0);
      ASSERT_NE(r.status, AdvanceStatus::kFailure) << integrator->error_message();
      ASSERT_GE(r.t, t);
      t = r.t;
      if (r.status == AdvanceStatus::kRootFound) {
        hit = true;
        EXPECT_NEAR(t, t_hit, 1e-8) << name;
      } else {
        EXPECT_NEAR(x[0], 1.0 - 0.5 * test::FallingBall::kG * t * t, 1e-8) << name << " t " << t;
        EXPECT_LT(t, t_hit) << name;
      }
    }
    EXPECT_TRUE(hit) << name;
    EXPECT_EQ(integrator->stats().restarts, 0);
  }
}

}  // namespace
}  // namespace palpate
