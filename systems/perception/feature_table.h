#pragma once
// The table of press features a sweep writes (DIR/results.csv of `palpate sweep`), read for training and testing.

#include <string>
#include <vector>

namespace palpate {

/// Rows of results.csv: each press's label (material), its modulus (ground truth: for scoring, never a feature)
/// and its PressFeatures::Names() columns, in that order.
struct FeatureTable {
  std::string source;                     ///< the path read
  std::vector<std::string> columns;       ///< PressFeatures::Names()
  std::vector<std::vector<double>> rows;  ///< values (NaN allowed: "nan" or empty)
  std::vector<std::string> material;      ///< "material", or "E=<modulus>MPa" where it is empty
  std::vector<double> modulus_MPa;
  std::vector<std::string> object;  ///< "object" (slab, sphere:R, ...), or "slab" where the file has none
  std::vector<int> line;            ///< 1-based line of each row in the file

  int size() const { return static_cast<int>(rows.size()); }
  /// Index of a feature column; -1 if absent.
  int Column(const std::string& name) const;
  /// The values of one feature column.
  std::vector<double> ColumnValues(const std::string& name) const;
};

/// Reads a results.csv. Columns `material`, `modulus_MPa` and every PressFeatures::Names() column are required (any
/// order, other columns ignored; `object` is read if present); with a `status` column only rows with status "ok" are read. Throws
/// std::runtime_error naming the file (and line and column) for: a missing file, a missing column, a row with
/// another number of fields than the header, a value that is not a whole finite number (empty and "nan" mean a
/// missing feature; "inf", "0x10" and "1.5abc" are refused), a row whose features are all missing, or a modulus
/// that is not a finite number > 0.
FeatureTable ReadFeatureTable(const std::string& csv_path);

/// The kind of an object string: "sphere" of "sphere:20", "slab" of "slab" (what `palpate classify --label shape`
/// trains on).
std::string ObjectShape(const std::string& object);

/// Splits one CSV line (RFC 4180 quotes: "a,b" and "" inside quotes).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace palpate
