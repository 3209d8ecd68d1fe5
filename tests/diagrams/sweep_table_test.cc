// The sweep's tables (diagrams/sweep_table.h): trace.csv read back by column name with every cell checked, whatever
// order the columns are in; CSV lines round-tripped.
#include "diagrams/sweep_table.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

namespace palpate {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> TraceColumns() { return ParseCsvLine(ExplorationTrace::CsvHeader()); }

// A distinct value for every column: electrode-like columns get counts, the rest a number tied to the name.
std::string ValueOf(const std::string& name, int row) {
  static const std::map<std::string, int> counts = [] {
    std::map<std::string, int> m;
    for (int i = 1; i <= 19; ++i) m[fmt::format("E{}", i)] = 3000 + 10 * i;
    m["PDC"] = 2100, m["PAC"] = 2050, m["TDC"] = 2400, m["TAC"] = 2010;
    return m;
  }();
  const auto it = counts.find(name);
  if (it != counts.end()) return fmt::format("{}", it->second + row);
  const auto cols = TraceColumns();
  const int k = static_cast<int>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  return fmt::format("{}", 0.25 * k + 0.001 * row);
}

// Writes a trace with the given columns in the given order and `rows` rows.
std::string WriteTrace(const std::string& name, const std::vector<std::string>& columns, int rows = 3,
                       const std::map<std::pair<int, std::string>, std::string>& overrides = {}) {
  const std::string path = testing::TempDir() + "/sweep_table_test_" + std::to_string(::getpid()) + "_" + name + ".csv";
  std::ofstream out(path);
  out << CsvLine(columns);
  for (int r = 0; r < rows; ++r) {
    std::vector<std::string> v;
    for (const auto& c : columns) {
      const auto it = overrides.find({r, c});
      v.push_back(it != overrides.end() ? it->second : ValueOf(c, r));
    }
    out << CsvLine(v);
  }
  return path;
}

double Expected(const std::string& name, int row) { return std::stod(ValueOf(name, row)); }

void ExpectRowsRead(const std::vector<TraceRow>& rows, int n) {
  ASSERT_EQ(static_cast<int>(rows.size()), n);
  for (int r = 0; r < n; ++r) {
    const TraceRow& x = rows[r];
    EXPECT_DOUBLE_EQ(x.t, Expected("t_s", r));
    for (int i = 0; i < 19; ++i) EXPECT_EQ(x.frame.electrodes[i], Expected(fmt::format("E{}", i + 1), r));
    EXPECT_EQ(x.frame.pdc, Expected("PDC", r));
    EXPECT_EQ(x.frame.tac, Expected("TAC", r));
    for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(x.q[i], Expected(fmt::format("q{}", i + 1), r)) << "q" << i + 1;
    EXPECT_DOUBLE_EQ(x.F_ref_B.x(), Expected("Fx_ref", r));
    EXPECT_DOUBLE_EQ(x.F_ref_B.y(), Expected("Fy_ref", r));
    EXPECT_DOUBLE_EQ(x.F_ref_B.z(), Expected("Fz_ref", r));
    EXPECT_DOUBLE_EQ(x.F_est_P.z(), Expected("F_est_Pz", r));
    EXPECT_DOUBLE_EQ(x.F_est_B.y(), Expected("F_est_By", r));
    EXPECT_DOUBLE_EQ(x.p_WP_encoders.z(), Expected("facet_z", r));
    EXPECT_DOUBLE_EQ(x.z_P_encoders.y(), Expected("facet_ny", r));
    EXPECT_DOUBLE_EQ(x.indentation_encoder, Expected("indentation_encoder_mm", r) * 1e-3);
  }
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadTraceCsv(path);
  } catch (const std::exception& e) { return e.what(); }
  return "";
}

TEST(SweepTableTest, TraceInWrittenOrderIsReadBack) {
  ExpectRowsRead(ReadTraceCsv(WriteTrace("written_order", TraceColumns())), 3);
}

