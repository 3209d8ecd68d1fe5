#include "systems/perception/compliance_classifier.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "systems/perception/press_features.h"

namespace palpate {
namespace {

constexpr double kTiny = 1e-12;

void CheckColumns(const std::vector<std::string>& columns) {
  const auto& allowed = PressFeatures::Names();
  std::set<std::string> seen;
  for (const std::string& c : columns) {
    if (std::find(allowed.begin(), allowed.end(), c) == allowed.end()) {
      throw std::invalid_argument(fmt::format(
          "ComplianceClassifier: column '{}' is not a press feature; only PressFeatures::Names() columns (what a "
          "robot measures: {}...) may be features, never ground truth such as the modulus or the true force",
          c, allowed.front()));
    }
    if (!seen.insert(c).second) {
      throw std::invalid_argument(fmt::format("ComplianceClassifier: column '{}' is listed twice", c));
    }
  }
  if (columns.empty()) throw std::invalid_argument("ComplianceClassifier: no feature columns given");
}

}  // namespace

ComplianceClassifier ComplianceClassifier::Train(const std::vector<std::string>& columns,
                                                 const std::vector<std::vector<double>>& rows,
                                                 const std::vector<std::string>& labels,
                                                 const std::vector<double>& modulus_MPa,
                                                 const ComplianceClassifierOptions& options) {
  CheckColumns(columns);
  const int n = static_cast<int>(rows.size()), m = static_cast<int>(columns.size());
  if (n < 2) throw std::invalid_argument(fmt::format("ComplianceClassifier: {} training rows; need at least 2", n));
  if (static_cast<int>(labels.size()) != n || static_cast<int>(modulus_MPa.size()) != n) {
    throw std::invalid_argument(
        fmt::format("ComplianceClassifier: {} rows but {} labels and {} moduli", n, labels.size(), modulus_MPa.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(rows[i].size()) != m) {
      throw std::invalid_argument(
          fmt::format("ComplianceClassifier: row {} has {} values, expected {} (the columns)", i, rows[i].size(), m));
    }
    if (!(modulus_MPa[i] > 0) || !std::isfinite(modulus_MPa[i])) {
      throw std::invalid_argument(
          fmt::format("ComplianceClassifier: row {} ({}): modulus {} MPa must be a positive finite number", i,
                      labels[i], modulus_MPa[i]));
    }
    for (int j = 0; j < m; ++j)
      if (std::isinf(rows[i][j]))
        throw std::invalid_argument(
            fmt::format("ComplianceClassifier: row {} ({}): feature '{}' is {} (a feature is "
                        "a finite number, or NaN where it is missing)",
                        i, labels[i], columns[j], rows[i][j]));
  }
  if (!(options.ridge >= 0) || !std::isfinite(options.ridge))
    throw std::invalid_argument(
        fmt::format("ComplianceClassifier: ridge {} must be a finite number >= 0", options.ridge));
  // Some feature must have been measured: with every value missing the model would predict the mean modulus and
  // the first class for every press.
  bool any = false;
  for (int i = 0; i < n && !any; ++i)
    for (int j = 0; j < m && !any; ++j) any = std::isfinite(rows[i][j]);
  if (!any)
    throw std::invalid_argument(
        fmt::format("ComplianceClassifier: every feature of the {} training rows is missing "
                    "(empty or nan): nothing to train on",
                    n));
  ComplianceClassifier c;
  c.columns_ = columns;
  const std::set<std::string> distinct(labels.begin(), labels.end());
  c.classes_.assign(distinct.begin(), distinct.end());
  const int k = static_cast<int>(c.classes_.size());
  if (k < 2) throw std::invalid_argument("ComplianceClassifier: the training rows have fewer than 2 materials");
  std::vector<int> cls(n);
  for (int i = 0; i < n; ++i)
    cls[i] = static_cast<int>(std::lower_bound(c.classes_.begin(), c.classes_.end(), labels[i]) - c.classes_.begin());

  // Overall mean and deviation over the finite values; NaN then stands for the mean.
  c.mean_.assign(m, 0.0);
  c.scale_.assign(m, 0.0);
  std::vector<bool> usable(m, false);
  for (int j = 0; j < m; ++j) {
    double s = 0, s2 = 0;
    int cnt = 0;
    for (int i = 0; i < n; ++i) {
      const double v = rows[i][j];
      if (!std::isfinite(v)) continue;
      s += v;
      s2 += v * v;
      ++cnt;
    }
    if (cnt == 0) continue;
    c.mean_[j] = s / cnt;
    const double var = std::max(0.0, s2 / cnt - c.mean_[j] * c.mean_[j]);
    c.scale_[j] = std::sqrt(var);
    usable[j] = cnt >= 2 && c.scale_[j] > kTiny * std::max(1.0, std::abs(c.mean_[j]));
  }
  Eigen::MatrixXd X(n, m);  // imputed raw values
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) X(i, j) = std::isfinite(rows[i][j]) ? rows[i][j] : c.mean_[j];

  // Centroids, pooled within-class deviation, Fisher ratios.
  c.centroids_.assign(k, std::vector<double>(m, 0.0));
  std::vector<int> count(k, 0);
  for (int i = 0; i < n; ++i) {
    ++count[cls[i]];
    for (int j = 0; j < m; ++j) c.centroids_[cls[i]][j] += X(i, j);
  }
  for (int a = 0; a < k; ++a)
    for (int j = 0; j < m; ++j) c.centroids_[a][j] /= count[a];
  c.within_scale_.assign(m, 1.0);
  c.weights_.assign(m, 0.0);
  std::vector<double> fisher(m, 0.0);
  for (int j = 0; j < m; ++j) {
    if (!usable[j]) continue;
    double within = 0, between = 0;
    for (int i = 0; i < n; ++i) within += std::pow(X(i, j) - c.centroids_[cls[i]][j], 2);
    for (int a = 0; a < k; ++a) between += count[a] * std::pow(c.centroids_[a][j] - c.mean_[j], 2);
    within /= std::max(1, n - k);
    between /= std::max(1, k - 1);
    // A feature that is exactly constant within classes would get infinite weight; floor its deviation at 1e-3 of
    // the overall deviation.
    c.within_scale_[j] = std::max(std::sqrt(within), 1e-3 * c.scale_[j]);
    fisher[j] = between / (c.within_scale_[j] * c.within_scale_[j]);
  }
  const double fmax = *std::max_element(fisher.begin(), fisher.end());
  for (int j = 0; j < m; ++j) {
    if (!usable[j]) continue;
    c.weights_[j] = options.fisher_weights ? (fmax > 0 ? fisher[j] / fmax : 0.0) : 1.0;
  }

  // Ridge regression of ln(modulus) on the standardized features.
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n, m);
  for (int j = 0; j < m; ++j) {
    if (!usable[j]) continue;
    Z.col(j) = (X.col(j).array() - c.mean_[j]) / c.scale_[j];
  }
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y[i] = std::log(modulus_MPa[i]);
  c.intercept_ = y.mean();
  Eigen::MatrixXd A = Z.transpose() * Z + options.ridge * n * Eigen::MatrixXd::Identity(m, m);
  const Eigen::VectorXd beta = A.ldlt().solve(Z.transpose() * (y.array() - c.intercept_).matrix());
  c.beta_.assign(beta.data(), beta.data() + m);
  for (int j = 0; j < m; ++j)
    if (!usable[j]) c.beta_[j] = 0.0;
  return c;
}

