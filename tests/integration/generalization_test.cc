// A small version of the generalization evaluation of examples/README.md: real paper presses run as
// sweeps, their features read back from results.csv, a classifier trained on some poses and tested on poses, an
// offset and a hardness it never saw. The documented example trains on 45 presses and tests on 48; this one trains
// on 10 (tilts 0 and 10 degrees about x_W) and tests on 6 (tilt 5 degrees about y_W at another offset, and a 0.41 MPa
// rubber between 30A and 50 00), about a minute on 2 cores.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "diagrams/sweep.h"
#include "systems/perception/compliance_classifier.h"
#include "systems/perception/compliance_evaluation.h"
#include "systems/perception/feature_table.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

FeatureTable RunAndRead(const SweepSpec& spec, const std::string& name) {
  const std::string dir = testing::TempDir() + "/generalization_test_" + name;
  fs::remove_all(dir);
  SweepOptions o;
  o.progress = false;
  o.jobs = 2;
  const SweepReport r = RunSweep(spec, dir, o);
  EXPECT_EQ(r.failed, 0) << name;
  return ReadFeatureTable(dir + "/results.csv");
}

TEST(GeneralizationTest, UnseenPoseOffsetAndHardness) {
  const std::vector<std::string> materials = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo",
                                              "polyurethane_30oo"};
  SweepSpec train_spec;
  train_spec.materials = materials;
  train_spec.tilts_deg = {{0, 0}, {10, 0}};
  train_spec.offsets_mm = {{7, -7}};
  SweepSpec test_spec;
  test_spec.materials = materials;
  test_spec.moduli_MPa = {0.41};
  test_spec.tilts_deg = {{0, 5}};
  test_spec.offsets_mm = {{3, -2}};
  const FeatureTable train = RunAndRead(train_spec, "train");
  const FeatureTable test = RunAndRead(test_spec, "test");
  ASSERT_EQ(train.size(), 10);
  ASSERT_EQ(test.size(), 6);

  const ComplianceClassifier model =
      ComplianceClassifier::Train(train.columns, train.rows, train.material, train.modulus_MPa);
  const ComplianceEvaluation e = EvaluateClassifier(model, test);
  std::printf("unseen pose and offset: %d of %d classified right; index rank agreement over 6 moduli %.3f\n", e.correct,
              e.tested, e.index_rank_agreement);
  EXPECT_EQ(e.tested, 5);  // the 0.41 MPa rubber is no class of the model: it is ranked, not classified
  EXPECT_EQ(e.correct, 5);
  EXPECT_GE(e.index_rank_agreement, 0.95);

  // The unseen hardness lands between its neighbours on the compliance index (higher = softer).
  const int idx = test.Column("feat_compliance_index");
  auto index_of = [&](const std::string& material) {
    const auto it = std::find(test.material.begin(), test.material.end(), material);
    return test.rows[static_cast<std::size_t>(it - test.material.begin())][idx];
  };
  const double unseen = index_of("E=0.41MPa");
  EXPECT_GT(unseen, index_of("polyurethane_30a"));
  EXPECT_LT(unseen, index_of("polyurethane_50oo"));
}

}  // namespace
}  // namespace palpate
