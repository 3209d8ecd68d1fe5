#include "systems/sensors/calibration.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "systems/sensors/biotac_geometry.h"
#include "systems/sensors/biotac_sensor_model.h"
#include "tests/sensors/synthetic_skin.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A recording whose reference force is exactly S_true .* N (E_rest - E) (+ optional noise on F_ref), after 1 s of
// rest: the least-squares fit must give S_true back.
BioTacRecording LinearRecording(const Eigen::Vector3d& S_true, double force_noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> drop(0.0, 300.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  BioTacRecording rec;
  rec.source = "linear";
  rec.has_force_ref = true;
  std::array<double, 19> rest;
  for (int i = 0; i < 19; ++i) rest[i] = 3100 + 20 * i;
  for (int k = 0; k < 600; ++k) {
    BioTacRecordingRow row;
    row.t = 0.01 * k;
    ForceEstimator::ElectrodeArray d{};
    if (k >= 100) {
      for (auto& v : d) v = drop(rng);
    }
    for (int i = 0; i < 19; ++i) row.E[i] = rest[i] - d[i];
    row.pdc = k >= 100 ? 1000 : 850;
    row.F_ref = S_true.cwiseProduct(ForceEstimator::WeightedNormalSum(d));
    for (int a = 0; a < 3; ++a) row.F_ref[a] += force_noise * noise(rng);
    rec.rows.push_back(row);
  }
  return rec;
}

TEST(ForceCalibrationFitTest, RecoversKnownScales) {
  const Eigen::Vector3d S_true(0.0021, 0.0035, 0.0042);
  const BioTacRecording rec = LinearRecording(S_true, 0.0, 1);
  const ForceCalibration cal = ForceCalibrationFit::Fit(rec, {}, ForceCalibration::Frame::kSensor);
  EXPECT_EQ(cal.frame, ForceCalibration::Frame::kSensor);
  EXPECT_TRUE(cal.S.isApprox(S_true, 1e-10)) << cal.S.transpose();
  EXPECT_LT(cal.rms_error_N.maxCoeff(), 1e-9);
  EXPECT_EQ(cal.fitted_from, "linear");

  // With 0.05 N of reference noise the fit is still close and the RMS error is the noise.
  const BioTacRecording noisy = LinearRecording(S_true, 0.05, 2);
  const ForceCalibration c2 = ForceCalibrationFit::Fit(noisy, {}, ForceCalibration::Frame::kSensor);
  EXPECT_TRUE(c2.S.isApprox(S_true, 2e-3)) << c2.S.transpose();
  const CalibrationErrors e = ForceCalibrationFit::Evaluate(LinearRecording(S_true, 0.05, 3), c2);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(e.rms_N[a], 0.05, 0.006);
  EXPECT_NEAR(e.frames, 510, 1);  // the tare ends 0.1 s before the onset at 1.0 s
}

// The default fit acts in the facet frame: a recording whose force is F_B = R_BP (S_true .* R_PB N (E_rest - E))
// gives S_true back, and the sensor-frame fit of the same recording does not (its x_B and z_B mix).
TEST(ForceCalibrationFitTest, RecoversKnownScalesInTheFacetFrame) {
  const Eigen::Vector3d S_true(0.0031, 0.0150, 0.0029);
  BioTacRecording rec = LinearRecording(Eigen::Vector3d::Ones(), 0.0, 4);
  const Eigen::Matrix3d R_BP = BioTacGeometry::R_BP();
  for (auto& row : rec.rows) row.F_ref = R_BP * S_true.cwiseProduct(R_BP.transpose() * row.F_ref);
  const ForceCalibration cal = ForceCalibrationFit::Fit(rec);
  EXPECT_EQ(cal.frame, ForceCalibration::Frame::kFacet);
  EXPECT_TRUE(cal.S.isApprox(S_true, 1e-10)) << cal.S.transpose();
  EXPECT_LT(cal.rms_error_N.maxCoeff(), 1e-9);
  const ForceCalibration in_b = ForceCalibrationFit::Fit(rec, {}, ForceCalibration::Frame::kSensor);
  EXPECT_GT(in_b.rms_error_N.maxCoeff(), 0.1) << in_b.rms_error_N.transpose();
}

TEST(ForceCalibrationFitTest, RefusesRecordingsWithoutForces) {
  BioTacRecording rec = LinearRecording(Eigen::Vector3d::Constant(0.003), 0.0, 1);
  rec.has_force_ref = false;
  try {
    ForceCalibrationFit::Fit(rec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Fx_ref"), std::string::npos) << e.what();
  }
}

// A recording whose reference forces are all 0 (a force plate not connected, say) is refused by name, not fitted
// as S = (0, 0, 0) with errors of "nan%".
TEST(ForceCalibrationFitTest, RefusesAllZeroReferenceForces) {
  BioTacRecording rec = LinearRecording(Eigen::Vector3d::Constant(0.003), 0.0, 1);
  const ForceCalibration good = ForceCalibrationFit::Fit(rec);
  for (auto& row : rec.rows) row.F_ref.setZero();
  for (auto frame : {ForceCalibration::Frame::kFacet, ForceCalibration::Frame::kSensor}) {
    try {
      const ForceCalibration cal = ForceCalibrationFit::Fit(rec, {}, frame);
      FAIL() << "fitted S = " << cal.S.transpose();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("recording 'linear': the reference force along x_"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("is 0 in all"), std::string::npos) << e.what();
    }
  }
  try {
    ForceCalibrationFit::Evaluate(rec, good);
    FAIL() << "evaluated against a constant reference force";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'linear': the reference force is 0, 0, 0 N in all"), std::string::npos)
        << e.what();
  }
}

// A simulated force plate (the paper's Figure 4 protocol) with a simple quasi-static skin instead of the plant's
// contact solver: the facet is kept parallel to a rigid plate; a normal force Fn spreads as a Hertz-like pressure
// p0 sqrt(1 - r^2/a^2) over a disc whose radius grows as Fn^(1/3); each facet patch compresses by the skin law of
// docs/skin-model.md, s = g0 x / (1 + x^m)^(1/m) + tau / k_a (x = tau / tau0); the fluid pressure is the displaced
// volume over a lumped compliance; a tangential force Ft drags the skin by Ft / k_t. The reference force is what
// the fingertip applies to the plate: Fn z_P + Ft. It exercises the sensor model and the fit end to end, not the
// plant.
struct Plate {
  test::SyntheticSkin skin = test::MakeSyntheticSkin();
  double tau0 = 0.04e6, m = 8, k_a = 10e9, compliance = 3000e-9 / 1e6, k_t = 3000.0;

  void Load(double Fn, const Eigen::Vector3d& Ft_B, SkinState* s) const {
    const Eigen::Isometry3d X_PB = BioTacGeometry::X_BP().inverse();
    const double a = std::min(4.0e-3, 2.2e-3 * std::cbrt(std::max(Fn, 0.0) / 1.0));
    const double p0 = Fn > 0 ? 3.0 * Fn / (2.0 * kPi * a * a) : 0.0;
    const double g0 = skin.mesh->fluid_gap;
    double volume = 0.0, area = 0.0;
    for (int j : skin.facet) {
      const Eigen::Vector3d p_P = X_PB * skin.mesh->position.col(j);
      const double r2 = p_P.head<2>().squaredNorm();
      const double tau = r2 < a * a ? p0 * std::sqrt(1.0 - r2 / (a * a)) : 0.0;
      const double x = tau / tau0;
      s->compression[j] = g0 * x / std::pow(1.0 + std::pow(x, m), 1.0 / m) + tau / k_a;
      s->contact_pressure[j] = tau;
      volume += skin.mesh->area[j] * s->compression[j];
      if (tau > 0) area += skin.mesh->area[j];
    }
    s->fluid_pressure = volume / compliance;
    s->contact_area = area;
    // The plate drags the skin opposite to the force the fingertip applies to it.
    s->shear_displacement = -Ft_B / k_t;
  }
};

// Press and slide: Fn in [0, Fn_max] and tangential forces along x_P and y_P, with the motion's own frequencies.
BioTacRecording PlateRun(const Plate& plate, double Fn_max, double Ftx_max, double Fty_max, double f1, double f2,
                         double f3, std::uint64_t seed) {
  BioTacSensorModelConfig cfg;
  cfg.seed = 42;  // one physical sensor for both runs
  BioTacSensorModel model(cfg, plate.skin.mesh);
  SkinState s = test::RestingState(plate.skin);
  BioTacRecording rec;
  rec.source = "plate";
  rec.has_force_ref = true;
  const Eigen::Matrix3d R_BP = BioTacGeometry::R_BP();
  BioTacFrame frame;
  // Other noise for each run: skip a run-dependent number of frames at rest.
  for (std::uint64_t k = 0; k < 37 * seed; ++k) model.MakeFrame(0.0, s, &frame);
  for (int k = 0; k < 1500; ++k) {
    const double t = 0.01 * k;
    const double on = t < 1.0 ? 0.0 : 1.0;
    const double Fn = on * Fn_max * 0.5 * (1.0 - std::cos(2 * kPi * f1 * (t - 1.0)));
    // Sliding needs normal load: tangential force stays within a friction cone of 0.5 Fn.
    const double cone = 0.5 * Fn;
    const double fx = std::clamp(Ftx_max * std::sin(2 * kPi * f2 * t), -cone, cone);
    const double fy = std::clamp(Fty_max * std::sin(2 * kPi * f3 * t + 1.0), -cone, cone);
    const Eigen::Vector3d Ft_B = R_BP * Eigen::Vector3d(fx, fy, 0.0);
    plate.Load(Fn, Ft_B, &s);
    model.MakeFrame(t, s, &frame);
    BioTacRecordingRow row = BioTacRecordingRow::FromFrame(frame);
    row.F_ref = Fn * R_BP.col(2) + Ft_B;
    rec.rows.push_back(row);
  }
  return rec;
}

void Report(const char* name, const CalibrationErrors& e) {
  std::printf("plate: %-28s RMS (%.3f, %.3f, %.3f) N = (%.1f, %.1f, %.1f) %% of range (%.1f, %.1f, %.1f) N\n", name,
              e.rms_N.x(), e.rms_N.y(), e.rms_N.z(), e.percent.x(), e.percent.y(), e.percent.z(), e.range_N.x(),
              e.range_N.y(), e.range_N.z());
}

// Press (0-6 N) and slide across the facet (along x_P = y_B, up to 2 N); evaluate on another motion (4.5 N, 1.5 N,
// other frequencies). The paper's result is below 10% of the applied range per axis.
TEST(ForceCalibrationFitTest, SimulatedForcePlateCalibratesBelowTenPercent) {
  const Plate plate;
  const BioTacRecording fit_run = PlateRun(plate, 6.0, 2.0, 0.0, 0.35, 0.6, 0.45, 1);
  const BioTacRecording eval_run = PlateRun(plate, 4.5, 1.5, 0.0, 0.25, 0.8, 0.3, 2);
  // No slide along y_P here, so the facet frame's S_y would be unidentified (0): the paper's sensor frame B.
  const ForceCalibration cal = ForceCalibrationFit::Fit(fit_run, {}, ForceCalibration::Frame::kSensor);
  const CalibrationErrors on_fit = ForceCalibrationFit::Evaluate(fit_run, cal);
  const CalibrationErrors on_eval = ForceCalibrationFit::Evaluate(eval_run, cal);
  std::printf("plate: S = (%.5f, %.5f, %.5f) N/count\n", cal.S.x(), cal.S.y(), cal.S.z());
  Report("fit run", on_fit);
  Report("evaluation run", on_eval);
  EXPECT_GT(cal.S.minCoeff(), 0.0);  // drops are positive under load: positive scales
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(on_fit.percent[a], 5.0);
    EXPECT_LT(on_eval.percent[a], 10.0);
  }

  // Sliding along the facet's long axis y_P (toward the tip) as well. No facet electrode normal has a y_P
  // component, so N (E_rest - E) sees that drag only through E17-E19 and the side rows, along z_B in B, while the
  // force has 0.87 of it along x_B: the sensor-frame diag(S) cannot map it. With the scales in the facet frame
  // (ForceCalibration) the drag has a scale of its own, S_y.
  const BioTacRecording fit_y = PlateRun(plate, 6.0, 2.0, 2.0, 0.35, 0.6, 0.45, 1);
  const BioTacRecording eval_y = PlateRun(plate, 4.5, 1.5, 1.5, 0.25, 0.8, 0.3, 2);
  const ForceCalibration cal_b = ForceCalibrationFit::Fit(fit_y, {}, ForceCalibration::Frame::kSensor);
  const CalibrationErrors eval_b = ForceCalibrationFit::Evaluate(eval_y, cal_b);
  Report("with y_P slide, B: fit run", ForceCalibrationFit::Evaluate(fit_y, cal_b));
  Report("with y_P slide, B: evaluation", eval_b);
  const ForceCalibration cal_p = ForceCalibrationFit::Fit(fit_y);
  const CalibrationErrors eval_p = ForceCalibrationFit::Evaluate(eval_y, cal_p);
  Report("with y_P slide, P: fit run", ForceCalibrationFit::Evaluate(fit_y, cal_p));
  Report("with y_P slide, P: evaluation", eval_p);
  EXPECT_GT(cal_p.S.minCoeff(), 0.0);
  for (int a = 0; a < 3; ++a) EXPECT_LT(eval_p.percent[a], 10.0);
  EXPECT_LT(eval_p.percent.x(), eval_b.percent.x() - 1.0);
}

}  // namespace
}  // namespace palpate
