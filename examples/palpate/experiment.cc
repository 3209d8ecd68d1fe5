// `palpate experiment`: the seed paper's experiment. Five materials, all pressed from one orientation and offset
// the controller is not told (ExperimentOptions: tilt (6, -4) deg, offset (3, -2) mm by default), in parallel on
// the machine's cores; per press DIR/<material>/{trace.csv,summary.json};
// then DIR/results.md and results.csv (the table), the figures DIR/fig05..fig11*.png (gnuplot) and each press's
// 3D page DIR/<material>/view.html (`palpate view`).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "diagrams/exploration_diagram.h"
#include "diagrams/paper_findings.h"
#include "examples/palpate/commands.h"
#include "examples/palpate/figures.h"
#include "systems/common/version.h"

namespace palpate {
namespace {

const std::vector<std::string> kMaterials = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo",
                                             "polyurethane_30oo"};

}  // namespace

// How the press ended, in words: the supervisor's stop reason if it stopped the press, else the phase the run
// ended in (a press's run ends with the first row of the unload after its hold).
std::string DescribeEnd(const PressSummary& s) {
  if (s.final_phase.empty()) return "no trace";
  if (!s.stop_reason.empty() && s.stop_reason != "none")
    return fmt::format("STOPPED by the supervisor: {}", s.stop_reason);
  if (s.final_phase == "retract" || s.final_phase == "done") return "ended after the hold";
  if (s.final_phase == "hold") return "ended in the hold";
  return fmt::format("ended in the {} phase, before any hold", s.final_phase);
}

void PrintPressLine(const PressSummary& s) {
  fmt::print(
      "  {:<18} {:>6} F_est {:5.2f} N  F_true {:5.2f} N  lateral {:+5.2f} N  tilt err {:4.2f} deg  "
      "indent {:5.2f} mm  PDC +{:4.0f}  E17 -{:4.0f}  E7-10 -{:4.0f}  compliance index {}  {:4.1f}x realtime  {}\n",
      s.material, s.reached_target ? "ok" : "MISSED", s.hold.normal_force_est_N, s.hold.normal_force_true_N,
      s.hold.lateral_force_true_N, s.hold.facet_tilt_error_deg, s.indentation_encoder_mm, s.pdc_rise_counts,
      s.e17_drop_counts, s.e7_10_drop_counts,
      std::isfinite(s.compliance_index) ? fmt::format("{:6.3f}", s.compliance_index) : std::string("   n/a"),
      s.sim.realtime_factor, DescribeEnd(s));
  std::fflush(stdout);
}

void PrintRerunNote(const std::string& summary_path) {
  nlohmann::json build;
  ScenarioFromSummary(summary_path, &build);
  const auto text = [&](const char* key) {
    return build.is_object() && build.contains(key) && build.at(key).is_string() ? build.at(key).get<std::string>()
                                                                                 : std::string("unknown");
  };
  fmt::print("palpate press: the press of {}, first run by palpate {} (commit {})\n", summary_path, text("version"),
             text("commit"));
  if (text("commit") != PalpateGitCommit() || text("commit") == "unknown" ||
      text("commit").find("-dirty") != std::string::npos)
    fmt::print(
        "  note: this is palpate {} (commit {}); the same numbers are guaranteed only by the same clean commit\n",
        PalpateVersion(), PalpateGitCommit());
}

int RunExperiment(const ExperimentOptions& options) {
  const std::vector<std::string> materials = options.materials.empty() ? kMaterials : options.materials;
  // Every press's scenario, checked before any press runs: an unreachable pose or an unknown material is refused
  // with the options named, and nothing is written.
  std::vector<Scenario> scenarios(materials.size());
  for (std::size_t i = 0; i < materials.size(); ++i) {
    Scenario& s = scenarios[i];
    s.source = "palpate experiment";
    s.material = materials[i];
    s.integrator = options.integrator;
    s.robot = options.robot;
    for (int k = 0; k < 2; ++k) {
      s.tilt_deg[k] = options.tilt_deg[k];
      s.offset_mm[k] = options.offset_mm[k];
    }
    try {
      ValidateScenario(s);
    } catch (const std::invalid_argument& e) {
      throw CommandLineError(
          fmt::format("experiment, material {}, --tilt-deg {},{} --offset-mm {},{} "
                      "--integrator {}: {}",
                      materials[i], options.tilt_deg[0], options.tilt_deg[1], options.offset_mm[0],
                      options.offset_mm[1], options.integrator, e.what()));
    }
  }
  if (!options.robot.empty()) ScenarioRobot(scenarios.front());  // a bad robot file is refused before any press
  std::filesystem::create_directories(options.out);
  std::vector<PressSummary> summaries(materials.size());
  std::vector<std::string> errors(materials.size());
  std::vector<PressMeasurement> measurements(materials.size());  // the paper's findings, per press
  std::atomic<int> next{0}, done{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  fmt::print("palpate experiment: {} presses on {} cores into {}, surface tilted ({}, {}) deg and moved ({}, {}) mm\n",
             materials.size(), jobs, options.out, options.tilt_deg[0], options.tilt_deg[1], options.offset_mm[0],
             options.offset_mm[1]);
  auto worker = [&] {
    for (int i = next++; i < static_cast<int>(materials.size()); i = next++) {
      const Scenario& s = scenarios[i];
      try {
        const PressResult press = RunPress(s, (std::filesystem::path(options.out) / s.material).string());
        summaries[i] = press.summary;
        measurements[i] = MeasurePress(s.material, press.summary.modulus_MPa, s.target_force_N, press.rows);
      } catch (const std::exception& e) { errors[i] = e.what(); }
      std::lock_guard<std::mutex> lock(print);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++done;
      fmt::print("[{}/{}] {:.0f} s  ", done.load(), materials.size(), wall);
      if (errors[i].empty())
        PrintPressLine(summaries[i]);
      else
        fmt::print("{}: FAILED: {}\n", materials[i], errors[i]);
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  WriteResultsTable(options.out, summaries, errors);
  {
    // The paper's findings beside this run's, after the table and the findings' checklist (diagrams/paper_findings.h).
    std::vector<PressMeasurement> ran;
    for (std::size_t i = 0; i < materials.size(); ++i)
      if (errors[i].empty()) ran.push_back(measurements[i]);
    const std::string path = (std::filesystem::path(options.out) / "results.md").string();
    std::ofstream md(path, std::ios::app);
    md << PaperFindingsMarkdown(ComparePaperFindings(ran));
    if (!md) throw std::runtime_error(fmt::format("cannot write {}", path));
  }
  const int figures = DrawFigures(options.out, materials);
  fmt::print("wrote {}/results.md, results.csv and {} figures\n", options.out, figures);
  // A 3D page per press (`palpate view`); without the viewer's assets the experiment's results stand, the pages
  // are said to be missing and why.
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (!errors[i].empty()) continue;
    try {
      WriteViewPage((std::filesystem::path(options.out) / scenarios[i].material).string());
    } catch (const std::exception& e) { fmt::print("no viewer page for {}: {}\n", materials[i], e.what()); }
  }
  for (const auto& e : errors)
    if (!e.empty()) return 1;
  return 0;
}

}  // namespace palpate
