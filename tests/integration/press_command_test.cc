// The palpate program's press as a user runs it (examples/palpate/main.cc, diagrams/press.cc): summary.json records
// the build, the seed and the whole scenario, `press --from-summary` runs the same press to the same numbers, a press
// writes press.png, the compliance index is one number whether read from summary.json, from `palpate features` on
// the trace or from a sweep's row, and `palpate graph` prints the same graph every time. Short presses: 2 N on
// neoprene with a 200-patch sensor and a 0.3 s hold.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "diagrams/scenario.h"
#include "diagrams/sweep.h"
#include "diagrams/sweep_table.h"
#include "systems/common/version.h"
#include "tests/support/palpate_child.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;
using test_support::PalpateChild;

std::string Dir(const std::string& name) {
  const std::string d = testing::TempDir() + "/press_command_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `palpate args...`; returns its exit code and fills *out with what it printed.
int RunPalpate(const std::vector<std::string>& args, const std::string& log, std::string* out, double timeout_s = 300) {
  PalpateChild child(args, log);
  const bool ended = child.Wait(timeout_s);
  *out = child.log();
  return ended ? child.exit_code() : -1;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The short press's scenario file (the options set material, seed and integrator).
std::string ShortPressScenario(const std::string& dir) {
  const std::string path = dir + "/short.yaml";
  std::ofstream(path) << "patches: 200\ntarget_force_N: 2\nhold_s: 0.3\nsurface_gap_mm: 2\n";
  return path;
}

TEST(PressCommand, SummaryRecordsProvenanceAndFromSummaryRunsTheSamePress) {
  const std::string dir = Dir("provenance");
  const std::string first = dir + "/first", again = dir + "/again";
  std::string out;
  ASSERT_EQ(RunPalpate({"press", "--scenario", ShortPressScenario(dir), "--material", "neoprene_50a", "--seed", "7",
                        "--integrator", "arkode-erk", "--out", first},
                       dir + "/first.log", &out),
            0)
      << out;
  // The summary line says how the press ended, not a bare "none".
  EXPECT_NE(out.find("realtime  ended after the hold\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("realtime  none"), std::string::npos) << out;
  const nlohmann::json a = ReadJson(first + "/summary.json");
  EXPECT_EQ(a.at("palpate").at("version"), PalpateVersion());
  EXPECT_EQ(a.at("palpate").at("commit"), PalpateGitCommit());
  EXPECT_EQ(a.at("seed"), 7);
  // The scenario is resolved: every field of the field table, the file's and the options' values in it.
  const nlohmann::json& scenario = a.at("scenario");
  EXPECT_EQ(scenario.size(), ScenarioFields().size());
  for (const ScenarioFieldInfo& f : ScenarioFields()) EXPECT_TRUE(scenario.contains(f.name)) << f.name;
  EXPECT_EQ(scenario.at("patches"), 200);
  EXPECT_EQ(scenario.at("seed"), 7);
  EXPECT_EQ(scenario.at("material"), "neoprene_50a");
  EXPECT_TRUE(a.at("hold").at("duration_s").get<double>() > 0.2) << a.dump(2);
  // press.png: the press's own figure.
  EXPECT_GT(fs::file_size(first + "/press.png"), 10000u);

  ASSERT_EQ(RunPalpate({"press", "--from-summary", first + "/summary.json", "--out", again}, dir + "/again.log", &out),
            0)
      << out;
  EXPECT_NE(out.find("the press of " + first + "/summary.json"), std::string::npos) << out;
  const nlohmann::json b = ReadJson(again + "/summary.json");
  // The same integrator and seed: the hold's forces to the last bit, and the whole trace byte for byte.
  EXPECT_EQ(b.at("scenario"), a.at("scenario"));
  for (const char* field : {"normal_force_true_N", "normal_force_est_N", "lateral_force_true_N",
                            "axial_tangential_true_N", "facet_tilt_error_deg", "duration_s"})
    EXPECT_EQ(b.at("hold").at(field).get<double>(), a.at("hold").at(field).get<double>()) << field;
  EXPECT_EQ(b.at("compliance_index"), a.at("compliance_index"));
  EXPECT_EQ(FileText(again + "/trace.csv"), FileText(first + "/trace.csv"));
  std::printf("hold normal force: %.17g N estimated, %.17g N true, in both runs\n",
              a.at("hold").at("normal_force_est_N").get<double>(),
              a.at("hold").at("normal_force_true_N").get<double>());
}

TEST(PressCommand, ABadSummaryIsRefusedNamingTheFileAndField) {
  const std::string dir = Dir("bad_summary");
  nlohmann::json summary = {{"scenario", ScenarioToJson(Scenario{})}};
  const auto expect_refused = [&](const nlohmann::json& j, const std::string& says) {
    const std::string path = dir + "/summary.json";
    std::ofstream(path) << j.dump(2);
    std::string out;
    EXPECT_EQ(RunPalpate({"press", "--from-summary", path, "--out", dir + "/out"}, dir + "/log", &out, 60), 1) << out;
    EXPECT_NE(out.find(path + ": " + says), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir + "/out/trace.csv"));
  };
  nlohmann::json j = summary;
  j["scenario"]["rtol"] = "fine";
  expect_refused(j, "field 'scenario.rtol': expected a number, got \"fine\"");
  j = summary;
  j["scenario"]["tilt_deg"] = {10, 45};
  expect_refused(j, "field 'scenario.tilt_deg' (value 2 of '10,45'): '45' is out of range");
  j = summary;
  j["scenario"].erase("seed");
  expect_refused(j, "field 'scenario.seed': missing");
  j = summary;
  j["scenario"]["colour"] = "red";
  expect_refused(j, "field 'scenario.colour': not a scenario field");
  j = summary;
  j["seed"] = 3;
  expect_refused(j, "field 'seed' (3) differs from field 'scenario.seed' (1)");
  expect_refused(nlohmann::json::object(), "field 'scenario': missing or not an object");
}

// One press of a sweep, its index read three ways: the run's summary.json, `palpate features` on the run's trace.csv
// and the sweep's results.csv (its compliance_index and feat_compliance_index columns).
TEST(PressCommand, TheComplianceIndexIsOneNumberThroughSummaryFeaturesAndSweep) {
  const std::string dir = Dir("index");
  const std::string sweep = dir + "/sweep";
  std::string out;
  ASSERT_EQ(RunPalpate({"sweep", "--scenario", ShortPressScenario(dir), "--materials", "aluminum", "--jobs", "1",
                        "--out", sweep},
                       dir + "/sweep.log", &out),
            0)
      << out;
  const SweepTable t = ReadSweepTable(sweep + "/results.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  const std::string run_dir = sweep + "/runs/" + t.rows[0][t.Column("run_id")];
  const double from_summary = ReadJson(run_dir + "/summary.json").at("compliance_index").get<double>();
  ASSERT_EQ(RunPalpate({"features", "--recording", run_dir + "/trace.csv"}, dir + "/features.log", &out, 60), 0) << out;
  const nlohmann::json features = nlohmann::json::parse(out);
  const double from_features = features.at("compliance_index").get<double>();
  const double from_sweep = std::stod(t.rows[0][t.Column("compliance_index")]);
  const double from_sweep_features = std::stod(t.rows[0][t.Column("feat_compliance_index")]);
  std::printf("aluminium compliance index: summary.json %.17g, features %.17g, sweep %.17g and %.17g\n", from_summary,
              from_features, from_sweep, from_sweep_features);
  EXPECT_TRUE(std::isfinite(from_summary));
  EXPECT_EQ(from_features, from_summary);
  EXPECT_EQ(from_sweep, from_summary);
  EXPECT_EQ(from_sweep_features, from_summary);
  EXPECT_EQ(features.at("press_features").at("feat_compliance_index").get<double>(), from_summary);
  EXPECT_EQ(features.at("target_force_N"), 2.0);
  // The recording index is another quantity, under another name.
  EXPECT_TRUE(features.contains("recording_compliance_index"));
  EXPECT_NE(features.at("recording_compliance_index"), features.at("compliance_index"));
}

TEST(PressCommand, GraphIsTheSameEveryRun) {
  const std::string dir = Dir("graph");
  std::string a, b;
  ASSERT_EQ(RunPalpate({"graph"}, dir + "/a.dot", &a, 60), 0) << a;
  ASSERT_EQ(RunPalpate({"graph"}, dir + "/b.dot", &b, 60), 0) << b;
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("subgraph \"cluster_exploration\""), std::string::npos) << a.substr(0, 400);
  EXPECT_NE(a.find("\"exploration/plant\""), std::string::npos);
}

}  // namespace
}  // namespace palpate
