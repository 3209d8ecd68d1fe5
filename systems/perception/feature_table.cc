#include "systems/perception/feature_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/common/text_parse.h"
#include "systems/perception/press_features.h"

namespace palpate {
namespace {

// A feature cell: empty or "nan" mean missing (NaN); anything else must be a whole finite number.
double ParseFeature(const std::string& text, const std::string& what) {
  if (text.empty() || text == "nan") return std::numeric_limits<double>::quiet_NaN();
  return ParseDouble(text, what);
}

}  // namespace

int FeatureTable::Column(const std::string& name) const {
  for (std::size_t j = 0; j < columns.size(); ++j)
    if (columns[j] == name) return static_cast<int>(j);
  return -1;
}

std::vector<double> FeatureTable::ColumnValues(const std::string& name) const {
  const int j = Column(name);
  if (j < 0) throw std::invalid_argument(fmt::format("{}: no feature column '{}'", source, name));
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[j]);
  return v;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

FeatureTable ReadFeatureTable(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) {
    throw std::runtime_error(
        fmt::format("{}: cannot open the file (expected DIR/results.csv written by `palpate "
                    "sweep`)",
                    csv_path));
  }
  FeatureTable t;
  t.source = csv_path;
  t.columns = PressFeatures::Names();
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(fmt::format("{}: line 1: the file is empty", csv_path));
  const std::vector<std::string> header = SplitCsvLine(line);
  auto find = [&](const std::string& name) {
    for (std::size_t j = 0; j < header.size(); ++j)
      if (header[j] == name) return static_cast<int>(j);
    return -1;
  };
  auto require = [&](const std::string& name) {
    const int j = find(name);
    if (j < 0) {
      throw std::runtime_error(
          fmt::format("{}: line 1: required column '{}' is missing from the header", csv_path, name));
    }
    return j;
  };
  const int c_material = require("material"), c_modulus = require("modulus_MPa"), c_status = find("status");
  const int c_object = find("object");
  std::vector<int> c_feat;
  for (const auto& name : t.columns) c_feat.push_back(require(name));
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != header.size()) {
      throw std::runtime_error(
          fmt::format("{}: line {}: {} fields, the header has {}", csv_path, line_no, f.size(), header.size()));
    }
    if (c_status >= 0 && f[c_status] != "ok") continue;
    auto where = [&](const std::string& column) {
      return fmt::format("{}: line {}: column '{}'", csv_path, line_no, column);
    };
    double modulus = 0;
    std::vector<double> values;
    try {
      modulus = ParseDouble(f[c_modulus], where("modulus_MPa"), ValueRange::Positive());
      for (std::size_t k = 0; k < c_feat.size(); ++k) values.push_back(ParseFeature(f[c_feat[k]], where(t.columns[k])));
    } catch (const ParseError& e) { throw std::runtime_error(e.what()); }
    if (std::none_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); }))
      throw std::runtime_error(
          fmt::format("{}: line {}: every feature column is empty or nan (a press with status "
                      "ok has measured features)",
                      csv_path, line_no));
    t.rows.push_back(std::move(values));
    t.material.push_back(f[c_material].empty() ? fmt::format("E={}MPa", modulus) : f[c_material]);
    t.modulus_MPa.push_back(modulus);
    t.object.push_back(c_object >= 0 && !f[c_object].empty() ? f[c_object] : "slab");
    t.line.push_back(line_no);
  }
  return t;
}

std::string ObjectShape(const std::string& object) { return object.substr(0, object.find(':')); }

}  // namespace palpate
