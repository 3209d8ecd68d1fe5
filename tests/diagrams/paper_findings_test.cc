// MeasurePress and ComparePaperFindings (diagrams/paper_findings.h): each finding's number on synthetic traces whose
// answers are known by construction (a force ramp with a PDC knee, a servo's steps, an E17 trace that dips on
// impact, rises and falls), the verdicts on chosen measurements, a trace without contact, and the table of a real
// press of two materials: a row per finding with a number for each press, the same numbers as summary.json and
// `palpate features` give.
#include "diagrams/paper_findings.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "diagrams/press.h"
#include "systems/sensors/biotac_recording.h"
#include "systems/sensors/recording_features.h"

namespace palpate {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kRate = 100;  // rows per second

// Phases as the trace records them (ExplorationPhase).
constexpr double kReach = 0, kPress = 2, kHold = 3;

// A press at 100 Hz: reach until 1 s; press from 1 s, the estimated force ramping at 4 N/s to 10 N at 3.5 s; hold
// until 5.5 s at 10 N. The encoders travel 2 mm per newton; PDC rises 200 counts per newton above its rest of 2000
// up to a knee at 2.5 N and stays at 2500 (so 90% of its final rise, 450 counts, is reached at 2.25 N). The axial
// force is 7 N until 1.2 s before the end and 4 N after. The servo turns beta by +0.1 deg on each of the first 10
// press rows and gamma by -0.05 deg on the next 20 (2 deg in the press), and steps beta +-0.1 deg 10 times in the
// hold (1 deg). The true facet tilt in the hold is 1.5 deg, one row -1.9 deg.
std::vector<TraceRow> RampPress() {
  std::vector<TraceRow> rows;
  double beta = 0, gamma = 0;
  const int n = static_cast<int>(5.5 * kRate) + 1;
  for (int i = 0; i < n; ++i) {
    TraceRow r;
    r.t = static_cast<double>(i) / kRate;
    r.frame.sequence = static_cast<std::uint32_t>(i + 1);
    const int press_row = i - kRate;  // rows since contact
    r.phase = press_row < 0 ? kReach : r.t < 3.5 - 1e-9 ? kPress : kHold;
    const double f = press_row < 0 ? 0.0 : std::min(10.0, 4.0 * press_row / kRate);
    r.F_est_P = Eigen::Vector3d(0, 0, f);
    r.indentation_encoder = 2e-3 * f;
    r.frame.pdc = static_cast<std::uint16_t>(std::lround(2000 + 200 * std::min(f, 2.5)));
    r.frame.electrodes.fill(3000);
    r.F_ref_B = Eigen::Vector3d(r.t >= 5.5 - 1.2 ? 4.0 : 7.0, 0, 0);
    if (press_row >= 1 && press_row <= 10) beta += 0.1 * kDeg;
    if (press_row >= 11 && press_row <= 30) gamma -= 0.05 * kDeg;
    const int hold_row = i - static_cast<int>(3.5 * kRate);
    if (hold_row >= 1 && hold_row <= 10) beta += (hold_row % 2 ? 0.1 : -0.1) * kDeg;
    r.beta = beta;
    r.gamma = gamma;
    r.tilt_error_deg = hold_row == 50 ? -1.9 : 1.5;
    rows.push_back(r);
  }
  return rows;
}

TEST(PaperFindingsTest, RampGivesItsIndentationsPdcKneeRiseTurningAndHold) {
  const PressMeasurement m = MeasurePress("aluminum", 70000, 10.0, RampPress());
  ASSERT_TRUE(m.contact);
  ASSERT_TRUE(m.hold);
  // Figure 9: 2 mm per newton.
  EXPECT_NEAR(m.indentation_at_force_mm[0], 2.0, 1e-6);
  EXPECT_NEAR(m.indentation_at_force_mm[1], 10.0, 1e-6);
  EXPECT_NEAR(m.indentation_at_force_mm[2], 20.0, 1e-6);
  // Figure 10: the final rise over the hold's last second, and the 90% point on the knee.
  EXPECT_NEAR(m.pdc_final_rise_counts, 500.0, 1e-9);
  EXPECT_NEAR(m.force_at_pdc_90_percent_N, 2.25, 1e-6);
  // Figure 7: 4 N/s for 0.5 s; 9.5 N first reached on the row at 3.38 s.
  EXPECT_NEAR(m.force_gain_first_half_second_N, 2.0, 1e-6);
  EXPECT_NEAR(m.time_to_target_s, 2.38, 1e-6);
  EXPECT_NEAR(m.servo_turn_press_deg, 2.0, 1e-9);
  EXPECT_NEAR(m.servo_turn_hold_deg, 1.0, 1e-9);
  EXPECT_NEAR(m.hold_tilt_error_max_deg, 1.9, 1e-12);
  EXPECT_GT(m.hold_tilt_error_mean_deg, 1.5);
  EXPECT_LT(m.hold_tilt_error_mean_deg, 1.51);
  EXPECT_NEAR(m.axial_tangential_hold_N, 4.0, 1e-12);  // the last second only
  // E17 never moved: not measurable, and said why.
  EXPECT_TRUE(std::isnan(m.e17_rise_before_fall_counts));
  EXPECT_FALSE(m.e17_fell);
  bool said = false;
  for (const std::string& why : m.missing) said = said || why.find("E17 never fell") != std::string::npos;
  EXPECT_TRUE(said);
}

// The line over the force band, not the first crossing, when the force ripples: the estimate swings +-0.3 N at 5 Hz
// around a ramp while the encoders follow the ramp (1 mm per newton), so the first crossing of 5 N comes early.
TEST(PaperFindingsTest, IndentationIsReadOffALineThroughTheRipple) {
  std::vector<TraceRow> rows = RampPress();
  for (TraceRow& r : rows) {
    if (r.phase == kReach) continue;
    const double f = r.F_est_P.z();
    r.indentation_encoder = 1e-3 * f;
    if (f < 10.0) r.F_est_P.z() = f + 0.3 * std::sin(2 * M_PI * 5 * r.t);
  }
  const PressMeasurement m = MeasurePress("aluminum", 70000, 10.0, rows);
  EXPECT_NEAR(m.indentation_at_force_mm[1], 5.0, 0.05);
}

// E17 dips 10 counts for 3 rows on impact (not its fall), rises to 8 counts above rest and stays there for 20
// rows, then falls to 60 below rest; E7-E10 fall to 200 below rest while PDC rises to its maximum on the last row,
// so the drop ratio at the PDC maximum is 60 / 200.
TEST(PaperFindingsTest, E17RiseBeforeItsFallAndTheDropRatio) {
  std::vector<TraceRow> rows = RampPress();
  const int contact = kRate;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    TraceRow& r = rows[i];
    const int k = i - contact;
    double e17 = 0, e7_10 = 0;
    if (k >= 0 && k < 3)
      e17 = -10;
    else if (k >= 3 && k < 43)
      e17 = std::round(8.0 * (k - 3) / 40.0);
    else if (k >= 43 && k < 63)
      e17 = 8;
    else if (k >= 63)
      e17 = std::max(-60.0, 8 - 68.0 * (k - 63) / 100.0);
    if (k >= 0) e7_10 = std::max(-200.0, -2.0 * k);
    r.frame.electrodes[16] = static_cast<std::uint16_t>(3000 + std::lround(e17));
    for (int e = 7; e <= 10; ++e) r.frame.electrodes[e - 1] = static_cast<std::uint16_t>(3000 + std::lround(e7_10));
    r.frame.pdc = static_cast<std::uint16_t>(2000 + std::max(0, k));  // rises to the last row
  }
  const PressMeasurement m = MeasurePress("polyurethane_30oo", 0.1, 10.0, rows);
  EXPECT_TRUE(m.e17_fell);
  EXPECT_NEAR(m.e17_rise_before_fall_counts, 8.0, 1e-9);
  EXPECT_NEAR(m.e17_ratio, 0.3, 1e-9);
}

