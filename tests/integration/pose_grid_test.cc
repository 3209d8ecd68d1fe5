// Issue 7, "Pressing from unknown poses": the exploration diagram (diagrams/exploration_diagram.h, the default
// scenario) presses each of the paper's five materials from a fixed grid of nine surface poses the controller is
// not told, and at hold must keep the estimated normal force at 10 +- 0.5 N, the true normal force within 25% of the
// target, the lateral force below 0.5 N and the facet's true tilt error below 2 degrees.
//
// The grid ("kPoseGrid"): tilt (A about x_W, then B about y_W) of 0; 10 and 20 degrees in each of the four
// directions +-x, +-y; every pose with the surface moved by (7, -7) mm (9.9 mm) in the horizontal plane.
// 45 presses, run two at a time (about 1.5 minutes on 2 cores). Each material's estimator error (true / estimated
// normal force) is printed; measured 2026-12-18 (the same grid by `palpate sweep`, examples/README.md): 1.02-1.09
// aluminium, 1.14-1.16 neoprene, 1.12-1.15 30A, 1.06-1.07 50 00, 1.17-1.18 30 00 with the PDC fusion (fitted on
// its default 0.1 MPa pad; with a 0.2 MPa pad 30 00 read 1.26-1.27).
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "diagrams/press.h"

namespace palpate {
namespace {

struct Pose {
  double a, b;
};
constexpr Pose kPoseGrid[] = {{0, 0}, {10, 0}, {-10, 0}, {0, 10}, {0, -10}, {20, 0}, {-20, 0}, {0, 20}, {0, -20}};
constexpr double kOffsetMm[2] = {7.0, -7.0};
const char* const kMaterials[] = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo",
                                  "polyurethane_30oo"};

struct GridRun {
  std::string material;
  Pose pose;
  PressSummary summary;
  std::string error;
};

TEST(PoseGridTest, EveryMaterialHoldsTenNewtonsAlignedFromNinePoses) {
  std::vector<GridRun> runs;
  for (const char* m : kMaterials)
    for (const Pose& p : kPoseGrid) runs.push_back({m, p, {}, {}});
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      Scenario s;
      s.material = runs[i].material;
      s.tilt_deg[0] = runs[i].pose.a;
      s.tilt_deg[1] = runs[i].pose.b;
      s.offset_mm[0] = kOffsetMm[0];
      s.offset_mm[1] = kOffsetMm[1];
      try {
        runs[i].summary = RunPress(s, "").summary;
      } catch (const std::exception& e) { runs[i].error = e.what(); }
    }
  };
  std::thread other(worker);
  worker();
  other.join();

  for (const char* m : kMaterials) {
    double ratio_min = 1e9, ratio_max = 0;
    for (const GridRun& r : runs) {
      if (r.material != m) continue;
      const auto& h = r.summary.hold;
      std::printf(
          "%-18s tilt %+4.0f %+4.0f  %-12s est %6.2f N  true %6.2f N  lateral %+5.2f N  tilt err %5.2f deg  servo "
          "turn press %5.2f hold %5.2f deg\n",
          m, r.pose.a, r.pose.b, r.summary.stop_reason.c_str(), h.normal_force_est_N, h.normal_force_true_N,
          h.lateral_force_true_N, h.facet_tilt_error_deg, r.summary.align.servo_turn_press_deg,
          r.summary.align.servo_turn_hold_deg);
      ASSERT_TRUE(r.error.empty()) << m << " " << r.pose.a << "," << r.pose.b << ": " << r.error;
      EXPECT_EQ(r.summary.stop_reason, "none") << m << " " << r.pose.a << "," << r.pose.b;
      EXPECT_TRUE(r.summary.reached_target) << m << " " << r.pose.a << "," << r.pose.b;
      EXPECT_NEAR(h.normal_force_est_N, 10.0, 0.5) << m << " " << r.pose.a << "," << r.pose.b;
      EXPECT_LT(std::abs(h.lateral_force_true_N), 0.5) << m << " " << r.pose.a << "," << r.pose.b;
      EXPECT_LT(h.facet_tilt_error_deg, 2.0) << m << " " << r.pose.a << "," << r.pose.b;
      EXPECT_NEAR(h.normal_force_true_N, 10.0, 2.5) << m << " " << r.pose.a << "," << r.pose.b;
      const double ratio = h.normal_force_true_N / h.normal_force_est_N;
      ratio_min = std::min(ratio_min, ratio);
      ratio_max = std::max(ratio_max, ratio);
    }
    std::printf("%-18s estimator error: true / estimated normal force %.2f-%.2f\n", m, ratio_min, ratio_max);
  }
}

}  // namespace
}  // namespace palpate
