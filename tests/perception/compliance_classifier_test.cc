#include "systems/perception/compliance_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <unistd.h>

#include <gtest/gtest.h>

#include "systems/perception/press_features.h"

namespace palpate {
namespace {

// Three materials whose PDC per newton and change per PDC follow ln(E), plus a feature of pure noise ten times
// larger than the informative ones' spread (the Fisher weights must shrink it) and a column of NaN.
struct Clusters {
  std::vector<std::string> columns = {"feat_pdc_per_N", "feat_electrode_change_per_pdc", "feat_hysteresis",
                                      "feat_slope_N_per_mm"};
  std::vector<std::vector<double>> rows;
  std::vector<std::string> labels;
  std::vector<double> modulus;

  Clusters(int per_class, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    const std::vector<std::pair<std::string, double>> materials = {{"hard", 10.0}, {"medium", 1.0}, {"soft", 0.1}};
    for (const auto& [name, E] : materials) {
      for (int i = 0; i < per_class; ++i) {
        const double lnE = std::log(E);
        rows.push_back({30.0 - 8.0 * lnE + 1.5 * n01(rng), 3.0 + 0.5 * lnE + 0.1 * n01(rng), 20.0 * n01(rng), NAN});
        labels.push_back(name);
        modulus.push_back(E * std::exp(0.05 * n01(rng)));
      }
    }
  }
};

TEST(ComplianceClassifierTest, SeparatesSyntheticClustersAndRegressesModulus) {
  const Clusters train(30, 1), test(20, 2);
  const ComplianceClassifier model =
      ComplianceClassifier::Train(train.columns, train.rows, train.labels, train.modulus);
  EXPECT_EQ(model.classes(), (std::vector<std::string>{"hard", "medium", "soft"}));
  EXPECT_LT(model.weights()[2], 0.05);  // the noise feature barely counts
  EXPECT_EQ(model.weights()[3], 0.0);   // all NaN: unusable
  EXPECT_EQ(model.coefficients()[3], 0.0);
  int correct = 0;
  double se = 0;
  for (std::size_t i = 0; i < test.rows.size(); ++i) {
    const CompliancePrediction p = model.Predict(test.rows[i]);
    correct += p.material == test.labels[i];
    se += std::pow(p.log_modulus - std::log(test.modulus[i]), 2);
  }
  const double accuracy = static_cast<double>(correct) / test.rows.size();
  const double rmse = std::sqrt(se / test.rows.size());
  EXPECT_GE(accuracy, 0.95);
  EXPECT_LT(rmse, 0.5);  // ln E spans 4.6 over the three materials
  // A NaN feature at prediction is imputed by the mean and does not break the prediction.
  std::vector<double> x = test.rows[0];
  x[2] = NAN;
  EXPECT_EQ(model.Predict(x).material, "hard");
  EXPECT_THROW(model.Predict({1.0}), std::invalid_argument);
}

TEST(ComplianceClassifierTest, RefusesGroundTruthAndBadInput) {
  const Clusters c(5, 3);
  std::vector<std::string> cols = c.columns;
  cols[2] = "modulus_MPa";  // ground truth as a feature
  try {
    ComplianceClassifier::Train(cols, c.rows, c.labels, c.modulus);
    FAIL() << "accepted a ground-truth column";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("modulus_MPa"), std::string::npos) << e.what();
  }
  cols[2] = "hold_normal_force_true_N";
  EXPECT_THROW(ComplianceClassifier::Train(cols, c.rows, c.labels, c.modulus), std::invalid_argument);
  cols[2] = "feat_pdc_per_N";  // listed twice
  EXPECT_THROW(ComplianceClassifier::Train(cols, c.rows, c.labels, c.modulus), std::invalid_argument);
  std::vector<double> bad_modulus = c.modulus;
  bad_modulus[0] = 0;
  EXPECT_THROW(ComplianceClassifier::Train(c.columns, c.rows, c.labels, bad_modulus), std::invalid_argument);
  std::vector<std::string> one_label(c.labels.size(), "x");
  EXPECT_THROW(ComplianceClassifier::Train(c.columns, c.rows, one_label, c.modulus), std::invalid_argument);
  std::vector<std::vector<double>> ragged = c.rows;
  ragged[1].pop_back();
  EXPECT_THROW(ComplianceClassifier::Train(c.columns, ragged, c.labels, c.modulus), std::invalid_argument);
}

// Non-finite input is refused by name, never trained on: an infinite feature or modulus, a ridge < 0 or NaN, and a
// training set whose features are all missing (it would predict the mean modulus for every press).
TEST(ComplianceClassifierTest, RefusesNonFiniteInputAndAllMissingFeatures) {
  const Clusters c(5, 3);
  auto error = [&](const std::vector<std::vector<double>>& rows, const std::vector<double>& modulus, double ridge) {
    ComplianceClassifierOptions o;
    o.ridge = ridge;
    try {
      ComplianceClassifier::Train(c.columns, rows, c.labels, modulus, o);
    } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  std::vector<std::vector<double>> rows = c.rows;
  rows[3][1] = INFINITY;
  EXPECT_NE(error(rows, c.modulus, 0.3).find("feature '" + c.columns[1] + "' is inf"), std::string::npos);
  std::vector<double> modulus = c.modulus;
  modulus[2] = INFINITY;
  EXPECT_NE(error(c.rows, modulus, 0.3).find("must be a positive finite number"), std::string::npos);
  for (double ridge : {-1.0, static_cast<double>(NAN), static_cast<double>(INFINITY)})
    EXPECT_NE(error(c.rows, c.modulus, ridge).find("ridge"), std::string::npos) << ridge;
  rows = c.rows;
  for (auto& r : rows) std::fill(r.begin(), r.end(), NAN);
  EXPECT_NE(error(rows, c.modulus, 0.3).find("every feature of the"), std::string::npos);
  EXPECT_EQ(error(c.rows, c.modulus, 0.0), "no error");  // 0: no ridge term, allowed
}

TEST(ComplianceClassifierTest, SaveLoadRoundTrip) {
  const Clusters train(10, 4), test(5, 5);
  const ComplianceClassifier model =
      ComplianceClassifier::Train(train.columns, train.rows, train.labels, train.modulus);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("palpate_classifier_" + std::to_string(::getpid()) + ".json"))
          .string();
  model.Save(path);
  const ComplianceClassifier loaded = ComplianceClassifier::Load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.columns(), model.columns());
  for (const auto& x : test.rows) {
    const CompliancePrediction a = model.Predict(x), b = loaded.Predict(x);
    EXPECT_EQ(a.material, b.material);
    EXPECT_DOUBLE_EQ(a.log_modulus, b.log_modulus);
  }
  nlohmann::json j = model.ToJson();
  j.erase("centroids");
  EXPECT_THROW(ComplianceClassifier::FromJson(j), std::runtime_error);
  j = model.ToJson();
  j["columns"][0] = "object_indentation_true_mm";
  EXPECT_THROW(ComplianceClassifier::FromJson(j), std::runtime_error);
  EXPECT_THROW(ComplianceClassifier::Load("/nonexistent/dir/model.json"), std::runtime_error);
}

}  // namespace
}  // namespace palpate