TEST(PaperFindingsTest, NoContactIsSaidInTheRowsNotPrintedAsNaN) {
  std::vector<TraceRow> rows = RampPress();
  for (TraceRow& r : rows) r.phase = kReach;
  const PressMeasurement a = MeasurePress("aluminum", 70000, 10.0, rows);
  EXPECT_FALSE(a.contact);
  ASSERT_EQ(a.missing.size(), 1u);
  EXPECT_EQ(a.missing[0], "no contact (no press phase)");
  const PressMeasurement b = MeasurePress("polyurethane_30oo", 0.1, 10.0, RampPress());
  const std::vector<PaperFinding> findings = ComparePaperFindings({a, b});
  for (const PaperFinding& f : findings) {
    EXPECT_EQ(f.this_run.find("nan"), std::string::npos) << f.finding << ": " << f.this_run;
    if (f.verdict == FindingVerdict::kNotMeasurable) {
      EXPECT_NE(f.this_run.find("Al n/a (no contact (no press phase))"), std::string::npos) << f.this_run;
    }
  }
  EXPECT_EQ(findings[0].verdict, FindingVerdict::kNotMeasurable);  // indentation at 1 N needs every press
  const std::string md = PaperFindingsMarkdown(findings);
  EXPECT_EQ(md.find("nan"), std::string::npos) << md;
  EXPECT_EQ(MeasurePress("aluminum", 70000, 10.0, {}).missing.at(0), "empty trace");
}