CompliancePrediction ComplianceClassifier::Predict(const std::vector<double>& x) const {
  const int m = static_cast<int>(columns_.size());
  if (static_cast<int>(x.size()) != m) {
    throw std::invalid_argument(
        fmt::format("ComplianceClassifier::Predict: {} values given, expected {} (columns())", x.size(), m));
  }
  CompliancePrediction p;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < classes_.size(); ++a) {
    double d2 = 0;
    for (int j = 0; j < m; ++j) {
      if (weights_[j] == 0) continue;
      const double v = std::isfinite(x[j]) ? x[j] : mean_[j];
      d2 += weights_[j] * std::pow((v - centroids_[a][j]) / within_scale_[j], 2);
    }
    if (d2 < best) {
      best = d2;
      p.material = classes_[a];
    }
  }
  p.distance = std::sqrt(best);
  p.log_modulus = intercept_;
  for (int j = 0; j < m; ++j) {
    if (beta_[j] == 0 || !std::isfinite(x[j])) continue;  // NaN -> the mean -> 0 after standardizing
    p.log_modulus += beta_[j] * (x[j] - mean_[j]) / scale_[j];
  }
  p.modulus_MPa = std::exp(p.log_modulus);
  return p;
}

nlohmann::json ComplianceClassifier::ToJson() const {
  nlohmann::json j;
  j["model"] = "palpate.compliance_classifier";
  j["version"] = 1;
  j["columns"] = columns_;
  j["mean"] = mean_;
  j["scale"] = scale_;
  j["within_scale"] = within_scale_;
  j["weights"] = weights_;
  j["classes"] = classes_;
  j["centroids"] = centroids_;
  j["regression"] = {{"target", "ln(modulus_MPa)"}, {"intercept", intercept_}, {"coefficients", beta_}};
  return j;
}

