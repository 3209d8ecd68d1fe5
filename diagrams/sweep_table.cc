#include "diagrams/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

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
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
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
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto row = ParseCsvLine(line);
    // A row cut short by a crash mid-write is dropped (its run is rebuilt from its directory).
    if (row.size() != t.header.size()) continue;
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::vector<TraceRow> ReadTraceCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open the trace '{}'", path));
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(fmt::format("'{}' is empty", path));
  const std::vector<std::string> header = ParseCsvLine(line);
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(fmt::format("'{}': no column '{}'", path, name));
    return static_cast<int>(it - header.begin());
  };
  int E[19];
  for (int i = 0; i < 19; ++i) E[i] = col(fmt::format("E{}", i + 1));
  const int t = col("t_s"), pdc = col("PDC"), pac = col("PAC"), tdc = col("TDC"), tac = col("TAC");
  const int fref = col("Fx_ref"), phase = col("phase"), reason = col("stop_reason"), fn = col("F_normal_true"),
            fl = col("F_lateral_true"), fest_p = col("F_est_Px"), fest_b = col("F_est_Bx"),
            beta = col("pitch_beta_deg"), gamma = col("roll_gamma_deg"), facet = col("facet_x"),
            normal = col("facet_nx"), tilt = col("tilt_error_deg"), tilt_enc = col("tilt_error_encoders_deg"), indent = col("indentation_encoder_mm"),
            imax = col("object_indentation_max_mm"), imean = col("object_indentation_mean_mm"), q = col("q1");
  // Optional: traces written before the column existed have no F_des.
  const auto fdes_it = std::find(header.begin(), header.end(), "F_des_Pz");
  const int fdes = fdes_it == header.end() ? -1 : static_cast<int>(fdes_it - header.begin());
  std::vector<TraceRow> rows;
  std::vector<double> v(header.size());
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const char* p = line.c_str();
    std::size_t k = 0;
    for (; k < v.size() && *p; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(p, &end);
      if (end == p) throw std::runtime_error(fmt::format("{}:{}: column {} is not a number", path, n, k + 1));
      p = *end == ',' ? end + 1 : end;
    }
    if (k != v.size()) break;  // a last line cut short while the press was running
    TraceRow r;
    r.t = v[t];
    r.frame.t = r.t;
    r.frame.sequence = static_cast<std::uint32_t>(rows.size() + 1);
    for (int i = 0; i < 19; ++i) r.frame.electrodes[i] = static_cast<std::uint16_t>(v[E[i]]);
    r.frame.pdc = static_cast<std::uint16_t>(v[pdc]);
    r.frame.pac[0] = static_cast<std::uint16_t>(v[pac]);
    r.frame.tdc = static_cast<std::uint16_t>(v[tdc]);
    r.frame.tac = static_cast<std::uint16_t>(v[tac]);
    r.F_ref_B = Eigen::Vector3d(v[fref], v[fref + 1], v[fref + 2]);
    // y_P = (0.866, 0, 0.5) in B (exploration_trace.cc); the trace has the other two components.
    r.F_true_P = Eigen::Vector3d(v[fl], 0.866 * r.F_ref_B.x() + 0.5 * r.F_ref_B.z(), v[fn]);
    r.F_est_P = Eigen::Vector3d(v[fest_p], v[fest_p + 1], v[fest_p + 2]);
    r.F_est_B = Eigen::Vector3d(v[fest_b], v[fest_b + 1], v[fest_b + 2]);
    if (fdes >= 0) r.F_des_P.z() = v[fdes];
    r.phase = v[phase];
    r.stop_reason = v[reason];
    r.beta = v[beta] * M_PI / 180.0;
    r.gamma = v[gamma] * M_PI / 180.0;
    r.p_WP_encoders = Eigen::Vector3d(v[facet], v[facet + 1], v[facet + 2]);
    r.z_P_encoders = Eigen::Vector3d(v[normal], v[normal + 1], v[normal + 2]);
    r.tilt_error_deg = v[tilt];
    r.tilt_error_encoders_deg = v[tilt_enc];
    r.indentation_encoder = v[indent] * 1e-3;
    r.object_indentation_max = v[imax] * 1e-3;
    r.object_indentation_mean = v[imean] * 1e-3;
    for (int i = 0; i < 7; ++i) r.q[i] = v[q + i];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace palpate
