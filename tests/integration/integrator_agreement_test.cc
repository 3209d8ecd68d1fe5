// Integrators agree: the same press (the default scenario on neoprene 50A: reach, approach, press to 10 N, hold)
// under CVODE BDF and ARKODE's explicit Dormand-Prince at rtol 1e-7 gives the same hold. The two runs share every
// input (sensor seed, noise, controller); only the integration differs, and the closed loop with its 12-bit counts
// and servo deadband amplifies small differences, so agreement is the test of both integrators and of the restart
// logic at every control tick. The two presses run in parallel threads. The press's default scheme (Scenario's
// integrator and rtol: Bogacki-Shampine 3(2) at 1e-3, docs/integrator-choice.md) must give the same hold as CVODE
// BDF at 1e-7 too.
#include <cstdio>
#include <thread>
#include <utility>

#include <gtest/gtest.h>

#include "diagrams/press.h"

namespace palpate {
namespace {

// Runs the two scenarios' presses side by side (a in a second thread) and prints their holds and work.
std::pair<PressResult, PressResult> RunBoth(const Scenario& a, const Scenario& b) {
  std::pair<PressResult, PressResult> r;
  std::thread t([&] { r.first = RunPress(a, ""); });
  r.second = RunPress(b, "");
  t.join();
  const PressSummary::Hold& ha = r.first.summary.hold;
  const PressSummary::Hold& hb = r.second.summary.hold;
  std::printf(
      "hold, %s (rtol %g) vs %s (rtol %g): estimated normal %.4f vs %.4f N, true normal %.4f vs %.4f N, lateral "
      "%.4f vs %.4f N; steps %ld vs %ld, rhs %ld vs %ld\n",
      a.integrator.c_str(), a.rtol, b.integrator.c_str(), b.rtol, ha.normal_force_est_N, hb.normal_force_est_N,
      ha.normal_force_true_N, hb.normal_force_true_N, ha.lateral_force_true_N, hb.lateral_force_true_N,
      r.first.summary.sim.steps, r.second.summary.sim.steps, r.first.summary.sim.rhs_evals,
      r.second.summary.sim.rhs_evals);
  return r;
}

TEST(IntegratorAgreementTest, CvodeBdfAndArkodeGiveTheSameHoldForces) {
  Scenario base;
  base.material = "neoprene_50a";
  base.rtol = 1e-7;
  Scenario bdf = base, erk = base;
  bdf.integrator = "cvode-bdf";
  erk.integrator = "arkode-erk";
  const auto [a, b] = RunBoth(bdf, erk);
  const PressSummary::Hold& ha = a.summary.hold;
  const PressSummary::Hold& hb = b.summary.hold;
  ASSERT_TRUE(a.summary.reached_target || a.summary.hold.duration_s > 0.5);
  ASSERT_GT(ha.duration_s, 0.5);
  ASSERT_GT(hb.duration_s, 0.5);
  // The force the controller regulates: within 0.05 N.
  EXPECT_NEAR(ha.normal_force_est_N, hb.normal_force_est_N, 0.05);
  // The true forces follow to about the same (0.002 N on 11.3 N measured; 0.06 N on 14.5 N with a stiffer
  // foundation and PDC fusion).
  EXPECT_NEAR(ha.normal_force_true_N, hb.normal_force_true_N, 0.15);
  EXPECT_NEAR(ha.lateral_force_true_N, hb.lateral_force_true_N, 0.05);
}

TEST(IntegratorAgreementTest, ThePressDefaultSchemeGivesCvodeBdfsHoldForces) {
  Scenario fine, coarse;
  fine.material = coarse.material = "neoprene_50a";
  fine.integrator = "cvode-bdf";
  fine.rtol = 1e-7;
  ASSERT_NE(coarse.integrator, fine.integrator);  // the scenario's default scheme at its default tolerance
  const auto [a, b] = RunBoth(fine, coarse);
  const PressSummary::Hold& ha = a.summary.hold;
  const PressSummary::Hold& hb = b.summary.hold;
  ASSERT_GT(ha.duration_s, 0.5);
  ASSERT_GT(hb.duration_s, 0.5);
  EXPECT_NEAR(ha.normal_force_est_N, hb.normal_force_est_N, 0.05);
  EXPECT_NEAR(ha.normal_force_true_N, hb.normal_force_true_N, 0.05);
  EXPECT_NEAR(ha.lateral_force_true_N, hb.lateral_force_true_N, 0.05);
}

}  // namespace
}  // namespace palpate
