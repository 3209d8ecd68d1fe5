#include "systems/sensors/biotac_recording.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <zlib.h>

#include "systems/common/text_parse.h"
#include "systems/sensors/biotac_recording_writer.h"

namespace palpate {
namespace {

constexpr int kNumRequired = 1 + 19 + 4;  // t_s, E1..E19, PDC, PAC, TDC, TAC

// Reads lines from a gzip or plain file (gzread passes plain files through unchanged).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    file_ = gzopen(path.c_str(), "rb");
    if (file_ == nullptr) {
      throw std::runtime_error(
          fmt::format("recording '{}': cannot open it for reading ({})", path, std::strerror(errno)));
    }
    gzbuffer(file_, 1 << 16);
  }
  ~LineReader() { gzclose(file_); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // The next line without its end-of-line characters; false at the end of the file.
  bool Next(std::string* line) {
    line->clear();
    char buf[4096];
    bool got = false;
    while (gzgets(file_, buf, sizeof(buf)) != nullptr) {
      got = true;
      line->append(buf);
      if (!line->empty() && line->back() == '\n') break;
    }
    if (!got) {
      int err = 0;
      const char* msg = gzerror(file_, &err);
      if (err != Z_OK) {  // Z_BUF_ERROR: the gzip stream ended early (truncated file)
        throw std::runtime_error(
            fmt::format("recording '{}', line {}, column 1: read error after this line: {}", path_, line_no_ + 1, msg));
      }
      return false;
    }
    ++line_no_;
    while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
    return true;
  }
  int line_no() const { return line_no_; }

 private:
  std::string path_;
  gzFile file_;
  int line_no_ = 0;
};

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return s.substr(b, e - b);
}

void Split(const std::string& line, std::vector<std::string>* fields) {
  fields->clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields->push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

// A gzip file must end where its last gzip member ends: bytes after it (a file appended to, or two files glued
// together) are refused, where zlib's gzread would ignore them. Plain files are left alone.
void CheckGzipEnd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // LineReader reports it
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 2 || static_cast<unsigned char>(data[0]) != 0x1f || static_cast<unsigned char>(data[1]) != 0x8b)
    return;
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw std::runtime_error(fmt::format("recording '{}': zlib", path));
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  unsigned char out[1 << 15];
  int ret = Z_OK;
  while (true) {
    z.next_out = out;
    z.avail_out = sizeof(out);
    ret = inflate(&z, Z_NO_FLUSH);
    if (ret == Z_STREAM_END) {
      // Another member may follow (a concatenated gzip file is one stream of its members).
      if (z.avail_in >= 2 && z.next_in[0] == 0x1f && z.next_in[1] == 0x8b) {
        inflateReset(&z);
        continue;
      }
      break;
    }
    if (ret != Z_OK) break;  // damaged or truncated: LineReader reports it with its line
  }
  const std::size_t left = z.avail_in;
  const std::size_t at = data.size() - left;
  inflateEnd(&z);
  if (ret == Z_STREAM_END && left > 0) {
    throw std::runtime_error(
        fmt::format("recording '{}': {} byte{} after the end of the gzip stream (at byte {} of "
                    "{}): the file is not one gzip file",
                    path, left, left == 1 ? "" : "s", at, data.size()));
  }
}

}  // namespace

BioTacRecordingRow BioTacRecordingRow::FromFrame(const BioTacFrame& frame) {
  BioTacRecordingRow row;
  row.t = frame.t;
  for (int i = 0; i < kNumElectrodes; ++i) row.E[i] = frame.electrodes[i];
  row.pdc = frame.pdc;
  row.pac = frame.pac[0];
  row.tdc = frame.tdc;
  row.tac = frame.tac;
  return row;
}

const std::vector<std::string>& BioTacRecording::RequiredColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"t_s"};
    for (int k = 1; k <= 19; ++k) n.push_back(fmt::format("E{}", k));
    for (const char* c : {"PDC", "PAC", "TDC", "TAC"}) n.emplace_back(c);
    return n;
  }();
  return names;
}

