#include "systems/sensors/force_estimator.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "systems/sensors/biotac_geometry.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

ForceEstimatorConfig Config(const Eigen::Vector3d& S = Eigen::Vector3d(0.002, 0.003, 0.004)) {
  ForceEstimatorConfig c;
  c.calibration.S = S;
  c.tare_frames = 20;
  return c;
}

BioTacFrame RestFrame(int k) {
  BioTacFrame f;
  for (int i = 0; i < 19; ++i) f.electrodes[i] = static_cast<std::uint16_t>(3100 + 25 * i + (k % 2));
  f.pdc = 800;
  f.t = 0.01 * k;
  return f;
}

TEST(ForceEstimatorTest, FormulaGivesTheExpectedVectorInBothFrames) {
  const Eigen::Vector3d S(0.002, 0.003, 0.004);
  ForceEstimator est(Config(S));
  ForceEstimator::ElectrodeArray drops{};
  drops[BioTacGeometry::Index(17)] = 100.0;  // E17 compressed by 100 counts; normal (0, 0, -1)
  EXPECT_TRUE(est.ForceFromDrops_B(drops).isApprox(Eigen::Vector3d(0, 0, -0.4), 1e-3));
  // Equal drops on E7..E10 with equal scales: the fingertip pushes along the facet normal, +z_P.
  ForceEstimatorConfig c = Config(Eigen::Vector3d::Constant(0.01));
  ForceEstimator iso(c);
  drops.fill(0.0);
  for (int k = 7; k <= 10; ++k) drops[BioTacGeometry::Index(k)] = 50.0;
  const Eigen::Vector3d F_B = iso.ForceFromDrops_B(drops);
  const Eigen::Vector3d F_P = ForceEstimator::ToFacetFrame(F_B);
  EXPECT_NEAR(F_P.z(), 0.01 * 200.0, 2e-3);
  EXPECT_NEAR(F_P.x(), 0.0, 1e-9);
  EXPECT_NEAR(F_P.y(), 0.0, 1e-3);
  EXPECT_TRUE(F_B.isApprox(Eigen::Vector3d(1.0, 0, -1.732), 1e-3));
  // Lateral: E11 (normal toward +y) compressed, the fingertip pushes toward +y.
  drops.fill(0.0);
  drops[BioTacGeometry::Index(11)] = 10.0;
  EXPECT_GT(iso.ForceFromDrops_B(drops).y(), 0.09);

  // Facet-frame scales act along P: E7..E10 (normal z_P) scale with S_z only; E17 (normal -z_B, in P
  // (0, -0.5, 0.866)) with S_y and S_z.
  ForceEstimatorConfig cp = Config(Eigen::Vector3d(0.002, 0.003, 0.004));
  cp.calibration.frame = ForceCalibration::Frame::kFacet;
  ForceEstimator facet(cp);
  drops.fill(0.0);
  for (int k = 7; k <= 10; ++k) drops[BioTacGeometry::Index(k)] = 50.0;
  const Eigen::Vector3d G_P = ForceEstimator::ToFacetFrame(facet.ForceFromDrops_B(drops));
  EXPECT_NEAR(G_P.z(), 0.004 * 200.0, 1e-3);
  EXPECT_NEAR(G_P.x(), 0.0, 1e-9);
  EXPECT_NEAR(G_P.y(), 0.0, 1e-3);
  drops.fill(0.0);
  drops[BioTacGeometry::Index(17)] = 100.0;
  const Eigen::Vector3d H_P = ForceEstimator::ToFacetFrame(facet.ForceFromDrops_B(drops));
  EXPECT_NEAR(H_P.y(), 0.003 * 100.0 * -0.5, 2e-3);
  EXPECT_NEAR(H_P.z(), 0.004 * 100.0 * 0.866, 2e-3);
}

