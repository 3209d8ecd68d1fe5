#pragma once
// The files of a sweep (diagrams/sweep.h) as tables: results.csv and failures.csv read back (quoted fields, rows cut
// short by a crash dropped), CSV lines written, files replaced atomically, and trace.csv read back into TraceRows.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagrams/exploration_trace.h"

namespace palpate {

/// A CSV file read back: header and rows (fields unquoted). Rows with another number of fields than the header
/// (the last line of a file being appended when the process died) are left out.
struct SweepTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;                     ///< the file's line number (1-based) of each row, for messages
  int Column(const std::string& name) const;  ///< -1 if absent
};
SweepTable ReadSweepTable(const std::string& csv_path);

/// One CSV line (with its newline); fields with commas, quotes or newlines are quoted.
std::string CsvLine(const std::vector<std::string>& fields);
/// The fields of one CSV line (the inverse of CsvLine).
std::vector<std::string> ParseCsvLine(const std::string& line);

/// Writes text to path through a temporary file and a rename, so a reader or a crash never sees half a file.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);
/// Parses a JSON file; throws std::runtime_error naming the file.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// TraceRows from a trace.csv written by ExplorationTrace (the columns it writes, at their written precision; the
/// fields it does not write stay zero, frame.sequence counts rows from 1). A last line cut short is left out.
std::vector<TraceRow> ReadTraceCsv(const std::string& path);

}  // namespace palpate