// Five measurements chosen so that each criterion sits just inside its bound, then moved just outside it.
std::vector<PressMeasurement> FiveThatMeetTheIssue() {
  const char* names[] = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"};
  const double moduli[] = {70000, 2.0, 1.0, 0.2, 0.1};
  std::vector<PressMeasurement> out;
  for (int i = 0; i < 5; ++i) {
    PressMeasurement m;
    m.material = names[i];
    m.modulus_MPa = moduli[i];
    m.contact = m.hold = true;
    m.indentation_at_force_mm = {5.5 + 0.35 * i, 9.0 + 0.6 * i, 14.0 + 0.5 * i};  // spreads 1.4, 2.4, 2.0 mm
    m.force_at_pdc_90_percent_N = 3.0 + 0.2 * i;
    m.pdc_final_rise_counts = i < 3 ? 700 + 50 * i : 1000 + 50 * i;  // 00: 1150, 1200 = 1.64x, 1.71x of 700
    m.force_gain_first_half_second_N = 1.0 + 0.1 * (i - 2);          // mean 1.0, at most 20% off
    m.time_to_target_s = 2.5 + 0.2 * i;
    m.servo_turn_press_deg = i < 3 ? 10 + i : 20 + i;
    m.servo_turn_hold_deg = 2.9;
    m.hold_tilt_error_mean_deg = 1.0;
    m.hold_tilt_error_max_deg = 1.99;
    m.axial_tangential_hold_N = 4.0;
    m.e17_rise_before_fall_counts = 3.0;
    m.e17_fell = true;
    m.e17_ratio = 0.3 + 0.1 * i;
    out.push_back(m);
  }
  return out;
}

