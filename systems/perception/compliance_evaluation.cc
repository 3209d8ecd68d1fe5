#include "systems/perception/compliance_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "systems/perception/rank_correlation.h"

namespace palpate {
namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

ComplianceEvaluation EvaluateClassifier(const ComplianceClassifier& model, const FeatureTable& test) {
  ComplianceEvaluation e;
  e.classes = model.classes();
  const std::size_t trained = e.classes.size();
  for (const std::string& m : test.material)
    if (std::find(e.classes.begin(), e.classes.end(), m) == e.classes.end()) e.classes.push_back(m);
  const std::size_t k = e.classes.size();
  e.confusion.assign(k, std::vector<int>(k, 0));
  auto index_of = [&](const std::string& m) {
    return static_cast<std::size_t>(std::find(e.classes.begin(), e.classes.end(), m) - e.classes.begin());
  };
  // The model's columns, picked from the table's (it may have been trained on a subset).
  std::vector<int> cols;
  for (const auto& c : model.columns()) cols.push_back(test.Column(c));
  std::vector<double> index, modulus, predicted_modulus;
  double se = 0;
  const int index_col = test.Column("feat_compliance_index");
  for (int i = 0; i < test.size(); ++i) {
    std::vector<double> x;
    for (int c : cols) x.push_back(c >= 0 ? test.rows[i][c] : std::numeric_limits<double>::quiet_NaN());
    const CompliancePrediction p = model.Predict(x);
    e.predicted.push_back(p.material);
    e.predicted_modulus_MPa.push_back(p.modulus_MPa);
    const std::size_t t = index_of(test.material[i]);
    e.confusion[t][index_of(p.material)] += 1;
    if (t < trained) {
      ++e.tested;
      if (p.material == test.material[i]) ++e.correct;
    } else {
      ++e.unseen;
    }
    index.push_back(index_col >= 0 ? test.rows[i][index_col] : std::numeric_limits<double>::quiet_NaN());
    e.material.push_back(test.material[i]);
    e.modulus_MPa.push_back(test.modulus_MPa[i]);
    modulus.push_back(test.modulus_MPa[i]);
    predicted_modulus.push_back(p.modulus_MPa);
    se += std::pow(p.log_modulus - std::log(test.modulus_MPa[i]), 2);
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  e.accuracy = e.tested > 0 ? static_cast<double>(e.correct) / e.tested : kNaN;
  e.spearman_index_vs_modulus = test.size() >= 2 ? SpearmanRho(index, modulus) : kNaN;
  e.index_rank_agreement = -e.spearman_index_vs_modulus;
  e.spearman_predicted_vs_modulus = test.size() >= 2 ? SpearmanRho(predicted_modulus, modulus) : kNaN;
  e.index = index;
  e.log_modulus_rmse = test.size() > 0 ? std::sqrt(se / test.size()) : kNaN;
  return e;
}

nlohmann::json ToJson(const ComplianceEvaluation& e) {
  nlohmann::json j;
  j["accuracy"] = Number(e.accuracy);
  j["tested"] = e.tested;
  j["correct"] = e.correct;
  j["unseen_material_rows"] = e.unseen;
  j["classes"] = e.classes;
  j["confusion_matrix"] = {{"rows", "true material"}, {"columns", "predicted material"}, {"counts", e.confusion}};
  j["spearman_index_vs_modulus"] = Number(e.spearman_index_vs_modulus);
  j["index_rank_agreement"] = Number(e.index_rank_agreement);
  j["index_rank_agreement_note"] =
      "= -spearman(compliance index, true modulus); the index grows with softness, so +1 is a perfect order";
  j["spearman_predicted_vs_modulus"] = Number(e.spearman_predicted_vs_modulus);
  j["log_modulus_rmse"] = Number(e.log_modulus_rmse);
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < e.predicted.size(); ++i) {
    rows.push_back({{"material", e.material[i]},
                    {"predicted", e.predicted[i]},
                    {"modulus_MPa", e.modulus_MPa[i]},
                    {"predicted_modulus_MPa", Number(e.predicted_modulus_MPa[i])},
                    {"compliance_index", Number(e.index[i])}});
  }
  j["predictions"] = rows;
  return j;
}

}  // namespace palpate
