#pragma once
// A discrimination model of compliance trained on press features: nearest centroids for the material
// and a least-squares regression of log modulus, both on measured features only.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace palpate {

struct ComplianceClassifierOptions {
  /// Ridge term of the regression (on standardized features), so that collinear features (PDC saturation and PDC
  /// per newton at a fixed target, say) do not blow up the coefficients. 0.3 gave the smallest ln(E) error at
  /// unseen tilts on 7 simulated training presses (RMSE 2.8 against 4.9 at 0.01; aluminium's 68.9 GPa dominates).
  double ridge = 0.3;
  /// Weigh each standardized feature in the centroid distance by its Fisher ratio (between-class over within-class
  /// variance, normalized to the largest). Without it every feature counts alike, and noisy ones (hysteresis on a
  /// vibrating arm) drown the informative ones.
  bool fisher_weights = true;
};

/// What the model says about one press.
struct CompliancePrediction {
  std::string material;    ///< nearest centroid
  double distance = 0;     ///< to it (weighted, standardized units)
  double log_modulus = 0;  ///< ln(E / 1 MPa), regression
  double modulus_MPa = 0;  ///< exp(log_modulus)
};

/// Nearest centroids on standardized features (each feature scaled by its pooled within-class standard deviation,
/// optionally Fisher-weighted) and a ridge least-squares regression of ln(modulus in MPa) on the features
/// standardized by their overall mean and deviation. Missing values (NaN) are replaced by the training mean of
/// their column (0 after standardizing), in training and in prediction; a column that is NaN or constant over the
/// whole training set gets weight 0.
///
/// Only what a robot measures may be a feature: Train refuses any column that is not one of
/// PressFeatures::Names() (the modulus, true force or true indentation columns of results.csv are not), naming it.
class ComplianceClassifier {
 public:
  /// rows[i] holds the values of `columns` for press i; labels[i] its material, modulus_MPa[i] > 0 its modulus.
  /// Throws std::invalid_argument for a column outside PressFeatures::Names() or listed twice, ragged rows,
  /// mismatched sizes, fewer than 2 rows, a modulus <= 0 or fewer than 2 materials.
  static ComplianceClassifier Train(const std::vector<std::string>& columns,
                                    const std::vector<std::vector<double>>& rows,
                                    const std::vector<std::string>& labels, const std::vector<double>& modulus_MPa,
                                    const ComplianceClassifierOptions& options = {});

  /// x holds the values of columns() (same order). Throws std::invalid_argument on a wrong size.
  CompliancePrediction Predict(const std::vector<double>& x) const;

  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::string>& classes() const { return classes_; }
  /// Centroid distance weights (one per column) and regression coefficients (standardized units).
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<double>& coefficients() const { return beta_; }

  nlohmann::json ToJson() const;
  /// Throws std::runtime_error naming the missing or malformed field.
  static ComplianceClassifier FromJson(const nlohmann::json& j);
  /// Writes / reads JSON files; throws std::runtime_error naming the path.
  void Save(const std::string& path) const;
  static ComplianceClassifier Load(const std::string& path);

 private:
  std::vector<std::string> columns_;
  std::vector<double> mean_, scale_;  ///< overall mean and deviation (regression, imputation)
  std::vector<double> within_scale_;  ///< pooled within-class deviation (centroids)
  std::vector<double> weights_;       ///< centroid distance weights
  std::vector<std::string> classes_;
  std::vector<std::vector<double>> centroids_;  ///< per class, raw units (NaN imputed)
  double intercept_ = 0;
  std::vector<double> beta_;
};

}  // namespace palpate
