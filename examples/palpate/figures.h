#pragma once
// The experiment's results table and figures (gnuplot, from the presses' trace.csv files).

#include <string>
#include <vector>

#include "diagrams/press.h"

namespace palpate {

/// DIR/results.md (a Markdown table with the paper's findings checked) and DIR/results.csv.
void WriteResultsTable(const std::string& dir, const std::vector<PressSummary>& presses,
                       const std::vector<std::string>& errors);
/// Figures 5-11 of the paper as DIR/fig05_*.png .. fig11_*.png, drawn by gnuplot from DIR/<material>/trace.csv.
/// Returns how many were drawn; prints why if gnuplot is missing or fails (the table stays valid).
int DrawFigures(const std::string& dir, const std::vector<std::string>& materials);

}  // namespace palpate
