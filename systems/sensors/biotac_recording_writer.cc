#include "systems/sensors/biotac_recording_writer.h"

#include <stdexcept>

#include <fmt/format.h>
#include <zlib.h>

namespace palpate {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Shortest text that reads back to the same double.
void Append(std::string* line, double v) { fmt::format_to(std::back_inserter(*line), "{}", v); }

}  // namespace

BioTacRecordingWriter::BioTacRecordingWriter(const std::string& path, bool with_force_ref,
                                             std::vector<std::string> extra_columns)
    : path_(path), with_force_ref_(with_force_ref), extra_columns_(std::move(extra_columns)) {
  // "T" asks zlib for transparent (uncompressed) writing, so plain and gzip files share one code path.
  const char* mode = EndsWith(path, ".gz") ? "wb6" : "wbT";
  gzFile f = gzopen(path.c_str(), mode);
  if (f == nullptr) throw std::runtime_error(fmt::format("recording '{}': cannot open it for writing", path));
  file_ = f;
  line_.reserve(512);
  for (const auto& name : BioTacRecording::RequiredColumns()) {
    if (!line_.empty()) line_ += ',';
    line_ += name;
  }
  if (with_force_ref_) line_ += ",Fx_ref,Fy_ref,Fz_ref";
  for (const auto& name : extra_columns_) line_ += "," + name;
  line_ += '\n';
  Put(line_);
}

BioTacRecordingWriter::~BioTacRecordingWriter() {
  if (file_ != nullptr) gzclose(static_cast<gzFile>(file_));
}

void BioTacRecordingWriter::Put(const std::string& text) {
  if (file_ == nullptr) throw std::runtime_error(fmt::format("recording '{}': writer already closed", path_));
  const int n = gzwrite(static_cast<gzFile>(file_), text.data(), static_cast<unsigned>(text.size()));
  if (n != static_cast<int>(text.size())) {
    int err = 0;
    const char* msg = gzerror(static_cast<gzFile>(file_), &err);
    throw std::runtime_error(fmt::format("recording '{}': write failed: {}", path_, msg ? msg : "unknown error"));
  }
}

void BioTacRecordingWriter::WriteRow(const BioTacRecordingRow& row, const std::vector<std::string>* extra_values) {
  const std::size_t n_extra = extra_values ? extra_values->size() : 0;
  if (n_extra != extra_columns_.size()) {
    throw std::invalid_argument(fmt::format("recording '{}': row {} has {} extra values for {} extra columns", path_,
                                            rows_ + 1, n_extra, extra_columns_.size()));
  }
  line_.clear();
  Append(&line_, row.t);
  for (double e : row.E) {
    line_ += ',';
    Append(&line_, e);
  }
  for (double v : {row.pdc, row.pac, row.tdc, row.tac}) {
    line_ += ',';
    Append(&line_, v);
  }
  if (with_force_ref_) {
    for (int k = 0; k < 3; ++k) {
      line_ += ',';
      Append(&line_, row.F_ref[k]);
    }
  }
  for (std::size_t k = 0; k < n_extra; ++k) {
    line_ += ',';
    line_ += (*extra_values)[k];
  }
  line_ += '\n';
  Put(line_);
  ++rows_;
}

void BioTacRecordingWriter::Close() {
  if (file_ == nullptr) return;
  const int rc = gzclose(static_cast<gzFile>(file_));
  file_ = nullptr;
  if (rc != Z_OK) throw std::runtime_error(fmt::format("recording '{}': closing failed (zlib code {})", path_, rc));
}

}  // namespace palpate
