#pragma once
// Train on one table of press features, test on another: what `palpate classify` reports.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "systems/perception/compliance_classifier.h"
#include "systems/perception/feature_table.h"

namespace palpate {

/// The scores of a classifier on a test table.
struct ComplianceEvaluation {
  std::vector<std::string> classes;         ///< trained classes, then test labels not trained on
  std::vector<std::vector<int>> confusion;  ///< [true][predicted], classes order
  int tested = 0;                           ///< test rows whose material was trained on
  int correct = 0;
  int unseen = 0;       ///< test rows of materials not trained on (not in the accuracy)
  double accuracy = 0;  ///< correct / tested (NaN if tested == 0)
  /// Spearman's rho of the compliance index vs the true modulus over all test rows. Higher index = softer, so
  /// a good index gives rho near -1; index_rank_agreement = -rho (near +1 good).
  double spearman_index_vs_modulus = 0;
  double index_rank_agreement = 0;
  double spearman_predicted_vs_modulus = 0;   ///< regression's modulus vs the true one (near +1 good)
  double log_modulus_rmse = 0;                ///< of ln(E), regression
  std::vector<std::string> material;          ///< per test row: the true label
  std::vector<double> modulus_MPa;            ///< per test row: the true modulus
  std::vector<double> index;                  ///< per test row: feat_compliance_index
  std::vector<std::string> predicted;         ///< per test row
  std::vector<double> predicted_modulus_MPa;  ///< per test row
};

/// Scores `model` on `test` (its compliance index column feeds the rank correlation).
ComplianceEvaluation EvaluateClassifier(const ComplianceClassifier& model, const FeatureTable& test);

/// JSON of an evaluation (NaN as null).
nlohmann::json ToJson(const ComplianceEvaluation& e);

}  // namespace palpate