ComplianceClassifier ComplianceClassifier::FromJson(const nlohmann::json& j) {
  auto field = [&](const nlohmann::json& o, const char* name) -> const nlohmann::json& {
    if (!o.contains(name)) {
      throw std::runtime_error(fmt::format("ComplianceClassifier JSON: missing field '{}'", name));
    }
    return o.at(name);
  };
  ComplianceClassifier c;
  try {
    c.columns_ = field(j, "columns").get<std::vector<std::string>>();
    c.mean_ = field(j, "mean").get<std::vector<double>>();
    c.scale_ = field(j, "scale").get<std::vector<double>>();
    c.within_scale_ = field(j, "within_scale").get<std::vector<double>>();
    c.weights_ = field(j, "weights").get<std::vector<double>>();
    c.classes_ = field(j, "classes").get<std::vector<std::string>>();
    c.centroids_ = field(j, "centroids").get<std::vector<std::vector<double>>>();
    const auto& r = field(j, "regression");
    c.intercept_ = field(r, "intercept").get<double>();
    c.beta_ = field(r, "coefficients").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("ComplianceClassifier JSON: malformed field: {}", e.what()));
  }
  const std::size_t m = c.columns_.size();
  bool ok = c.mean_.size() == m && c.scale_.size() == m && c.within_scale_.size() == m && c.weights_.size() == m &&
            c.beta_.size() == m && c.centroids_.size() == c.classes_.size();
  for (const auto& cen : c.centroids_) ok = ok && cen.size() == m;
  if (!ok) {
    throw std::runtime_error(fmt::format(
        "ComplianceClassifier JSON: the arrays do not match the {} columns / {} classes", m, c.classes_.size()));
  }
  try {
    CheckColumns(c.columns_);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("ComplianceClassifier JSON: {}", e.what()));
  }
  return c;
}

void ComplianceClassifier::Save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("ComplianceClassifier::Save: cannot write '{}'", path));
  out << ToJson().dump(2) << "\n";
  if (!out) throw std::runtime_error(fmt::format("ComplianceClassifier::Save: writing '{}' failed", path));
}

ComplianceClassifier ComplianceClassifier::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("ComplianceClassifier::Load: cannot read '{}'", path));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("ComplianceClassifier::Load: '{}' is not JSON: {}", path, e.what()));
  }
  try {
    return FromJson(j);
  } catch (const std::runtime_error& e) { throw std::runtime_error(fmt::format("{}: {}", path, e.what())); }
}

}  // namespace palpate
