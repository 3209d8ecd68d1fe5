// One short simulated press end to end (2 N target, 200 patches, no hold): the reach, the approach that finds the
// surface by touch, the press, the trace (a valid BioTac recording) and the summary.
#include "diagrams/press.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "systems/sensors/biotac_recording.h"

namespace palpate {
namespace {

TEST(PressTest, ShortPressFindsTheSurfaceAndWritesTraceAndSummary) {
  Scenario s;
  s.material = "neoprene_50a";
  s.patches = 200;
  s.target_force_N = 2.0;
  s.hold_s = 0.3;
  s.surface_gap_mm = 2.0;
  const std::string dir = testing::TempDir() + "/press";
  std::filesystem::remove_all(dir);
  const PressResult r = RunPress(s, dir);
  ASSERT_FALSE(r.rows.empty());
  // The surface was found: the supervisor pressed (phase >= 2) and the true normal force rose.
  EXPECT_GT(r.summary.contact_time_s, 1.5);  // after the 1.5 s reach
  double max_true = 0;
  for (const auto& row : r.rows) max_true = std::max(max_true, row.F_true_P.z());
  EXPECT_GT(max_true, 1.0);
  EXPECT_GT(r.summary.pdc_rise_counts, 20.0);
  // trace.csv is a recording palpate calibrate / features accept, with the true force columns.
  const BioTacRecording rec = BioTacRecording::Read(dir + "/trace.csv");
  EXPECT_TRUE(rec.has_force_ref);
  EXPECT_EQ(rec.size(), static_cast<int>(r.rows.size()));
  std::ifstream json(dir + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  for (const char* field : {"\"material\"", "\"reached_target\"", "\"hold\"", "\"indentation_encoder_mm\"",
                            "\"pdc_rise_counts\"", "\"e17_drop_counts\"", "\"realtime_factor\""})
    EXPECT_NE(text.find(field), std::string::npos) << field;
}

}  // namespace
}  // namespace palpate