TEST(PaperFindingsTest, EveryCriterionHoldsJustInsideAndFailsJustOutside) {
  std::vector<PressMeasurement> five = FiveThatMeetTheIssue();
  const std::vector<PaperFinding> ok = ComparePaperFindings(five);
  ASSERT_EQ(ok.size(), 14u);
  for (const PaperFinding& f : ok) {
    EXPECT_EQ(f.verdict, f.figure == "Fig 6" ? FindingVerdict::kReportOnly : FindingVerdict::kYes)
        << f.figure << " " << f.finding << ": " << f.this_run;
    EXPECT_FALSE(f.paper.empty());
    EXPECT_EQ(f.criterion.empty(), f.verdict == FindingVerdict::kReportOnly);
  }
  EXPECT_NE(ok[0].this_run.find("Al 5.50, 50A 5.85, 30A 6.20, 50 00 6.55, 30 00 6.90 mm; spread 1.40 mm"),
            std::string::npos)
      << ok[0].this_run;
  // Each change below breaks exactly the finding at its index.
  struct Break {
    int finding;
    void (*apply)(std::vector<PressMeasurement>*);
  };
  const Break breaks[] = {
      {0, [](std::vector<PressMeasurement>* v) { (*v)[4].indentation_at_force_mm[0] = 7.01; }},
      {1, [](std::vector<PressMeasurement>* v) { (*v)[2].indentation_at_force_mm[1] = 9.5; }},
      {2, [](std::vector<PressMeasurement>* v) { (*v)[4].indentation_at_force_mm[2] = 16.6; }},
      {3, [](std::vector<PressMeasurement>* v) { (*v)[2].force_at_pdc_90_percent_N = 4.0; }},
      {4, [](std::vector<PressMeasurement>* v) { (*v)[3].pdc_final_rise_counts = 979; }},
      {5, [](std::vector<PressMeasurement>* v) { (*v)[0].force_gain_first_half_second_N = 0.7; }},
      {6, [](std::vector<PressMeasurement>* v) { (*v)[4].time_to_target_s = 3.0; }},
      {7, [](std::vector<PressMeasurement>* v) { (*v)[2].servo_turn_press_deg = 23.5; }},
      {8, [](std::vector<PressMeasurement>* v) { (*v)[0].servo_turn_hold_deg = 3.0; }},
      {9, [](std::vector<PressMeasurement>* v) { (*v)[0].hold_tilt_error_max_deg = 2.0; }},
      {11, [](std::vector<PressMeasurement>* v) { (*v)[1].e17_rise_before_fall_counts = 3.1; }},
      {12, [](std::vector<PressMeasurement>* v) { (*v)[0].e17_ratio = 0.19; }},
      {13, [](std::vector<PressMeasurement>* v) { (*v)[3].e17_ratio = 0.45; }},
  };
  for (const Break& b : breaks) {
    std::vector<PressMeasurement> v = FiveThatMeetTheIssue();
    b.apply(&v);
    const std::vector<PaperFinding> f = ComparePaperFindings(v);
    for (int k = 0; k < static_cast<int>(f.size()); ++k)
      EXPECT_EQ(f[k].verdict, k == b.finding ? FindingVerdict::kNo : ok[k].verdict)
          << "breaking finding " << b.finding << ", finding " << k << " (" << f[k].finding << "): " << f[k].this_run;
  }
  // The order materials are listed in does not matter: the findings go from the stiffest to the softest.
  std::swap(five[0], five[4]);
  const std::vector<PaperFinding> swapped = ComparePaperFindings(five);
  for (std::size_t k = 0; k < ok.size(); ++k) EXPECT_EQ(swapped[k].this_run, ok[k].this_run);
}

TEST(PaperFindingsTest, AFindingOnAMaterialNotPressedIsNotMeasurableAndSaysSo) {
  std::vector<PressMeasurement> five = FiveThatMeetTheIssue();
  const std::vector<PressMeasurement> soft(five.begin() + 3, five.end());  // 50 00 and 30 00 only
  const std::vector<PaperFinding> f = ComparePaperFindings(soft);
  EXPECT_EQ(f[3].verdict, FindingVerdict::kNotMeasurable);  // PDC on the hard three
  EXPECT_NE(f[3].this_run.find("not pressed: Al, 50A, 30A"), std::string::npos) << f[3].this_run;
  EXPECT_EQ(f[8].verdict, FindingVerdict::kNotMeasurable);  // the servo on aluminium
  EXPECT_NE(f[8].this_run.find("aluminium not pressed"), std::string::npos) << f[8].this_run;
  EXPECT_EQ(f[1].verdict, FindingVerdict::kYes);  // an ordering of the two pressed
  EXPECT_EQ(ComparePaperFindings({}).size(), 14u);
  for (const PaperFinding& row : ComparePaperFindings({}))
    EXPECT_TRUE(row.verdict == FindingVerdict::kNotMeasurable) << row.finding;
}

TEST(PaperFindingsTest, MarkdownHasTheHeadingAndOneRowPerFinding) {
  std::vector<PaperFinding> findings = ComparePaperFindings(FiveThatMeetTheIssue());
  findings[0].this_run += " | a bar";  // a cell's text cannot end the cell
  const std::string md = PaperFindingsMarkdown(findings);
  EXPECT_NE(md.find("## Paper vs this run\n"), std::string::npos);
  EXPECT_NE(md.find("| figure | finding | paper | this run | criterion | holds |"), std::string::npos);
  int rows = 0;
  for (std::size_t at = md.find("\n| "); at != std::string::npos; at = md.find("\n| ", at + 1)) ++rows;
  EXPECT_EQ(rows, 1 + static_cast<int>(findings.size()));  // the header, then one per finding
  EXPECT_NE(md.find("| Fig 6 | axial tangential force at hold |"), std::string::npos);
  EXPECT_NE(md.find("| (none: reported) | reported |"), std::string::npos);
  EXPECT_EQ(md.find("| a bar"), std::string::npos);
}

