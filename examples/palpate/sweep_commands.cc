// `palpate sweep` and `palpate sweep-merge`: many simulated presses over materials, poses and objects, in
// parallel, resumable and shardable (diagrams/sweep.h), and the merge of a sharded sweep's directories.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "diagrams/exploration_diagram.h"
#include "diagrams/sweep.h"
#include "examples/palpate/commands.h"
#include "plant/materials.h"
#include "systems/common/text_parse.h"

namespace palpate {
namespace {

struct SweepCommandOptions {
  std::string scenario_file;
  std::vector<std::string> materials, moduli, tilts, offsets, objects;
  int repeats = 1, jobs = 0;
  // Scenario fields of every press, as text: parsed by the field's rule when given (an empty text is not given).
  std::string target_force, rtol, integrator, robot;
  CLI::Option *target_force_given = nullptr, *rtol_given = nullptr, *integrator_given = nullptr, *robot_given = nullptr;
  std::string out, shard = "1/1";
};

struct MergeOptions {
  std::string out;
  std::vector<std::string> shards;
  bool partial = false;
};

// Splits text at sep; an empty item is kept (and refused by its parser).
std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    out.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

// A bad list item is a command-line error (exit 2); an item listed twice too.
template <typename T>
void AddOnce(std::vector<T>* list, const T& item, const std::string& option, const std::string& text) {
  if (std::find(list->begin(), list->end(), item) != list->end())
    throw CommandLineError(fmt::format("{}: '{}' is listed twice", option, text));
  list->push_back(item);
}

// Each occurrence of --materials / --objects is a comma-separated list of names, each checked by the scenario
// field's rule (against `base` for an object's lump depth).
std::vector<std::string> ParseNames(const std::vector<std::string>& occurrences, const Scenario& base,
                                    const char* field, const std::string& option) {
  std::vector<std::string> out;
  for (const std::string& occurrence : occurrences)
    for (const std::string& item : Split(occurrence, ',')) {
      Scenario s = base;
      try {
        SetScenarioField(s, field, item, option);
      } catch (const ParseError& e) { throw CommandLineError(e.what()); }
      AddOnce(&out, item, option, item);
    }
  return out;
}

std::vector<double> ParseModuli(const std::vector<std::string>& occurrences) {
  std::vector<double> out;
  for (const std::string& occurrence : occurrences)
    for (const std::string& item : Split(occurrence, ',')) {
      double v = 0;
      try {
        // A modulus of the sweep is a rubber's: > 0 (0 would mean the named material).
        v = ParseDouble(item, "--moduli (Young's moduli in MPa, e.g. 0.41,1.7)", ValueRange{0.0, 1e6, true, true});
      } catch (const ParseError& e) { throw CommandLineError(e.what()); }
      AddOnce(&out, v, "--moduli", item);
    }
  return out;
}

// Pose lists: "A,B;C,D" (the pose syntax of palpate press) or the option repeated; the older "A:B,C:D" is still
// read. Each number is checked by the scenario field's range.
std::vector<std::array<double, 2>> ParsePoses(const std::vector<std::string>& occurrences, const char* field,
                                              const std::string& option) {
  std::vector<std::array<double, 2>> out;
  for (const std::string& occurrence : occurrences)
    for (const std::string& item : Split(occurrence, ';')) {
      const bool old_syntax = item.find(':') != std::string::npos;
      for (const std::string& pose : old_syntax ? Split(item, ',') : std::vector<std::string>{item}) {
        std::string text = pose;
        if (old_syntax) std::replace(text.begin(), text.end(), ':', ',');
        Scenario s;
        try {
          SetScenarioField(s, field, text, option + " '" + pose + "'");
        } catch (const ParseError& e) {
          throw CommandLineError(fmt::format("{} (poses are A,B;C,D or the option repeated)", e.what()));
        }
        const ScenarioPair v = field == std::string("tilt_deg") ? s.tilt_deg : s.offset_mm;
        AddOnce(&out, std::array<double, 2>{v[0], v[1]}, option, pose);
      }
    }
  return out;
}

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A short table of the sweep per material and object: presses, how many reached the target, and the medians of
// the compliance index, indentation and PDC rise; printed and written to summary.txt.
std::string SummaryTable(const SweepTable& t) {
  struct Group {
    int n = 0, failed = 0, reached = 0;
    std::vector<double> index, indentation, pdc;
  };
  std::map<std::pair<double, std::string>, std::pair<std::string, Group>> groups;  // ordered by modulus
  const int material = t.Column("material"), modulus = t.Column("modulus_MPa"), object = t.Column("object"),
            status = t.Column("status"), reached = t.Column("reached_target"), ci = t.Column("compliance_index"),
            ind = t.Column("indentation_encoder_mm"), pdc = t.Column("pdc_rise_counts");
  auto num = [](const std::string& s) { return s.empty() ? NAN : std::strtod(s.c_str(), nullptr); };
  for (const auto& r : t.rows) {
    auto& [label, g] = groups[{-num(r[modulus]), r[material] + " " + r[object]}];
    label = r[material] + " " + r[object];
    ++g.n;
    if (r[status] != "ok") {
      ++g.failed;
      continue;
    }
    g.reached += r[reached] == "1";
    g.index.push_back(num(r[ci]));
    g.indentation.push_back(num(r[ind]));
    g.pdc.push_back(num(r[pdc]));
  }
  std::string out = fmt::format("{:<34} {:>7} {:>7} {:>7} {:>22} {:>10} {:>9}\n", "material object", "presses",
                                "failed", "reached", "compliance_index(med)", "indent_mm", "PDC_rise");
  for (const auto& [key, lg] : groups) {
    const auto& [label, g] = lg;
    out += fmt::format("{:<34} {:>7} {:>7} {:>7} {:>22.4g} {:>10.3f} {:>9.0f}\n", label, g.n, g.failed, g.reached,
                       Median(g.index), Median(g.indentation), Median(g.pdc));
  }
  return out;
}

int Sweep(const SweepCommandOptions& o) {
  SweepSpec spec;
  if (!o.scenario_file.empty()) spec.base = LoadScenario(o.scenario_file);
  spec.materials = ParseNames(o.materials, spec.base, "material", "--materials");
  spec.moduli_MPa = ParseModuli(o.moduli);
  spec.tilts_deg = ParsePoses(o.tilts, "tilt_deg", "--tilts");
  spec.offsets_mm = ParsePoses(o.offsets, "offset_mm", "--offsets");
  spec.objects = ParseNames(o.objects, spec.base, "object", "--objects");
  spec.repeats = o.repeats;
  if (o.robot_given->count() > 0) {
    try {
      SetScenarioField(spec.base, "robot", o.robot, "--robot");
    } catch (const ParseError& e) { throw CommandLineError(e.what()); }
  }
  if (!spec.base.robot.empty()) ScenarioRobot(spec.base);  // a bad robot file is refused before any press
  {
    // The overrides, checked by their fields' rules; ExpandSweep applies them to every press.
    Scenario s = spec.base;
    try {
      if (o.target_force_given->count() > 0) SetScenarioField(s, "target_force_N", o.target_force, "--target-force");
      if (o.rtol_given->count() > 0) SetScenarioField(s, "rtol", o.rtol, "--rtol");
      if (o.integrator_given->count() > 0) SetScenarioField(s, "integrator", o.integrator, "--integrator");
    } catch (const ParseError& e) { throw CommandLineError(e.what()); }
    if (o.target_force_given->count() > 0) spec.target_force_N = s.target_force_N;
    if (o.rtol_given->count() > 0) spec.rtol = s.rtol;
    if (o.integrator_given->count() > 0) spec.integrator = s.integrator;
  }
  SweepOptions options;
  options.jobs = o.jobs;
  options.shard = ParseSweepShard(o.shard);
  const SweepReport r = RunSweep(spec, o.out, options);
  const SweepTable table = ReadSweepTable((std::filesystem::path(o.out) / "results.csv").string());
  const std::string summary = SummaryTable(table);
  std::ofstream(std::filesystem::path(o.out) / "summary.txt") << summary;
  fmt::print("{}", summary);
  fmt::print(
      "palpate sweep: {} runs: {} run now ({} failed), {} already done ({} rows rebuilt) in {:.1f} s; wrote "
      "{}/results.csv{}\n",
      r.total, r.ran, r.failed, r.skipped, r.rebuilt, r.wall_s, o.out,
      r.failed ? fmt::format(" and failures.csv (run the same command again to retry them)") : "");
  return r.failed ? 1 : 0;
}

int Merge(const MergeOptions& o) {
  SweepMergeReport report;
  const int n = MergeSweepResults(o.shards, o.out, o.partial, &report);
  fmt::print("palpate sweep-merge: {} rows from {} shard directories into {}/results.csv\n", n, o.shards.size(), o.out);
  if (report.missing_runs > 0)
    fmt::print(
        "palpate sweep-merge: a partial merge: {} of the {} runs have no row ({} missing{}); {}/sweep.json says so\n",
        report.missing_runs, report.runs, DescribeMissingShards(report),
        report.missing_shards.empty() ? "; unfinished shards" : "", o.out);
  return 0;
}

}  // namespace

void RegisterSweepCommands(CLI::App& app, CommandRegistry* registry) {
  static SweepCommandOptions sweep;
  auto* s = app.add_subcommand(
      "sweep",
      "run presses over the product of materials, moduli, tilts, offsets, objects and repeats in parallel; "
      "DIR/results.csv gets one row per press; resumable (runs in DIR are skipped) and shardable");
  s->add_option("--scenario", sweep.scenario_file, "base scenario YAML (diagrams/scenarios/*.yaml) for the rest")
      ->check(CLI::ExistingFile);
  s->add_option("--materials", sweep.materials,
                fmt::format("named materials, comma-separated, each once: {}", fmt::join(KnownMaterialNames(), ", ")));
  s->add_option("--moduli", sweep.moduli,
                "rubbers given by Young's modulus alone, in MPa, comma-separated, each > 0 (e.g. 0.11,0.41,1.7)");
  s->add_option("--tilts", sweep.tilts,
                "A,B poses in degrees (A about x, then B about y), separated by ';' or the option repeated, e.g. "
                "'0,0;10,-5' (A:B,C:D also read); " +
                    ScenarioFieldByName("tilt_deg").allowed + "; default the scenario's tilt_deg");
  s->add_option("--offsets", sweep.offsets,
                "X,Y offsets in mm (the object moved in the horizontal plane), separated by ';' or the option "
                "repeated, e.g. '0,0;3,-2' (X:Y,... also read); " +
                    ScenarioFieldByName("offset_mm").allowed + "; default the scenario's offset_mm");
  s->add_option("--objects", sweep.objects,
                "objects, comma-separated, each once: " + ObjectSyntaxHelp() + ", e.g. slab,sphere:20");
  s->add_option("--repeats", sweep.repeats, "presses per combination, each with its own seed (default 1)");
  s->add_option("--jobs", sweep.jobs, "presses run in parallel (default: one per core)");
  sweep.target_force_given =
      s->add_option("--target-force", sweep.target_force, "every press's: " + ScenarioFieldHelp("target_force_N"));
  sweep.integrator_given =
      s->add_option("--integrator", sweep.integrator, "every press's: " + ScenarioFieldHelp("integrator"));
  sweep.rtol_given = s->add_option("--rtol", sweep.rtol, "every press's: " + ScenarioFieldHelp("rtol"));
  sweep.robot_given =
      s->add_option("--robot", sweep.robot, "every press's: " + ScenarioFieldHelp("robot"))->check(CLI::ExistingFile);
  s->add_option("--shard", sweep.shard, "k/K: run only the runs with index % K == k-1 (e.g. a Slurm array task)");
  s->add_option("--out", sweep.out, "output directory (resumed if it holds this sweep)")->required();
  registry->Add(s, [] { return Sweep(sweep); });

  static MergeOptions merge;
  auto* m = app.add_subcommand("sweep-merge",
                               "merge the directories of a sharded sweep into one results.csv, "
                               "ordered by run index");
  m->add_option("--out", merge.out, "output directory of the merged results.csv")->required();
  m->add_option("shards", merge.shards, "the shards' --out directories")->required()->check(CLI::ExistingDirectory);
  m->add_flag("--partial", merge.partial,
              "merge even if shards are missing or unfinished (default: refused, naming the missing shards); the "
              "merged sweep.json lists what is missing");
  registry->Add(m, [] { return Merge(merge); });
}

}  // namespace palpate
