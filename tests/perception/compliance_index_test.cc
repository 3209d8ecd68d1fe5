#include "systems/perception/compliance_index.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "systems/perception/rank_correlation.h"
#include "systems/perception/recording_press_samples.h"
#include "tests/perception/synthetic_press.h"

namespace palpate {
namespace {

using test::SyntheticPress;

double Index(const SyntheticPress& p) { return ComputePressFeatures(p.Samples(), 10.0).compliance_index; }

// Each cue of the full form moves the index toward "softer" in the direction the physics says.
TEST(ComplianceIndexTest, FullFormEachCueInItsDirection) {
  SyntheticPress p;
  const double base = Index(p);
  ASSERT_TRUE(std::isfinite(base));
  SyntheticPress q = p;
  q.k_N_per_mm = 1.0;  // more indentation per newton
  EXPECT_GT(Index(q), base);
  q = p;
  q.pdc_per_N = 40;  // more pressure per newton (and so less electrode change per PDC)
  EXPECT_GT(Index(q), base);
  q = p;
  q.facet_per_N = 15;  // less skin deformation for the same pressure
  EXPECT_GT(Index(q), base);
}

// A family from hard to soft (stiffness down, PDC per newton up, electrode change per PDC down): strictly rising.
TEST(ComplianceIndexTest, MonotoneOverASoftnessFamily) {
  double last = -1e300;
  for (int i = 0; i < 6; ++i) {
    SyntheticPress p;
    p.k_N_per_mm = 3.0 / (1 + 0.3 * i);
    p.pdc_per_N = 15 + 25 * i;
    p.facet_per_N = 30 - 3 * i;
    const double v = Index(p);
    EXPECT_GT(v, last) << "step " << i;
    last = v;
  }
}

// The index needs force and encoders; the recording index is another number, of PDC and electrodes only.
TEST(ComplianceIndexTest, IndexAndRecordingIndexAreSeparateQuantities) {
  SyntheticPress p;
  PressFeatures f = ComputePressFeatures(p.Samples(), 10.0);
  EXPECT_NEAR(f.compliance_index, -std::log(f.electrode_change_per_pdc) + 0.1 * std::log(f.indentation_per_N_mm),
              1e-12);
  EXPECT_EQ(ComplianceIndex(f), f.compliance_index);
  EXPECT_TRUE(std::isnan(ComplianceIndex(PressFeatures{})));
  f.indentation_per_N_mm = NAN;  // no encoders: no index, never the recording index in its place
  EXPECT_TRUE(std::isnan(ComplianceIndex(f)));
  f.pdc_relaxation = 0.02;
  EXPECT_NEAR(RecordingComplianceIndex(f), std::log(0.2) + std::log(0.02) - std::log(f.electrode_change_per_pdc),
              1e-12);
  f.pdc_relaxation = -0.01;  // rigid: noise around 0, floored
  EXPECT_NEAR(RecordingComplianceIndex(f), std::log(0.2) + std::log(0.003) - std::log(f.electrode_change_per_pdc),
              1e-12);
  // Without force in the samples (target 0) the index is NaN and the recording index is what remains.
  const PressFeatures r = ComputePressFeatures(p.Samples(), 0.0);
  EXPECT_TRUE(std::isnan(r.compliance_index));
  EXPECT_EQ(r.recording_compliance_index, RecordingComplianceIndex(r));
}

// The five materials of the seed paper, one simulated press each (tests/perception/data/README.md): the index
// (full form) orders them from aluminium to 30 00, Spearman -1 against the modulus.
TEST(ComplianceIndexTest, OrdersTheFiveSimulatedMaterials) {
  const std::vector<std::pair<std::string, double>> materials = {{"aluminum", 68900.0},
                                                                 {"neoprene_50a", 2.5},
                                                                 {"polyurethane_30a", 0.9},
                                                                 {"polyurethane_50oo", 0.15},
                                                                 {"polyurethane_30oo", 0.08}};
  std::vector<double> index, modulus;
  for (const auto& [name, E] : materials) {
    const std::string path =
        (std::filesystem::path(PALPATE_SOURCE_DIR) / "tests/perception/data" / ("sim_" + name + ".csv.gz")).string();
    const PressFeatures f = ComputePressFeatures(PressSamplesFromRecording(BioTacRecording::Read(path), true), 10.0);
    ASSERT_TRUE(std::isfinite(f.compliance_index)) << name;
    EXPECT_GT(f.pdc_per_N, 10.0) << name;
    EXPECT_GT(f.indentation_per_N_mm, 0.5) << name;
    if (!index.empty()) { EXPECT_GT(f.compliance_index, index.back()) << name << " not softer than the one before"; }
    index.push_back(f.compliance_index);
    modulus.push_back(E);
  }
  EXPECT_DOUBLE_EQ(SpearmanRho(index, modulus), -1.0);
  // The steps are not marginal: the hardest pair (aluminium, neoprene) differs by more than 0.05.
  EXPECT_GT(index[1] - index[0], 0.05);
}

}  // namespace
}  // namespace palpate
