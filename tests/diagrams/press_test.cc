// One short simulated press end to end (2 N target, 200 patches, a 0.3 s hold): the reach, the approach that finds
// the surface by touch, the press, the run's end at the hold's end, the trace (a valid BioTac recording) and the
// summary.
#include "diagrams/press.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "systems/sensors/biotac_recording.h"

namespace palpate {
namespace {

// The automatic duration ends the run where the hold ends (AdvancePress), whenever the hold began: the hold's rows
// span hold_s, and at most the first row of the unload follows them.
void ExpectRunEndsWithTheHold(const Scenario& s, const std::vector<TraceRow>& rows) {
  int first_hold = -1, last_hold = -1;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    if (std::abs(rows[i].phase - 3.0) < 0.5) {
      if (first_hold < 0) first_hold = i;
      last_hold = i;
    }
  ASSERT_GE(first_hold, 0) << "no hold";
  EXPECT_NEAR(rows[last_hold].t - rows[first_hold].t, s.hold_s, 1.5 / s.trace_rate_hz);
  EXPECT_LE(static_cast<int>(rows.size()) - 1 - last_hold, 1) << "the run went on after the hold";
}

// A short press: 2 N on neoprene with a 200-patch sensor, the surface 2 mm below the nominal pose.
Scenario ShortPress(double hold_s) {
  Scenario s;
  s.material = "neoprene_50a";
  s.patches = 200;
  s.target_force_N = 2.0;
  s.hold_s = hold_s;
  s.surface_gap_mm = 2.0;
  return s;
}

TEST(PressTest, ShortPressFindsTheSurfaceAndWritesTraceAndSummary) {
  const Scenario s = ShortPress(0.3);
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
  ExpectRunEndsWithTheHold(s, r.rows);
  // trace.csv is a recording palpate calibrate / features accept, with the true force columns.
  const BioTacRecording rec = BioTacRecording::Read(dir + "/trace.csv");
  EXPECT_TRUE(rec.has_force_ref);
  EXPECT_EQ(rec.size(), static_cast<int>(r.rows.size()));
  std::ifstream json(dir + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  for (const char* field :
       {"\"material\"", "\"reached_target\"", "\"hold\"", "\"indentation_encoder_mm\"", "\"pdc_rise_counts\"",
        "\"e17_drop_counts\"", "\"realtime_factor\"", "\"scenario\"", "\"reach_duration_s\""})
    EXPECT_NE(text.find(field), std::string::npos) << field;
}

// A hold far shorter than the run's 0.25 s chunks still ends the run (the chunks shrink in contact).
TEST(PressTest, AHoldShorterThanAChunkStillEndsTheRun) {
  const Scenario s = ShortPress(0.05);
  const PressResult r = RunPress(s, "");
  ExpectRunEndsWithTheHold(s, r.rows);
}

// Summarize's indentation at 5 N is the line of encoder indentation against estimated force over 4-6 N of the
// press, read at 5 N: synthetic rows where the facet travels 1.2 mm per newton (6 mm at 5 N) while the estimate
// ripples by 0.4 N at 2 Hz, so the first crossing of 5 N comes early (at 5.6 mm of travel).
TEST(PressTest, IndentationAtFiveNewtonsIsReadOffALineNotTheFirstCrossing) {
  Scenario s;
  std::vector<TraceRow> rows;
  for (int i = 0; i <= 800; ++i) {
    TraceRow r;
    r.t = 0.01 * i;
    r.phase = r.t < 6.0 ? 2.0 : 3.0;             // press, then hold
    const double F = std::min(10.0, 1.5 * r.t);  // the force the facet truly transmits
    r.F_est_P.z() = F + 0.4 * std::sin(2.0 * M_PI * 2.0 * r.t);
    r.z_P_encoders = Eigen::Vector3d::UnitZ();
    r.p_WP_encoders = Eigen::Vector3d(0, 0, 1.2e-3 * F);
    rows.push_back(r);
  }
  const PressSummary p = Summarize(s, rows);
  double first = 0;
  for (const TraceRow& r : rows)
    if (r.F_est_P.z() >= 5.0) {
      first = r.p_WP_encoders.z() * 1e3;
      break;
    }
  std::printf("indentation at 5 N: first crossing %.2f mm, line %.2f mm (true 6.00)\n", first,
              p.indentation_encoder_at_5N_mm);
  EXPECT_LT(first, 5.7);                                   // the first crossing reads 0.3 mm or more short
  EXPECT_NEAR(p.indentation_encoder_at_5N_mm, 6.0, 0.15);  // the line, within the ripple's residual bias
}

// Summarize's alignment fields: synthetic rows where F_des ramps at the scenario's 4 N/s but pauses for 0.5 s at
// 2 N, the servo turns beta by 3 deg during the press and gamma back and forth by 0.1 deg per row in the hold.
TEST(PressTest, AlignmentPausesAndServoTurningAreSummarized) {
  Scenario s;
  std::vector<TraceRow> rows;
  double f_des = 0.5;
  for (int i = 0; i <= 600; ++i) {
    TraceRow r;
    r.t = 0.01 * i;
    const bool paused = r.t > 0.375 && r.t <= 0.875;  // F_des reaches 2 N at 0.375 s
    if (i > 0 && !paused) f_des = std::min(s.target_force_N, f_des + s.force_rate_N_per_s * 0.01);
    r.phase = f_des < s.target_force_N ? 2.0 : 3.0;
    r.F_des_P.z() = f_des;
    r.F_est_P.z() = f_des;
    r.beta = std::min(r.t, 1.0) * 3.0 * M_PI / 180.0;
    r.gamma = r.phase > 2.5 && i % 2 ? 0.1 * M_PI / 180.0 : 0.0;
    r.z_P_encoders = Eigen::Vector3d::UnitZ();
    rows.push_back(r);
  }
  const PressSummary p = Summarize(s, rows);
  EXPECT_NEAR(p.align.paused_s, 0.5, 0.015);
  EXPECT_NEAR(p.align.servo_turn_press_deg, 3.0, 1e-6);
  // Hold rows from 2.88 s: about 312 rows, each gamma change 0.1 deg.
  EXPECT_NEAR(p.align.servo_turn_hold_deg, 0.1 * (600 - 288), 0.25);
  // Without F_des (a deployed press's trace) the pause is unknown, not zero.
  for (TraceRow& r : rows) r.F_des_P.setZero();
  EXPECT_EQ(Summarize(s, rows).align.paused_s, -1.0);
}

}  // namespace
}  // namespace palpate
