#pragma once
// BioTac recordings as CSV (plain or gzip): the columns of shared/data/recordings (penn-bolt) plus optional
// reference forces.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "systems/sensors/biotac_frame.h"

namespace palpate {

/// One row of a recording: time, the 23 channels as counts, and the reference force if the file has one.
struct BioTacRecordingRow {
  static constexpr int kNumElectrodes = BioTacFrame::kNumElectrodes;
  double t = 0.0;                                     ///< s
  std::array<double, kNumElectrodes> E{};             ///< E1..E19 (counts)
  double pdc = 0.0, pac = 0.0, tdc = 0.0, tac = 0.0;  ///< counts
  /// Reference force (N, sensor frame B; the force the fingertip applies to the object, as ForceEstimate's F).
  /// NaN when the recording has no Fx_ref/Fy_ref/Fz_ref columns.
  Eigen::Vector3d F_ref = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  /// A row from a frame; PAC is the frame's first PAC sample (as in penn-bolt, where PAC is kept at 100 Hz).
  static BioTacRecordingRow FromFrame(const BioTacFrame& frame);
};

/// A whole recording in memory. CSV columns (any order on reading, this order on writing):
///   t_s, E1..E19, PDC, PAC, TDC, TAC [, Fx_ref, Fy_ref, Fz_ref] [, extra columns...]
/// Extra columns are kept verbatim as text and written back after the known ones.
/// Reading refuses a malformed file with std::runtime_error naming file, line and column (1-based) for: a missing
/// or duplicated column, a missing or surplus value, a value that is not wholly a finite decimal number ("0x10",
/// "1.5abc", "inf"; spaces around a value are allowed), a count outside 0..4095, and a time that does not
/// increase. Gzip files (zlib; concatenated members are one file) are read through; bytes after the last gzip
/// member are refused naming the file. Others are plain text.
class BioTacRecording {
 public:
  std::vector<BioTacRecordingRow> rows;
  bool has_force_ref = false;
  std::vector<std::string> extra_columns;  ///< names, in file order
  std::vector<std::string> extra_values;   ///< rows.size() x extra_columns.size(), row-major, verbatim text
  std::string source;                      ///< the path it was read from, for messages

  int size() const { return static_cast<int>(rows.size()); }
  const std::string& extra(int row, int column) const {
    return extra_values[static_cast<std::size_t>(row) * extra_columns.size() + column];
  }

  static BioTacRecording Read(const std::string& path);
  /// Writes through BioTacRecordingWriter (gzip if path ends in .gz).
  void Write(const std::string& path) const;

  /// The names of the 23 required columns, in the written order.
  static const std::vector<std::string>& RequiredColumns();
};

}  // namespace palpate