// The real press of aluminium and 30 00: every finding gets a number for both, and those shared with summary.json
// and `palpate features` are the same numbers.
TEST(PaperFindingsTest, RealPressesOfTwoMaterialsGiveAFiniteRowPerFinding) {
  std::vector<PressMeasurement> measured;
  for (const char* material : {"aluminum", "polyurethane_30oo"}) {
    Scenario s;
    s.material = material;
    const std::string dir = testing::TempDir() + "/paper_findings_" + material;
    std::filesystem::remove_all(dir);
    const PressResult r = RunPress(s, dir);
    const PressMeasurement m = MeasurePress(material, r.summary.modulus_MPa, s.target_force_N, r.rows);
    ASSERT_TRUE(m.contact && m.hold) << material;
    for (double v : m.indentation_at_force_mm) EXPECT_TRUE(std::isfinite(v)) << material;
    for (double v : {m.pdc_final_rise_counts, m.force_at_pdc_90_percent_N, m.force_gain_first_half_second_N,
                     m.time_to_target_s, m.servo_turn_press_deg, m.servo_turn_hold_deg, m.hold_tilt_error_max_deg,
                     m.axial_tangential_hold_N, m.e17_rise_before_fall_counts, m.e17_ratio})
      EXPECT_TRUE(std::isfinite(v)) << material;
    EXPECT_TRUE(m.missing.empty()) << material << ": " << m.missing.front();
    // Monotone by construction: the force at which PDC's rise is 90% done lies below the target.
    EXPECT_GT(m.force_at_pdc_90_percent_N, 0.0);
    EXPECT_LT(m.force_at_pdc_90_percent_N, s.target_force_N + 0.5);
    EXPECT_LT(m.indentation_at_force_mm[0], m.indentation_at_force_mm[1]);
    EXPECT_LT(m.indentation_at_force_mm[1], m.indentation_at_force_mm[2]);
    // The definitions summary.json shares (it reads the rows unrounded, trace.csv's t has 4 decimals: its hold
    // window may hold a row more or less).
    EXPECT_NEAR(m.time_to_target_s, r.summary.time_to_target_s, 1e-3) << material;
    EXPECT_NEAR(m.servo_turn_press_deg, r.summary.align.servo_turn_press_deg, 1e-9) << material;
    EXPECT_NEAR(m.servo_turn_hold_deg, r.summary.align.servo_turn_hold_deg, 1e-9) << material;
    EXPECT_NEAR(m.axial_tangential_hold_N, r.summary.hold.axial_tangential_true_N, 0.02) << material;
    EXPECT_NEAR(m.pdc_final_rise_counts, r.summary.pdc_rise_counts, 1.0) << material;
    // The ratio `palpate features --recording DIR/trace.csv` prints.
    const RecordingFeatures f = RecordingFeatures::Extract(BioTacRecording::Read(dir + "/trace.csv"));
    EXPECT_DOUBLE_EQ(m.e17_ratio, f.e17_ratio) << material;
    measured.push_back(m);
  }
  const std::vector<PaperFinding> findings = ComparePaperFindings(measured);
  ASSERT_EQ(findings.size(), 14u);
  for (const PaperFinding& f : findings) {
    EXPECT_NE(f.verdict, FindingVerdict::kNotMeasurable) << f.finding << ": " << f.this_run;
    EXPECT_EQ(f.this_run.find("n/a"), std::string::npos) << f.finding << ": " << f.this_run;
    EXPECT_NE(f.this_run.find("Al "), std::string::npos) << f.this_run;
    EXPECT_NE(f.this_run.find("30 00 "), std::string::npos) << f.this_run;
  }
}

}  // namespace
}  // namespace palpate
