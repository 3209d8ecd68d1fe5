#include "systems/perception/press_features.h"

#include <cmath>

#include <gtest/gtest.h>

#include "systems/perception/compliance_index.h"
#include "tests/perception/synthetic_press.h"

namespace palpate {
namespace {

using test::SyntheticPress;

TEST(PressFeaturesTest, NamesAndValuesAgree) {
  const auto& names = PressFeatures::Names();
  ASSERT_EQ(static_cast<int>(names.size()), PressFeatures::kNumColumns);
  for (const auto& n : names) EXPECT_EQ(n.rfind("feat_", 0), 0u) << n;
  const PressFeatures f = ComputePressFeatures(SyntheticPress{}.Samples(), 10.0);
  const std::vector<double> v = f.Values();
  ASSERT_EQ(v.size(), names.size());
  EXPECT_EQ(v.front(), f.slope_N_per_mm);
  EXPECT_EQ(v.back(), f.compliance_index);
  const PressFeatures g = PressFeatures::FromValues(v);
  const std::vector<double> w = g.Values();
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(v[i] == w[i] || (std::isnan(v[i]) && std::isnan(w[i])));
  EXPECT_THROW(PressFeatures::FromValues({1.0, 2.0}), std::invalid_argument);
}

// Phases given: every feature against the numbers the synthetic press was built from.
TEST(PressFeaturesTest, KnownSlopeHysteresisAndPdc) {
  SyntheticPress p;
  const PressFeatures f = ComputePressFeatures(p.Samples(), 10.0);
  ASSERT_TRUE(f.contact);
  EXPECT_NEAR(f.t_contact_s, 1.0, 1e-9);
  EXPECT_NEAR(f.slope_N_per_mm, 2.0, 1e-9);
  EXPECT_NEAR(f.indentation_per_N_mm, 0.5, 1e-9);  // 2.5 mm at 5 N
  EXPECT_NEAR(f.force_exponent, 1.0, 1e-9);        // linear
  // Loop work / loading work = d1 / D = 0.3 (the last 0.5 N of the unloading is not integrated: +0.002).
  EXPECT_NEAR(f.hysteresis, 0.3, 0.005);
  EXPECT_NEAR(f.pdc_per_N, 20.0, 1e-9);
  EXPECT_NEAR(f.pdc_rise_rate_counts_per_s, 80.0, 1e-6);  // 20 counts/N x 4 N/s
  EXPECT_NEAR(f.pdc_saturation_counts, 200.0, 1e-9);
  EXPECT_NEAR(f.pdc_relaxation, 0.0, 1e-12);
  EXPECT_NEAR(f.e7_e10_drop_counts, 300.0, 1e-9);
  EXPECT_NEAR(f.e17_drop_counts, 60.0, 1e-9);
  EXPECT_NEAR(f.e17_ratio, 0.2, 1e-12);
  EXPECT_NEAR(f.electrode_change_per_pdc, (4 * 300.0 + 60.0) / 200.0, 1e-9);
  EXPECT_NEAR(f.time_to_target_s, 2.38, 1e-6);  // F >= 9.5 N first at t = 3.38 s (grid of 10 ms)
  EXPECT_NEAR(f.compliance_index, ComplianceIndex(f), 1e-12);

  // Twice the hysteresis residual: twice the loop.
  p.residual_fraction = 0.6;
  EXPECT_NEAR(ComputePressFeatures(p.Samples(), 10.0).hysteresis, 0.6, 0.005);
  // A stiffer object: the slope follows.
  p.k_N_per_mm = 5.0;
  EXPECT_NEAR(ComputePressFeatures(p.Samples(), 10.0).slope_N_per_mm, 5.0, 1e-9);
}

// Without phases the contact comes from the thresholds (PDC 5 counts over rest: F > 0.25 N) and the hold from
// the force reaching the target.
TEST(PressFeaturesTest, WithoutPhasesFromThresholds) {
  SyntheticPress p;
  p.phases = false;
  const PressFeatures f = ComputePressFeatures(p.Samples(), 10.0);
  ASSERT_TRUE(f.contact);
  EXPECT_NEAR(f.t_contact_s, 1.07, 1e-9);  // F = 0.28 N, PDC 855.6 > 855
  EXPECT_NEAR(f.slope_N_per_mm, 2.0, 1e-9);
  EXPECT_NEAR(f.pdc_per_N, 20.0, 1e-9);
  EXPECT_NEAR(f.time_to_target_s, 2.31, 1e-6);
  EXPECT_NEAR(f.indentation_per_N_mm, (2.5 - 0.14) / 5.0, 1e-9);  // indentation counted from the onset
  EXPECT_GT(f.pdc_saturation_counts, 190.0);                      // the hold spans 9..10 N here
  EXPECT_LE(f.pdc_saturation_counts, 200.0);
}

// Encoders and force missing (a recording): force features NaN, PDC and electrodes still there.
TEST(PressFeaturesTest, NoEncodersNoForce) {
  SyntheticPress p;
  p.encoders = false;
  PressFeatures f = ComputePressFeatures(p.Samples(), 10.0);
  EXPECT_TRUE(std::isnan(f.slope_N_per_mm));
  EXPECT_TRUE(std::isnan(f.hysteresis));
  EXPECT_TRUE(std::isnan(f.indentation_per_N_mm));
  EXPECT_NEAR(f.pdc_per_N, 20.0, 1e-9);
  p.force = false;
  p.phases = false;
  f = ComputePressFeatures(p.Samples(), 0.0);
  ASSERT_TRUE(f.contact);
  EXPECT_TRUE(std::isnan(f.pdc_per_N));
  EXPECT_TRUE(std::isnan(f.time_to_target_s));
  EXPECT_NEAR(f.e17_ratio, 0.2, 1e-9);
  EXPECT_GT(f.pdc_rise_rate_counts_per_s, 0.0);
}

TEST(PressFeaturesTest, NoContactIsAllNaN) {
  SyntheticPress p;
  p.target_N = 0.0;  // nothing happens
  p.phases = false;
  const PressFeatures f = ComputePressFeatures(p.Samples(), 10.0);
  EXPECT_FALSE(f.contact);
  for (double v : f.Values()) EXPECT_TRUE(std::isnan(v));
  EXPECT_FALSE(ComputePressFeatures({}, 10.0).contact);
}

// A recording-like grip: a short tap, then a squeeze held while the object relaxes (PDC falls 1.5 counts/s).
std::vector<PressSample> TapThenRelaxingSqueeze(double relax_counts_per_s) {
  std::vector<PressSample> out;
  for (int i = 0; i < 1200; ++i) {
    const double t = 0.01 * i;
    double rise = 0;
    if (t >= 1.0 && t < 1.2) rise = 80;  // the tap
    if (t >= 3.0 && t < 3.5) rise = 150 * (t - 3.0) / 0.5;
    if (t >= 3.5 && t < 10.0) rise = 150 - relax_counts_per_s * (t - 3.5);
    PressSample s;
    s.t = t;
    s.force_normal_est_N = NAN;
    s.indentation_m = NAN;
    s.phase = -1;
    s.pdc = 850 + rise;
    s.E.fill(3300);
    for (int k = 7; k <= 10; ++k) s.E[k - 1] -= 0.2 * rise;
    s.E[16] -= 0.1 * rise;
    out.push_back(s);
  }
  return out;
}

TEST(PressFeaturesTest, RecordingHoldIsTheLongestContactAndRelaxes) {
  const PressFeatures f = ComputePressFeatures(TapThenRelaxingSqueeze(1.5), 0.0);
  ASSERT_TRUE(f.contact);
  EXPECT_NEAR(f.t_contact_s, 3.02, 1e-9);  // the squeeze, not the tap (PDC > 855 from 3.02 s)
  EXPECT_NEAR(f.e17_ratio, 0.5, 1e-9);
  // Hold = 3 s from the PDC peak at 3.5 s; means over its first and last 0.5 s: 149.6 and 145.9 counts.
  EXPECT_NEAR(f.pdc_relaxation, (1.5 * 2.5) / (150 - 1.5 * 0.25), 2e-3);
  EXPECT_NEAR(f.pdc_rise_rate_counts_per_s, 300.0, 1.0);  // 150 counts in 0.5 s
  EXPECT_TRUE(std::isnan(f.compliance_index));            // a recording: no force, no encoders
  // More relaxation, same everything else: a softer object.
  const PressFeatures g = ComputePressFeatures(TapThenRelaxingSqueeze(4.0), 0.0);
  EXPECT_GT(g.pdc_relaxation, f.pdc_relaxation);
  EXPECT_GT(g.recording_compliance_index, f.recording_compliance_index);
}

// The ring-buffer entry point sees the same samples in the same order.
TEST(PressFeaturesTest, RingEqualsVector) {
  const std::vector<PressSample> s = SyntheticPress{}.Samples();
  const int n = static_cast<int>(s.size()), capacity = n + 37, head = 50;
  std::vector<PressSample> ring(capacity);
  for (int i = 0; i < n; ++i) ring[(head + i) % capacity] = s[i];
  const std::vector<double> a = ComputePressFeatures(s, 10.0).Values();
  const std::vector<double> b = ComputePressFeaturesRing(ring.data(), capacity, head, n, 10.0).Values();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])));
}

// The curvature feature: deformation reaching E17 (off the facet) widens the drop pattern.
TEST(PressFeaturesTest, ElectrodeSpreadGrowsWithOffFacetDeformation) {
  SyntheticPress p;
  p.e17_per_N = 0;
  const double flat = ComputePressFeatures(p.Samples(), 10.0).electrode_spread_mm;
  p.e17_per_N = 20;
  const double wide = ComputePressFeatures(p.Samples(), 10.0).electrode_spread_mm;
  EXPECT_GT(flat, 1.0);  // E7-E10 alone span a few mm
  EXPECT_LT(flat, 10.0);
  EXPECT_GT(wide, flat + 0.5);
}

}  // namespace
}  // namespace palpate
