// The seed paper's force-plate calibration (Figure 4), simulated with the real skin contact and sensor model:
// calibrate on one press-and-slide run, evaluate on another with a different motion.
#include "diagrams/force_plate_calibration.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "systems/sensors/calibration.h"

namespace palpate {
namespace {

TEST(ForcePlateCalibrationTest, CalibrationGeneralizesToAnotherMotion) {
  ForcePlateSetup setup;
  // What CalibrateOnSimulatedForcePlate(setup) fits, on a recording kept for the sensor-frame comparison below.
  const BioTacRecording fit_rec = SimulateCalibrationRecording(setup);
  const ForceCalibration cal = ForceCalibrationFit::Fit(fit_rec, {}, ForceCalibration::Frame::kFacet);
  ASSERT_TRUE(cal.valid());
  EXPECT_GT(cal.S.z(), 0.0);
  // Another motion: a staircase press with diagonal slides, and a different noise sequence start.
  ForcePlateProtocol other;
  other.staircase = true;
  other.cycles = 2;
  other.max_force_N = 10.0;
  other.slide_direction_P = Eigen::Vector2d(1.0, 1.0);
  other.name = "staircase-diagonal";
  const BioTacRecording eval = SimulateForcePlate(other, setup);
  const CalibrationErrors e = ForceCalibrationFit::Evaluate(eval, cal);
  std::printf(
      "force plate: S = (%.4g, %.4g, %.4g); evaluation RMS x %.3f N (%.1f%%), y %.3f N (%.1f%%), z %.3f N "
      "(%.1f%%) of the range, %d frames\n",
      cal.S.x(), cal.S.y(), cal.S.z(), e.rms_N.x(), e.percent.x(), e.rms_N.y(), e.percent.y(), e.rms_N.z(),
      e.percent.z(), e.frames);
  // The paper: below 10% of the applied force range in each axis. Measured: x_B 7.6%, y_B 0.2%, z_B 3.2%. With the
  // scales in the sensor frame B (the paper's equation as written) x_B was 12.7%: the axial drag of the skin shows
  // only along z_B in N (E_rest - E) (ForceCalibration explains it), so it is also checked that B stays worse here.
  EXPECT_EQ(cal.frame, ForceCalibration::Frame::kFacet);
  EXPECT_GT(cal.S.minCoeff(), 0.0);
  EXPECT_LT(e.percent.x(), 10.0);
  EXPECT_LT(e.percent.y(), 10.0);
  EXPECT_LT(e.percent.z(), 10.0);
  const ForceCalibration b = ForceCalibrationFit::Fit(fit_rec, {}, ForceCalibration::Frame::kSensor);
  const CalibrationErrors eb = ForceCalibrationFit::Evaluate(eval, b);
  std::printf("force plate, scales in B: evaluation RMS x %.1f%%, y %.1f%%, z %.1f%% of the range\n", eb.percent.x(),
              eb.percent.y(), eb.percent.z());
  EXPECT_GT(eb.percent.x(), e.percent.x() + 2.0);
}

// The PDC fusion (AddPdcFusion), fitted on the rigid plate and its default 0.1 MPa pad, evaluated on presses into
// softer pads it never saw: 0.08 MPa (about Shore 30 00) and 0.05 MPa. At the largest force the electrodes alone
// read the normal force far low, the fused estimate close on the first and less low on the second (the shortfall
// grows faster than the fusion's line); on the rigid plate the fusion changes (almost) nothing.
TEST(ForcePlateCalibrationTest, PdcFusionReadsASofterPadItNeverSaw) {
  ForcePlateSetup setup;
  const ForceCalibration plain = CalibrateOnSimulatedForcePlate(setup, ForceCalibration::Frame::kSensor);
  const ForceCalibration fused = AddPdcFusion(setup, plain);
  ASSERT_TRUE(fused.has_pdc_fusion());
  std::printf("PDC fusion: knee %.0f counts, scale %.4g N per count\n", fused.pdc_knee, fused.pdc_scale);
  EXPECT_GT(fused.pdc_knee, 300.0);  // the rigid plate's plateau (~18 kPa, ~720 counts; docs/skin-model.md)
  EXPECT_GT(fused.pdc_scale, 0.0);
  const auto peak_errors = [&](double pad_MPa, double* plain_ratio, double* fused_ratio) {
    ForcePlateProtocol p;
    p.pad_modulus_MPa = pad_MPa;
    p.slide_fraction = 0.0;
    p.cycles = 1;
    p.max_force_N = 10.0 / 0.6;  // the first cycle peaks at 0.6 x max: 10 N
    const BioTacRecording rec = SimulateForcePlate(p, setup);
    ForceEstimatorConfig a, b;
    a.calibration = plain;
    b.calibration = fused;
    ForceEstimator ea(a), eb(b);
    double best = -1, ra = 0, rb = 0;
    for (const BioTacRecordingRow& row : rec.rows) {
      BioTacFrame f;
      for (int i = 0; i < 19; ++i) f.electrodes[i] = static_cast<std::uint16_t>(std::lround(row.E[i]));
      f.pdc = static_cast<std::uint16_t>(std::lround(row.pdc));
      const double za = ea.Update(f).F_P.z(), zb = eb.Update(f).F_P.z();
      const double truth = ForceEstimator::ToFacetFrame(row.F_ref).z();
      if (ea.tared() && truth > best) {
        best = truth;
        ra = truth / za;
        rb = truth / zb;
      }
    }
    *plain_ratio = ra;
    *fused_ratio = rb;
    return best;
  };
  double plain_soft, fused_soft, plain_softer, fused_softer, plain_rigid, fused_rigid;
  const double soft_peak = peak_errors(0.08, &plain_soft, &fused_soft);
  peak_errors(0.05, &plain_softer, &fused_softer);
  peak_errors(0.0, &plain_rigid, &fused_rigid);
  std::printf(
      "true / estimated normal force at %.1f N: 0.08 MPa pad %.2f (electrodes) vs %.2f (fused); 0.05 MPa "
      "%.2f vs %.2f; rigid plate %.2f vs %.2f\n",
      soft_peak, plain_soft, fused_soft, plain_softer, fused_softer, plain_rigid, fused_rigid);
  EXPECT_GT(plain_soft, 1.3);                                 // the paper's estimator reads the soft pad >30% low ...
  EXPECT_NEAR(fused_soft, 1.0, 0.15);                         // ... the fused one within 15%
  EXPECT_LT(fused_softer - 1.0, 0.3 * (plain_softer - 1.0));  // softer still: less than a third of the shortfall
  EXPECT_NEAR(fused_rigid, plain_rigid, 0.03);
}

}  // namespace
}  // namespace palpate