TEST(ForceEstimatorTest, TaresFromTheFirstFramesThenEstimates) {
  ForceEstimator est(Config());
  for (int k = 0; k < 19; ++k) {
    const ForceEstimate& e = est.Update(RestFrame(k));
    EXPECT_FALSE(e.tared);
    EXPECT_EQ(e.F_B, Eigen::Vector3d::Zero());
  }
  EXPECT_TRUE(est.Update(RestFrame(19)).tared);
  for (int i = 0; i < 19; ++i) EXPECT_DOUBLE_EQ(est.electrode_rest()[i], 3100 + 25 * i + 0.5);
  EXPECT_DOUBLE_EQ(est.pdc_rest(), 800.0);

  BioTacFrame f = RestFrame(20);
  EXPECT_FALSE(est.Update(f).in_contact);
  const Eigen::Vector3d half_count =
      Eigen::Vector3d(0.002, 0.003, 0.004).cwiseProduct(BioTacGeometry::N().rowwise().sum() * 0.5);
  EXPECT_TRUE(est.estimate().F_B.isApprox(half_count, 1e-12));
  for (int k = 7; k <= 10; ++k) f.electrodes[BioTacGeometry::Index(k)] -= 300;
  f.pdc = 900;
  const ForceEstimate& e = est.Update(f);
  EXPECT_TRUE(e.in_contact);
  // Drops: 300 on E7..E10 plus the 0.5 count the tare's mean sits above this (even) frame, on every electrode.
  const Eigen::Vector3d raw = BioTacGeometry::N().col(6) * (4 * 300.0) + BioTacGeometry::N().rowwise().sum() * 0.5;
  const Eigen::Vector3d expected_B = Eigen::Vector3d(0.002, 0.003, 0.004).cwiseProduct(raw);
  EXPECT_TRUE(e.F_B.isApprox(expected_B, 1e-12)) << e.F_B.transpose();
  EXPECT_TRUE(e.F_P.isApprox(BioTacGeometry::R_BP().transpose() * e.F_B, 1e-12));
  EXPECT_GT(e.F_P.z(), 0.0);

  // Retare averages the next frames again.
  est.Retare();
  EXPECT_FALSE(est.tared());
  for (int k = 0; k < 20; ++k) est.Update(f);
  EXPECT_TRUE(est.tared());
  EXPECT_LT(est.Update(f).F_B.norm(), 1e-9);
}

TEST(ForceEstimatorTest, ContactThresholdUsesSigmaWithAFloor) {
  ForceEstimator est(Config());
  for (int k = 0; k < 20; ++k) est.Update(RestFrame(k));  // PDC constant: sigma 0
  EXPECT_DOUBLE_EQ(est.contact_threshold(), 805.0);
  BioTacFrame f = RestFrame(30);
  f.pdc = 805;
  EXPECT_FALSE(est.Update(f).in_contact);
  f.pdc = 806;
  EXPECT_TRUE(est.Update(f).in_contact);
}

TEST(ForceEstimatorTest, UpdateAllocatesNothing) {
  ForceEstimator est(Config());
  ForceEstimatorConfig cp = Config();
  cp.calibration.frame = ForceCalibration::Frame::kFacet;
  ForceEstimator facet(cp);
  BioTacFrame f = RestFrame(0);
  test::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) {
    est.Update(f);
    facet.Update(f);
  }
  EXPECT_EQ(counter.count(), 0);
}

TEST(ForceEstimatorTest, RefusesToRunWithoutCalibration) {
  ForceEstimatorConfig c;
  try {
    ForceEstimator est(c);
    FAIL();
  } catch (const std::invalid_argument& e) { EXPECT_NE(std::string(e.what()).find("calibration"), std::string::npos); }
}

class CalibrationFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("palpate_h4_cal_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string LoadError(const std::string& path) {
    try {
      ForceCalibration::Load(path);
    } catch (const std::runtime_error& e) { return e.what(); }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(CalibrationFileTest, RoundTrip) {
  ForceCalibration c;
  c.S = Eigen::Vector3d(0.00123456789, -0.0045, 0.0067);
  c.sensor_id = "biotac-sim-7";
  c.fitted_from = "plate_a.csv";
  c.rms_error_N = Eigen::Vector3d(0.1, 0.2, 0.3);
  const std::string p = (dir_ / "cal.json").string();
  c.Save(p);
  const ForceCalibration r = ForceCalibration::Load(p);
  EXPECT_EQ(r.S, c.S);
  EXPECT_EQ(r.frame, ForceCalibration::Frame::kSensor);
  EXPECT_EQ(r.sensor_id, "biotac-sim-7");
  EXPECT_EQ(r.fitted_from, "plate_a.csv");
  EXPECT_EQ(r.rms_error_N, c.rms_error_N);
  EXPECT_FALSE(r.rms_error_percent.allFinite());
  c.frame = ForceCalibration::Frame::kFacet;
  c.Save(p);
  EXPECT_EQ(ForceCalibration::Load(p).frame, ForceCalibration::Frame::kFacet);
  // A file without "frame" (written before it existed) is a sensor-frame calibration.
  EXPECT_EQ(ForceCalibration::Load(Write("old.json", "{\"S\": [1, 2, 3]}")).frame, ForceCalibration::Frame::kSensor);
}

// The PDC fusion: both fields round-trip; one without the other, or a negative value, is refused by name.
TEST_F(CalibrationFileTest, PdcFusionFieldsRoundTripAndGoTogether) {
  ForceCalibration c;
  c.S = Eigen::Vector3d(0.003, 0.003, 0.003);
  c.pdc_knee = 724.5;
  c.pdc_scale = 0.0055;
  const std::string p = (dir_ / "fused.json").string();
  c.Save(p);
  const ForceCalibration r = ForceCalibration::Load(p);
  EXPECT_TRUE(r.has_pdc_fusion());
  EXPECT_EQ(r.pdc_knee, 724.5);
  EXPECT_EQ(r.pdc_scale, 0.0055);
  EXPECT_FALSE(ForceCalibration::Load(Write("plain.json", "{\"S\": [1, 2, 3]}")).has_pdc_fusion());
  const std::string half = Write("half.json", "{\"S\": [1, 2, 3], \"pdc_knee_counts\": 700}");
  EXPECT_NE(LoadError(half).find("go together"), std::string::npos) << LoadError(half);
  EXPECT_NE(LoadError(half).find(half), std::string::npos);
  const std::string neg =
      Write("neg.json", "{\"S\": [1, 2, 3], \"pdc_knee_counts\": 700, \"pdc_scale_N_per_count\": -1}");
  EXPECT_NE(LoadError(neg).find("'pdc_scale_N_per_count' must be a finite number >= 0"), std::string::npos)
      << LoadError(neg);
}

// The fused normal force: the electrodes' estimate plus pdc_scale x the PDC rise beyond the knee (none below it).
TEST(ForceEstimatorTest, PdcFusionAddsTheRiseBeyondTheKnee) {
  ForceEstimatorConfig config;
  config.calibration.S = Eigen::Vector3d(0.003, 0.003, 0.003);
  config.calibration.pdc_knee = 100.0;
  config.calibration.pdc_scale = 0.01;
  config.tare_frames = 1;
  ForceEstimator fused(config);
  config.calibration.pdc_knee = config.calibration.pdc_scale = ForceCalibration::kNaN;
  ForceEstimator plain(config);
  BioTacFrame rest;
  rest.electrodes.fill(3000);
  rest.pdc = 800;
  fused.Update(rest);
  plain.Update(rest);
  BioTacFrame pressed = rest;
  pressed.electrodes[6] = pressed.electrodes[7] = pressed.electrodes[8] = pressed.electrodes[9] = 2800;
  pressed.pdc = 850;  // 50 counts: below the knee, nothing added
  EXPECT_NEAR(fused.Update(pressed).F_P.z(), plain.Update(pressed).F_P.z(), 1e-12);
  pressed.pdc = 1200;  // 400 counts: 300 beyond the knee, 3 N more along z_P, nothing along x_P, y_P
  const ForceEstimate f = fused.Update(pressed), e = plain.Update(pressed);
  EXPECT_NEAR(f.F_P.z() - e.F_P.z(), 3.0, 1e-9);
  EXPECT_NEAR(f.F_P.x(), e.F_P.x(), 1e-12);
  EXPECT_NEAR(f.F_P.y(), e.F_P.y(), 1e-12);
  EXPECT_NEAR((ForceEstimator::ToFacetFrame(f.F_B) - f.F_P).norm(), 0.0, 1e-12);  // F_B is the same force
}

TEST_F(CalibrationFileTest, BadFilesNameTheFileAndTheProblem) {
  const std::string missing = (dir_ / "nope.json").string();
  EXPECT_NE(LoadError(missing).find(missing), std::string::npos);
  EXPECT_NE(LoadError(missing).find("cannot open"), std::string::npos);

  const std::string not_json = Write("bad.json", "{\"S\": [1, 2,");
  EXPECT_NE(LoadError(not_json).find("not valid JSON"), std::string::npos) << LoadError(not_json);
  EXPECT_NE(LoadError(not_json).find(not_json), std::string::npos);

  const std::string no_s = Write("nos.json", "{\"sensor_id\": \"x\"}");
  EXPECT_NE(LoadError(no_s).find("missing field 'S'"), std::string::npos) << LoadError(no_s);

  const std::string short_s = Write("short.json", "{\"S\": [1, 2]}");
  EXPECT_NE(LoadError(short_s).find("array of 3 numbers"), std::string::npos) << LoadError(short_s);

  const std::string text_s = Write("text.json", "{\"S\": [1, \"a\", 3]}");
  EXPECT_NE(LoadError(text_s).find("'S'[1]"), std::string::npos) << LoadError(text_s);

  const std::string other = Write("other.json", "{\"format\": \"something\", \"S\": [1, 2, 3]}");
  EXPECT_NE(LoadError(other).find("'format'"), std::string::npos) << LoadError(other);

  const std::string version = Write("v.json", "{\"version\": 9, \"S\": [1, 2, 3]}");
  EXPECT_NE(LoadError(version).find("'version'"), std::string::npos) << LoadError(version);

  const std::string frame = Write("f.json", "{\"frame\": \"W\", \"S\": [1, 2, 3]}");
  EXPECT_NE(LoadError(frame).find("'frame'"), std::string::npos) << LoadError(frame);
  EXPECT_NE(LoadError(frame).find("\"P\""), std::string::npos) << LoadError(frame);
}

}  // namespace
}  // namespace palpate
