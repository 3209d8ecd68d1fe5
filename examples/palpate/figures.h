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

/// One press's figure, DIR/press.png (gnuplot, from DIR/trace.csv): the estimated, true and desired normal force,
/// the encoders' and the object's indentation, and PDC, against time. Returns "" on success, else what went wrong
/// (gnuplot missing or failing; DIR/press.gp is the script).
std::string DrawPressFigure(const std::string& dir, const std::string& title);
/// text as a gnuplot single-quoted string: '...' with each ' doubled (gnuplot substitutes nothing inside single
/// quotes, backquotes included). Control characters (a line break ends a gnuplot command) become spaces: the
/// texts are titles and labels, the script's file names are the program's own.
std::string GnuplotString(const std::string& text);
/// Runs `gnuplot SCRIPT` in the folder dir (SCRIPT a file name in dir; the script names its data and outputs
/// relative to dir, so no path of the user's is ever part of the script's text), without a shell. Returns "" on
/// success, else what went wrong, naming gnuplot (not installed, its exit status and what it printed).
std::string RunGnuplot(const std::string& dir, const std::string& script);

}  // namespace palpate
