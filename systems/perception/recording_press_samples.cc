#include "systems/perception/recording_press_samples.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/common/text_parse.h"

namespace palpate {
namespace {

int ExtraColumn(const BioTacRecording& rec, const char* name) {
  for (std::size_t j = 0; j < rec.extra_columns.size(); ++j)
    if (rec.extra_columns[j] == name) return static_cast<int>(j);
  return -1;
}

// A trace column of a recording, read whole and finite ("0x10", "1.5abc", "inf" refused). Line numbers are
// 1-based and line 1 is the header.
double ExtraNumber(const BioTacRecording& rec, int row, int column) {
  try {
    return ParseDouble(rec.extra(row, column),
                       fmt::format("{}: line {}: column '{}'", rec.source, row + 2, rec.extra_columns[column]));
  } catch (const ParseError& e) { throw std::runtime_error(e.what()); }
}

}  // namespace

std::vector<PressSample> PressSamplesFromRecording(const BioTacRecording& rec, bool use_trace_columns) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const int c_force = use_trace_columns ? ExtraColumn(rec, "F_est_Pz") : -1;
  const int c_indent = use_trace_columns ? ExtraColumn(rec, "indentation_encoder_mm") : -1;
  const int c_phase = use_trace_columns ? ExtraColumn(rec, "phase") : -1;
  std::vector<PressSample> out;
  out.reserve(rec.rows.size());
  for (int i = 0; i < rec.size(); ++i) {
    const BioTacRecordingRow& r = rec.rows[i];
    PressSample s;
    s.t = r.t;
    s.pdc = r.pdc;
    s.E = r.E;
    s.force_normal_est_N = c_force >= 0 ? ExtraNumber(rec, i, c_force) : kNaN;
    s.indentation_m = c_indent >= 0 ? 1e-3 * ExtraNumber(rec, i, c_indent) : kNaN;
    s.phase = c_phase >= 0 ? static_cast<int>(std::lround(ExtraNumber(rec, i, c_phase))) : -1;
    out.push_back(s);
  }
  return out;
}

double TargetForceFromTrace(const BioTacRecording& rec) {
  const int c = ExtraColumn(rec, "F_des_Pz");
  double target = std::numeric_limits<double>::quiet_NaN();
  if (c < 0) return target;
  for (int i = 0; i < rec.size(); ++i) {
    const double v = ExtraNumber(rec, i, c);
    if (v > 0 && !(v <= target)) target = v;
  }
  return target;
}

}  // namespace palpate