BioTacRecording BioTacRecording::Read(const std::string& path) {
  CheckGzipEnd(path);
  LineReader reader(path);
  BioTacRecording rec;
  rec.source = path;
  std::string line;
  std::vector<std::string> fields;
  const auto fail = [&](int line_no, int column, const std::string& what) {
    return std::runtime_error(fmt::format("recording '{}', line {}, column {}: {}", path, line_no, column, what));
  };

  // Header: map every name to its column; unknown names are extras.
  if (!reader.Next(&line)) {
    throw fail(1, 1, "empty file; expected a header line with t_s, E1..E19, PDC, PAC, TDC, TAC");
  }
  if (line.size() >= 3 && static_cast<unsigned char>(line[0]) == 0xEF) line.erase(0, 3);  // UTF-8 BOM
  Split(line, &fields);
  const int n_columns = static_cast<int>(fields.size());
  std::map<std::string, int> column_of;
  for (int c = 0; c < n_columns; ++c) {
    if (fields[c].empty()) throw fail(1, c + 1, "empty column name in the header");
    if (!column_of.emplace(fields[c], c).second) {
      throw fail(1, c + 1,
                 fmt::format("column '{}' appears twice (first at column {})", fields[c], column_of[fields[c]] + 1));
    }
  }
  std::array<int, kNumRequired> required_col{};
  for (int k = 0; k < kNumRequired; ++k) {
    const std::string& name = RequiredColumns()[k];
    const auto it = column_of.find(name);
    if (it == column_of.end()) {
      throw fail(1, n_columns + 1,
                 fmt::format("missing column '{}' (the header must name t_s, E1..E19, PDC, PAC, TDC, TAC)", name));
    }
    required_col[k] = it->second;
  }
  std::array<int, 3> force_col{-1, -1, -1};
  const char* force_names[3] = {"Fx_ref", "Fy_ref", "Fz_ref"};
  int n_force = 0;
  for (int k = 0; k < 3; ++k) {
    const auto it = column_of.find(force_names[k]);
    if (it != column_of.end()) {
      force_col[k] = it->second;
      ++n_force;
    }
  }
  if (n_force != 0 && n_force != 3) {
    for (int k = 0; k < 3; ++k) {
      if (force_col[k] < 0) {
        throw fail(
            1, n_columns + 1,
            fmt::format("missing column '{}': reference forces need all of Fx_ref, Fy_ref, Fz_ref", force_names[k]));
      }
    }
  }
  rec.has_force_ref = n_force == 3;
  std::vector<int> extra_col;
  for (int c = 0; c < n_columns; ++c) {
    bool known = false;
    for (int k : required_col) known = known || k == c;
    for (int k : force_col) known = known || k == c;
    if (!known) {
      extra_col.push_back(c);
      rec.extra_columns.push_back(fields[c]);
    }
  }

  std::vector<double> values(n_columns);
  double previous_t = -std::numeric_limits<double>::infinity();
  while (reader.Next(&line)) {
    const int ln = reader.line_no();
    if (Trim(line).empty()) continue;
    Split(line, &fields);
    if (static_cast<int>(fields.size()) < n_columns) {
      throw fail(ln, static_cast<int>(fields.size()) + 1,
                 fmt::format(
                     "missing value for column '{}' (the row has {} values, the header {} columns)",
                     [&] {
                       for (const auto& [name, c] : column_of)
                         if (c == static_cast<int>(fields.size())) return name;
                       return std::string("?");
                     }(),
                     fields.size(), n_columns));
    }
    if (static_cast<int>(fields.size()) > n_columns) {
      throw fail(ln, n_columns + 1,
                 fmt::format("surplus value '{}' (the header has {} columns)", fields[n_columns], n_columns));
    }
    // The whole cell (spaces around it aside) as a finite decimal number: "0x10", "1.5abc", "inf" are refused.
    const auto number = [&](int c, const std::string& name) {
      try {
        return ParseDouble(fields[c], fmt::format("column '{}'", name));
      } catch (const ParseError& e) { throw fail(ln, c + 1, e.what()); }
    };
    BioTacRecordingRow row;
    for (int k = 0; k < kNumRequired; ++k) {
      const int c = required_col[k];
      const std::string& name = RequiredColumns()[k];
      const double v = number(c, name);
      if (k > 0 && (v < 0.0 || v > 4095.0)) {
        throw fail(ln, c + 1, fmt::format("value {} of column '{}' is outside the 12-bit range 0..4095", v, name));
      }
      if (k == 0) {
        if (!(v > previous_t)) {
          throw fail(ln, c + 1, fmt::format("time t_s = {} does not increase (previous row: {})", v, previous_t));
        }
        previous_t = v;
        row.t = v;
      } else if (k <= 19) {
        row.E[k - 1] = v;
      } else {
        double* dst[4] = {&row.pdc, &row.pac, &row.tdc, &row.tac};
        *dst[k - 20] = v;
      }
    }
    if (rec.has_force_ref) {
      for (int k = 0; k < 3; ++k) row.F_ref[k] = number(force_col[k], force_names[k]);
    }
    for (int c : extra_col) rec.extra_values.push_back(fields[c]);
    rec.rows.push_back(row);
  }
  return rec;
}

void BioTacRecording::Write(const std::string& path) const {
  BioTacRecordingWriter writer(path, has_force_ref, extra_columns);
  std::vector<std::string> extra(extra_columns.size());
  for (int r = 0; r < size(); ++r) {
    for (std::size_t c = 0; c < extra_columns.size(); ++c) extra[c] = this->extra(r, static_cast<int>(c));
    writer.WriteRow(rows[r], extra_columns.empty() ? nullptr : &extra);
  }
  writer.Close();
}

}  // namespace palpate
