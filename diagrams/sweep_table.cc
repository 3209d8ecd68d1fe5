#include "diagrams/sweep_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "systems/common/text_parse.h"

namespace palpate {
namespace fs = std::filesystem;

namespace {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + CsvField(fields[i]);
  return line + "\n";
}

std::vector<std::string> ParseCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        out.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

// Writes text to path atomically (a reader or a crash never sees half a file).
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", tmp.string()));
  }
  fs::rename(tmp, path);
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", path.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("'{}' is not valid JSON: {}", path.string(), e.what()));
  }
}

int SweepTable::Column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

SweepTable ReadSweepTable(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", csv_path));
  SweepTable t;
  std::string line;
  if (std::getline(in, line)) t.header = ParseCsvLine(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    auto row = ParseCsvLine(line);
    // A row cut short by a crash mid-write is dropped (its run is rebuilt from its directory).
    if (row.size() != t.header.size()) continue;
    t.rows.push_back(std::move(row));
    t.lines.push_back(n);
  }
  return t;
}

std::vector<TraceRow> ReadTraceCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open the trace '{}'", path));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.empty()) throw std::runtime_error(fmt::format("'{}' is empty", path));
  // The lines; a last line without its newline was cut short while the press was running and is left out.
  std::vector<std::string_view> lines;
  for (std::size_t a = 0; a < text.size();) {
    const std::size_t b = text.find('\n', a);
    if (b == std::string::npos) break;
    std::string_view line(text.data() + a, b - a);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    a = b + 1;
  }
  if (lines.empty()) throw std::runtime_error(fmt::format("'{}' has no complete header line", path));
  const std::vector<std::string> header = ParseCsvLine(std::string(lines[0]));
  for (std::size_t i = 0; i < header.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (header[i] == header[j])
        throw std::runtime_error(
            fmt::format("{}:1: column '{}' appears twice (columns {} and {})", path, header[i], j + 1, i + 1));
  // Every column is found by its own name (never as an offset from another), so a trace with its columns in
  // another order is read correctly and one that lacks a column is refused.
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(fmt::format("{}:1: no column '{}'", path, name));
    return static_cast<int>(it - header.begin());
  };
  auto col3 = [&](const char* a, const char* b, const char* c) { return std::array<int, 3>{col(a), col(b), col(c)}; };
  std::array<int, 19> E{};
  for (int i = 0; i < 19; ++i) E[i] = col(fmt::format("E{}", i + 1));
  const int t = col("t_s"), pdc = col("PDC"), pac = col("PAC"), tdc = col("TDC"), tac = col("TAC");
  const auto fref = col3("Fx_ref", "Fy_ref", "Fz_ref"), fest_p = col3("F_est_Px", "F_est_Py", "F_est_Pz"),
             fest_b = col3("F_est_Bx", "F_est_By", "F_est_Bz"), facet = col3("facet_x", "facet_y", "facet_z"),
             normal = col3("facet_nx", "facet_ny", "facet_nz");
  const int phase = col("phase"), reason = col("stop_reason"), fn = col("F_normal_true"), fl = col("F_lateral_true"),
            beta = col("pitch_beta_deg"), gamma = col("roll_gamma_deg"), tilt = col("tilt_error_deg"),
            tilt_enc = col("tilt_error_encoders_deg"), indent = col("indentation_encoder_mm"),
            imax = col("object_indentation_max_mm"), imean = col("object_indentation_mean_mm");
  std::array<int, 7> q{};
  for (int i = 0; i < 7; ++i) q[i] = col(fmt::format("q{}", i + 1));
  // Optional: traces written before the column existed have no F_des.
  const auto fdes_it = std::find(header.begin(), header.end(), "F_des_Pz");
  const int fdes = fdes_it == header.end() ? -1 : static_cast<int>(fdes_it - header.begin());

  std::vector<TraceRow> rows;
  std::vector<std::string_view> cells(header.size());
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const std::string_view line = lines[n];
    if (line.empty()) continue;
    // Numbers only: split at commas (no quoting in a trace).
    std::size_t k = 0, a = 0;
    while (true) {
      const std::size_t b = line.find(',', a);
      if (k < cells.size()) cells[k] = line.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a);
      ++k;
      if (b == std::string_view::npos) break;
      a = b + 1;
    }
    if (k != cells.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, the header has {}", path, n + 1, k, cells.size()));
    auto num = [&](int c) {
      try {
        return ParseDouble(cells[c], header[c]);
      } catch (const ParseError& e) {
        throw std::runtime_error(fmt::format("{}:{}: column {}: {}", path, n + 1, c + 1, e.what()));
      }
    };
    // BioTac counts: whole numbers in [0, 65535] (a 16-bit ADC), so no conversion to uint16_t is undefined.
    auto counts = [&](int c) {
      try {
        return static_cast<std::uint16_t>(ParseUnsigned(cells[c], header[c], 65535));
      } catch (const ParseError& e) {
        throw std::runtime_error(fmt::format("{}:{}: column {}: {}", path, n + 1, c + 1, e.what()));
      }
    };
    auto vec = [&](const std::array<int, 3>& c) { return Eigen::Vector3d(num(c[0]), num(c[1]), num(c[2])); };
    TraceRow r;
    r.t = num(t);
    r.frame.t = r.t;
    r.frame.sequence = static_cast<std::uint32_t>(rows.size() + 1);
    for (int i = 0; i < 19; ++i) r.frame.electrodes[i] = counts(E[i]);
    r.frame.pdc = counts(pdc);
    r.frame.pac[0] = counts(pac);
    r.frame.tdc = counts(tdc);
    r.frame.tac = counts(tac);
    r.F_ref_B = vec(fref);
    // y_P = (0.866, 0, 0.5) in B (exploration_trace.cc); the trace has the other two components.
    r.F_true_P = Eigen::Vector3d(num(fl), 0.866 * r.F_ref_B.x() + 0.5 * r.F_ref_B.z(), num(fn));
    r.F_est_P = vec(fest_p);
    r.F_est_B = vec(fest_b);
    if (fdes >= 0) r.F_des_P.z() = num(fdes);
    r.phase = num(phase);
    r.stop_reason = num(reason);
    r.beta = num(beta) * M_PI / 180.0;
    r.gamma = num(gamma) * M_PI / 180.0;
    r.p_WP_encoders = vec(facet);
    r.z_P_encoders = vec(normal);
    r.tilt_error_deg = num(tilt);
    r.tilt_error_encoders_deg = num(tilt_enc);
    r.indentation_encoder = num(indent) * 1e-3;
    r.object_indentation_max = num(imax) * 1e-3;
    r.object_indentation_mean = num(imean) * 1e-3;
    for (int i = 0; i < 7; ++i) r.q[i] = num(q[i]);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace palpate
