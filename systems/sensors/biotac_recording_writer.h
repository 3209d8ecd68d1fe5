#pragma once
// Streams a BioTac recording to CSV row by row (plain or gzip).

#include <string>
#include <vector>

#include "systems/sensors/biotac_recording.h"

namespace palpate {

/// Writes the CSV format of BioTacRecording one row at a time, so long runs never sit in memory. A path ending in
/// .gz is gzip-compressed through zlib. The header is written by the constructor; Close() (or the destructor)
/// flushes. Errors (cannot open, write failed) throw std::runtime_error naming the file.
class BioTacRecordingWriter {
 public:
  BioTacRecordingWriter(const std::string& path, bool with_force_ref, std::vector<std::string> extra_columns = {});
  ~BioTacRecordingWriter();
  BioTacRecordingWriter(const BioTacRecordingWriter&) = delete;
  BioTacRecordingWriter& operator=(const BioTacRecordingWriter&) = delete;

  /// extra_values must hold one text per extra column (nullptr when there are none).
  void WriteRow(const BioTacRecordingRow& row, const std::vector<std::string>* extra_values = nullptr);
  void Close();
  int rows_written() const { return rows_; }

 private:
  void Put(const std::string& text);

  std::string path_;
  bool with_force_ref_;
  std::vector<std::string> extra_columns_;
  void* file_ = nullptr;  // gzFile, kept out of the header
  std::string line_;
  int rows_ = 0;
};

}  // namespace palpate
