#pragma once
// Helpers of the sweep tests (sweep_test.cc, sweep_merge_test.cc): fresh folders, error text, a cheap stand-in for
// RunPress, a small spec and the rows of a table without its wall-clock columns (header only; tests only).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "diagrams/sweep.h"

namespace palpate::test {
namespace fs = std::filesystem;

inline std::string Dir(const std::string& name) {
  // The process id keeps two test runs on one machine (two build trees) out of each other's folders.
  const std::string d = testing::TempDir() + "/sweep_test_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(d);
  return d;
}

inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) { return e.what(); }
  return "";
}

// A stand-in for RunPress: a plausible press (reach, press ramp to the target, hold) whose indentation and
// electrode drops scale with 1/modulus, written as ExplorationTrace's trace.csv and Summarize's summary.json. The
// wall-clock fields vary from call to call, as a real press's do.
inline void SyntheticPress(const Scenario& s, const std::string& dir) {
  fs::create_directories(dir);
  const double E = s.modulus_MPa > 0 ? s.modulus_MPa : ScenarioMaterial(s).youngs_modulus * 1e-6;
  const double softness = 1.0 / (1.0 + E);  // 0..1
  const std::string header = ExplorationTrace::CsvHeader();
  std::vector<std::string> names;
  for (std::size_t a = 0, b; a <= header.size(); a = b + 1) {
    b = header.find(',', a);
    if (b == std::string::npos) b = header.size();
    names.push_back(header.substr(a, b - a));
  }
  auto at = [&](const std::string& n) {
    return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  std::ofstream out(fs::path(dir) / "trace.csv");
  out << header << "\n";
  std::vector<TraceRow> rows;
  for (int i = 0; i <= 500; ++i) {
    const double t = i * 0.01;
    const double phase = t < 2.0 ? 1.0 : t < 3.5 ? 2.0 : t < 4.8 ? 3.0 : 5.0;
    const double load = t < 2.0 ? 0.0 : std::min(1.0, (t - 2.0) / 1.2);
    std::vector<double> v(names.size(), 0.0);
    v[at("t_s")] = t;
    for (int k = 1; k <= 19; ++k)
      v[at(fmt::format("E{}", k))] = 3000 - std::round(load * (k == 17 ? 300 : 150) * (0.5 + softness));
    v[at("PDC")] = 2000 + std::round(load * 400 * (1.0 - 0.5 * softness));
    v[at("phase")] = phase;
    v[at("F_est_Pz")] = load * s.target_force_N;
    v[at("F_normal_true")] = load * s.target_force_N;
    v[at("facet_nz")] = -1;
    v[at("indentation_encoder_mm")] = load * 4.0 * softness + s.tilt_deg[0] * 0.01;
    std::string line;
    for (std::size_t k = 0; k < v.size(); ++k) line += (k ? "," : "") + fmt::format("{}", v[k]);
    out << line << "\n";
  }
  out.close();
  PressSummary summary = Summarize(s, ReadTraceCsv((fs::path(dir) / "trace.csv").string()));
  summary.sim.wall_s = 1e-9 * static_cast<double>(std::chrono::steady_clock::now().time_since_epoch().count() % 997);
  summary.sim.realtime_factor = 5.0 / summary.sim.wall_s;
  std::ofstream(fs::path(dir) / "summary.json") << ToJson(summary).dump(2);
}

inline SweepSpec SmallSpec() {
  SweepSpec spec;
  spec.materials = {"aluminum", "polyurethane_30oo"};
  spec.moduli_MPa = {1.7};
  spec.objects = {"slab", "sphere:20"};
  spec.tilts_deg = {{0, 0}, {10, -5}};
  spec.repeats = 2;
  return spec;  // 3 x 2 x 2 x 1 x 2 = 24 runs
}

// Rows with the wall-clock columns blanked.
inline std::vector<std::vector<std::string>> Comparable(const SweepTable& t) {
  std::vector<std::vector<std::string>> rows = t.rows;
  for (const auto& c : SweepWallClockColumns())
    for (auto& r : rows) r[t.Column(c)] = "";
  return rows;
}

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace palpate::test
