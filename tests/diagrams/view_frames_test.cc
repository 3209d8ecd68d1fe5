// The viewer's frames of a simulated press (view.json): at most 60 per simulated second, the link angles that put
// the DH model's BioTac at its true pose, and the skin contact solved again at that pose, which must agree with
// what the plant computed during the press (its normal force and the object's largest indentation, in the trace).
#include "diagrams/view_frames.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "diagrams/press.h"

namespace palpate {
namespace {

TEST(ViewFramesTest, SubsampleKeepsAtMostTheRatePerSecondAndEveryKeptRowIsARow) {
  std::vector<double> t;
  for (int i = 0; i <= 1000; ++i) t.push_back(0.01 * i);  // 100 Hz for 10 s
  const std::vector<int> keep = SubsampleRows(t, 60.0);
  ASSERT_EQ(keep.front(), 0);
  EXPECT_EQ(keep.size(), 501u);  // every second row: 50 per second
  for (std::size_t k = 1; k < keep.size(); ++k) EXPECT_GE(t[keep[k]] - t[keep[k - 1]], 1.0 / 60.0 - 1e-9);
  EXPECT_EQ(SubsampleRows(t, 200.0).size(), t.size());
}

TEST(ViewFramesTest, APressWritesTruePosesAndTheSkinContactAgainAtThem) {
  Scenario s;
  s.material = "polyurethane_30oo";
  s.patches = 200;
  s.target_force_N = 3.0;
  s.hold_s = 0.3;
  s.surface_gap_mm = 2.0;
  const std::string dir = testing::TempDir() + "/view_frames";
  std::filesystem::remove_all(dir);
  const PressResult r = RunPress(s, dir);
  std::ifstream in(dir + "/view.json");
  ASSERT_TRUE(in) << "no view.json";
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], kViewFramesFormat);
  EXPECT_EQ(j["object"]["kind"], "slab");
  EXPECT_GT(j["mesh"]["patches"].get<int>(), 150);
  const nlohmann::json& frames = j["frames"];
  ASSERT_GT(frames.size(), 100u);
  EXPECT_LE(frames.size(), r.rows.size() / 2 + 1);  // 100 Hz rows, at most 60 kept per second: every second one
  double worst_ik = 0, hold_model = 0, hold_true = 0, hold_w_max = 0, hold_indent = 0;
  int hold_n = 0;
  std::size_t row = 0;
  for (const nlohmann::json& f : frames) {
    const double t = f["t"].get<double>();
    while (row + 1 < r.rows.size() && r.rows[row].t < t - 1e-6) ++row;
    ASSERT_NEAR(r.rows[row].t, t, 1e-4) << "a frame that is not a trace row";
    worst_ik = std::max(worst_ik, f["ik_error_m"].get<double>());
    if (t < 1.0) { EXPECT_TRUE(f["patches"].empty()) << "contact during the reach at t = " << t; }
    if (std::abs(r.rows[row].phase - 3.0) < 0.5) {
      hold_model += f["F_model_N"].get<double>();
      hold_true += r.rows[row].F_true_P.z();
      double w_max = 0;
      for (const auto& p : f["patches"]) w_max = std::max(w_max, p[2].get<double>() * 1e-6);
      hold_w_max += w_max;
      hold_indent += r.rows[row].object_indentation_max;
      ++hold_n;
    }
  }
  EXPECT_LT(worst_ik, 1e-6) << "the link angles do not reach the true BioTac pose";
  ASSERT_GT(hold_n, 5);
  // At rest, unsheared, without the object's damping: the recomputed contact carries the true normal force to
  // within 10% in the hold, and its largest patch indentation is the plant's (the trace's truth) to within 10%.
  EXPECT_NEAR(hold_model / hold_n, hold_true / hold_n, 0.10 * hold_true / hold_n);
  EXPECT_NEAR(hold_w_max / hold_n, hold_indent / hold_n, 0.10 * hold_indent / hold_n);
  EXPECT_GT(hold_indent / hold_n, 1e-3);  // a soft sample: the fingertip sinks in by millimetres
}

}  // namespace
}  // namespace palpate