TEST(SweepTableTest, EveryColumnIsFoundByNameWhateverItsPosition) {
  // q1..q7 reversed, Fy_ref moved to the end, the facet group split: each value still lands in its own field (an
  // offset from q1 or Fx_ref would read past the row or into a neighbour).
  auto cols = TraceColumns();
  std::reverse(std::find(cols.begin(), cols.end(), "q1"), cols.end());
  cols.erase(std::find(cols.begin(), cols.end(), "Fy_ref"));
  cols.push_back("Fy_ref");
  cols.erase(std::find(cols.begin(), cols.end(), "facet_y"));
  cols.insert(cols.begin(), "facet_y");
  ExpectRowsRead(ReadTraceCsv(WriteTrace("reordered", cols)), 3);
  // q1 alone at the end (q2..q7 were read past the end of the row).
  cols = TraceColumns();
  cols.erase(std::find(cols.begin(), cols.end(), "q1"));
  cols.push_back("q1");
  std::rotate(cols.begin(), std::find(cols.begin(), cols.end(), "q2"), cols.end());
  ExpectRowsRead(ReadTraceCsv(WriteTrace("q1_last", cols)), 3);
}

TEST(SweepTableTest, AMissingOrDuplicatedColumnIsRefusedByName) {
  auto cols = TraceColumns();
  cols.erase(std::find(cols.begin(), cols.end(), "facet_ny"));
  const std::string missing = WriteTrace("missing", cols);
  EXPECT_EQ(ErrorOf(missing), missing + ":1: no column 'facet_ny'");
  cols = TraceColumns();
  *std::find(cols.begin(), cols.end(), "q3") = "q2";
  EXPECT_NE(ErrorOf(WriteTrace("twice", cols)).find("column 'q2' appears twice"), std::string::npos);
}

TEST(SweepTableTest, CellsAreCheckedAndErrorsNameFileLineAndColumn) {
  const auto cols = TraceColumns();
  const int e5 = static_cast<int>(std::find(cols.begin(), cols.end(), "E5") - cols.begin()) + 1;
  // 1e17 counts do not fit a 16-bit reading (its conversion to uint16_t was undefined).
  std::string p = WriteTrace("huge", cols, 3, {{{1, "E5"}, "1e17"}});
  std::string e = ErrorOf(p);
  EXPECT_NE(e.find(fmt::format("{}:3: column {}: E5: '1e17'", p, e5)), std::string::npos) << e;
  p = WriteTrace("too_many", cols, 3, {{{0, "PDC"}, "70000"}});
  EXPECT_NE(ErrorOf(p).find(":2: column"), std::string::npos);
  EXPECT_NE(ErrorOf(p).find("PDC: 70000 is out of range"), std::string::npos) << ErrorOf(p);
  for (const std::string bad : {"-3", "0x10", "12.5", "", "nan"}) {
    p = WriteTrace("bad_count", cols, 2, {{{1, "TDC"}, bad}});
    EXPECT_NE(ErrorOf(p).find(":3: column"), std::string::npos) << bad << ": " << ErrorOf(p);
  }
  for (const std::string bad : {"inf", "nan", "1.5x", "0x10", " 2"}) {
    p = WriteTrace("bad_number", cols, 2, {{{0, "q4"}, bad}});
    e = ErrorOf(p);
    EXPECT_NE(e.find(":2: column"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("q4: '" + bad + "'"), std::string::npos) << bad << ": " << e;
  }
}

TEST(SweepTableTest, OnlyALastLineCutShortIsLeftOut) {
  const std::string p = WriteTrace("cut", TraceColumns(), 3);
  {
    std::ofstream out(p, std::ios::app);
    out << "1.5,3000,30";  // the press died while writing this row
  }
  ExpectRowsRead(ReadTraceCsv(p), 3);
  // A short row in the middle is damage, not a crash: refused.
  std::string text;
  {
    std::ifstream in(p);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      if (++n == 3) line = line.substr(0, line.rfind(','));
      if (n <= 4) text += line + "\n";
    }
  }
  std::ofstream(p) << text;
  const std::size_t n = TraceColumns().size();
  EXPECT_NE(ErrorOf(p).find(fmt::format("{}:3: {} fields, the header has {}", p, n - 1, n)), std::string::npos)
      << ErrorOf(p);
}

TEST(SweepTableTest, CsvLinesRoundTrip) {
  const std::vector<std::string> fields = {"a", "b,c", "say \"hi\"", "", "x"};
  std::string line = CsvLine(fields);
  line.pop_back();
  EXPECT_EQ(ParseCsvLine(line), fields);
}

}  // namespace
}  // namespace palpate
