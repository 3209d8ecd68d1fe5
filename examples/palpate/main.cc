// palpate: the command-line program. Subcommands:
//   press       one simulated press          experiment  the seed paper's experiment (five materials)
//   graph       the exploration diagram as DOT      calibrate, features   BioTac recordings
//   deploy      the controller on the hardware-clock executor     emulator   a stand-in driver over a socket
// Run `palpate <subcommand> --help` for the options of each; `palpate --version` prints the version and commit.
//
// Exit codes, the same for every command (README.md, "Exit codes"):
//   0    ok (also --help)
//   1    the run failed, or an input file (scenario, CSV, JSON, recording) is bad
//   2    the command line is wrong: an unknown or missing option, or an option value that is malformed or out of
//        range (CLI11's parse and validation errors, and a CLI::ValidationError thrown by a command)
//   3    `deploy` ended in a safe stop (a device fault, a safety limit, the watchdog, SIGINT or SIGTERM)
//   130  another command interrupted by SIGINT, 143 by SIGTERM, after flushing the output it had written
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "diagrams/exploration_diagram.h"
#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "examples/palpate/commands.h"
#include "examples/palpate/figures.h"
#include "plant/materials.h"
#include "systems/common/text_parse.h"
#include "systems/common/version.h"

using namespace palpate;  // NOLINT: a program's main file

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

// SIGINT / SIGTERM for the commands that do not handle them themselves (all but deploy and emulator): blocked in
// every thread (the threads a command starts inherit the mask), and taken by one thread that flushes every stdio
// stream, so rows already written (a sweep's results.csv, progress on stdout) reach their files, says so, and
// exits with 128 + the signal. What was written row by row and flushed (a sweep's results.csv) stays whole up to
// its last row; a file still being written through a C++ stream when the signal came may end short.
void ExitCleanlyOnSignals() {
  static sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  pthread_t thread;
  pthread_create(
      &thread, nullptr,
      [](void*) -> void* {
        int sig = 0;
        while (sigwait(&set, &sig) != 0) {}
        std::fflush(nullptr);
        std::fprintf(stderr, "palpate: %s received: stopped; output written so far is kept\n",
                     sig == SIGINT ? "SIGINT" : "SIGTERM");
        std::fflush(stderr);
        _exit(128 + sig);
      },
      nullptr);
  pthread_detach(thread);
}

// Options shared by press-like commands: each sets one scenario field, over the scenario file's value. They are
// read as text and parsed by the field's own rule (diagrams/scenario.h), so a bad value is refused, never replaced.
struct FieldOption {
  const char* option;
  const char* field;
  std::string text;
  CLI::Option* given = nullptr;
};

struct PressOptions {
  std::string scenario_file;
  std::string from_summary;  ///< a press's summary.json: its scenario is the base, as a scenario file would be
  std::vector<FieldOption> fields = {
      {"--material", "material"},     {"--modulus", "modulus_MPa"}, {"--object", "object"},
      {"--tilt-deg", "tilt_deg"},     {"--offset-mm", "offset_mm"}, {"--target-force", "target_force_N"},
      {"--integrator", "integrator"}, {"--rtol", "rtol"},           {"--seed", "seed"},
      {"--plant", "plant"},           {"--robot", "robot"}};
  std::string out;
};

void AddPressOptions(CLI::App* cmd, PressOptions* o, bool with_out = true) {
  cmd->add_option("--scenario", o->scenario_file,
                  "scenario YAML file (diagrams/scenarios/*.yaml, fields in docs/scenario.md); the options below "
                  "override its fields")
      ->check(CLI::ExistingFile);
  cmd->add_option("--from-summary", o->from_summary,
                  "a press's summary.json: run that press again, with the scenario it recorded (every field; the "
                  "options below override its fields)")
      ->check(CLI::ExistingFile)
      ->excludes("--scenario");
  for (FieldOption& f : o->fields) f.given = cmd->add_option(f.option, f.text, ScenarioFieldHelp(f.field));
  if (with_out) cmd->add_option("--out", o->out, "output directory")->required();
}

// The value of a field option, parsed by the field's rule; a bad value is a command-line error (exit 2).
void SetFromOption(Scenario& s, const char* field, const char* option, const std::string& text) {
  try {
    SetScenarioField(s, field, text, option);
  } catch (const ParseError& e) { throw CommandLineError(e.what()); }
}

Scenario MakeScenario(const PressOptions& o) {
  Scenario s = !o.from_summary.empty()   ? ScenarioFromSummary(o.from_summary)
               : o.scenario_file.empty() ? Scenario{}
                                         : LoadScenario(o.scenario_file);
  if (s.source.empty()) s.source = "command line";
  for (const FieldOption& f : o.fields)
    if (f.given->count() > 0) SetFromOption(s, f.field, f.option, f.text);
  try {
    ValidateScenario(s);
  } catch (const std::invalid_argument& e) {
    throw CommandLineError(fmt::format("the options with {}: {}", s.source, e.what()));
  }
  return s;
}

// Splits each occurrence of a list option at commas; an empty item is kept (and refused by its parser).
std::vector<std::string> SplitList(const std::vector<std::string>& occurrences) {
  std::vector<std::string> out;
  for (const std::string& text : occurrences) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = text.find(',', start);
      out.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return out;
}

// The experiment's options as given on the command line, parsed after CLI11 has split them.
struct ExperimentArguments {
  std::string integrator, tilt, offset, jobs, robot;
  std::vector<std::string> materials;
  CLI::Option *integrator_given = nullptr, *tilt_given = nullptr, *offset_given = nullptr, *jobs_given = nullptr,
              *materials_given = nullptr, *robot_given = nullptr;
};

void ParseExperimentArguments(const ExperimentArguments& a, ExperimentOptions* o) {
  Scenario s;
  s.tilt_deg = {o->tilt_deg[0], o->tilt_deg[1]};
  s.offset_mm = {o->offset_mm[0], o->offset_mm[1]};
  s.integrator = o->integrator;
  if (a.integrator_given->count() > 0) SetFromOption(s, "integrator", "--integrator", a.integrator);
  if (a.tilt_given->count() > 0) SetFromOption(s, "tilt_deg", "--tilt-deg", a.tilt);
  if (a.offset_given->count() > 0) SetFromOption(s, "offset_mm", "--offset-mm", a.offset);
  if (a.robot_given->count() > 0) SetFromOption(s, "robot", "--robot", a.robot);
  o->robot = s.robot;
  o->integrator = s.integrator;
  o->tilt_deg = {s.tilt_deg[0], s.tilt_deg[1]};
  o->offset_mm = {s.offset_mm[0], s.offset_mm[1]};
  if (a.materials_given->count() > 0) {
    for (const std::string& m : SplitList(a.materials)) {
      SetFromOption(s, "material", "--materials", m);
      if (std::find(o->materials.begin(), o->materials.end(), m) != o->materials.end())
        throw CommandLineError(
            fmt::format("--materials: '{}' is listed twice (each material is pressed once, into "
                        "its own folder)",
                        m));
      o->materials.push_back(m);
    }
  }
  if (a.jobs_given->count() > 0) {
    try {
      o->jobs = static_cast<int>(ParseInteger(a.jobs, "--jobs", 1, 1024));
    } catch (const ParseError& e) { throw CommandLineError(e.what()); }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"palpate: tactile exploration of object compliance (Su, Fishel, Yamamoto & Loeb 2012)"};
  app.require_subcommand(1);
  // `palpate --version`: "palpate 0.1.0 (commit <40 hex digits>)", the commit read at build time.
  app.set_version_flag("--version", fmt::format("palpate {} (commit {})", PalpateVersion(), PalpateGitCommit()),
                       "print the version and the git commit this program was built from, and exit");

  PressOptions press;
  auto* press_cmd = app.add_subcommand("press", "simulate one press; writes DIR/trace.csv and DIR/summary.json");
  AddPressOptions(press_cmd, &press);

  ExperimentOptions experiment;
  auto* exp_cmd = app.add_subcommand("experiment",
                                     "the paper's experiment: five materials from one unknown pose, "
                                     "figures 5-11, a results table");
  exp_cmd->add_option("--out", experiment.out, "output directory")->required();
  ExperimentArguments exp_args;
  exp_args.integrator_given =
      exp_cmd->add_option("--integrator", exp_args.integrator, "every press's: " + ScenarioFieldHelp("integrator"));
  exp_args.materials_given =
      exp_cmd->add_option("--materials", exp_args.materials,
                          fmt::format("comma-separated subset of the five materials, each once: {}; default all five",
                                      fmt::join(KnownMaterialNames(), ", ")));
  exp_args.jobs_given =
      exp_cmd->add_option("--jobs", exp_args.jobs, "presses run in parallel, in [1, 1024]; default one per core");
  exp_args.tilt_given = exp_cmd->add_option(
      "--tilt-deg", exp_args.tilt,
      fmt::format("A,B: the surface pose every material is pressed from (deg); {}; default {},{}",
                  ScenarioFieldByName("tilt_deg").allowed, experiment.tilt_deg[0], experiment.tilt_deg[1]));
  exp_args.offset_given = exp_cmd->add_option(
      "--offset-mm", exp_args.offset,
      fmt::format("X,Y: the object's offset in the horizontal plane (mm); {}; default {},{}",
                  ScenarioFieldByName("offset_mm").allowed, experiment.offset_mm[0], experiment.offset_mm[1]));

  exp_args.robot_given = exp_cmd->add_option("--robot", exp_args.robot, "every press's: " + ScenarioFieldHelp("robot"))
                             ->check(CLI::ExistingFile);

  PressOptions graph;
  auto* graph_cmd = app.add_subcommand("graph", "print the exploration diagram as Graphviz DOT");
  AddPressOptions(graph_cmd, &graph, false);

  auto* fields_cmd = app.add_subcommand("scenario-fields",
                                        "print the scenario's field table (Markdown, as in "
                                        "docs/scenario.md): name, default, unit, allowed values");

  CommandRegistry extra;
  RegisterRecordingCommands(app, &extra);
  RegisterHardwareCommands(app, &extra);
  RegisterSweepCommands(app, &extra);
  RegisterPerceptionCommands(app, &extra);
  RegisterViewCommand(app, &extra);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are CLI11 "errors" with exit code 0; every real one is a wrong command line.
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  // deploy and emulator record the signals themselves, to end their runs safely (examples/palpate/
  // hardware_commands.cc).
  if (!app.got_subcommand("deploy") && !app.got_subcommand("emulator")) ExitCleanlyOnSignals();
  try {
    if (*press_cmd) {
      const Scenario s = MakeScenario(press);
      if (!press.from_summary.empty()) PrintRerunNote(press.from_summary);
      if (!s.robot.empty()) ScenarioRobot(s);  // a bad robot file is refused before the output folder is made
      fmt::print("palpate press: {} ({}), tilt {},{} deg, offset {},{} mm, target {} N, {}\n",
                 s.modulus_MPa > 0 ? fmt::format("E = {} MPa", s.modulus_MPa) : s.material, s.object, s.tilt_deg[0],
                 s.tilt_deg[1], s.offset_mm[0], s.offset_mm[1], s.target_force_N, s.integrator);
      std::fflush(stdout);  // the first progress line, seen at once also when stdout is a file or a pipe
      const PressResult r = RunPress(s, press.out, [](double t, double total, double wall) {
        fmt::print("  t = {:5.2f} / {:5.2f} s simulated, {:5.1f} s wall\n", t, total, wall);
        std::fflush(stdout);
      });
      PrintPressLine(r.summary);
      const std::string figure =
          DrawPressFigure(press.out, fmt::format("palpate press: {}, {}", r.summary.material, s.object));
      fmt::print(
          "wrote {0}/trace.csv, {0}/summary.json{1}\n", press.out,
          figure.empty() ? fmt::format(" and {}/press.png", press.out) : fmt::format(" (no press.png: {})", figure));
      return 0;
    }
    if (*exp_cmd) {
      ParseExperimentArguments(exp_args, &experiment);
      return RunExperiment(experiment);
    }
    if (*graph_cmd) {
      const Scenario s = MakeScenario(graph);
      std::cout << BuildExplorationDiagram(s).diagram->GetGraphvizString();
      return 0;
    }
    if (*fields_cmd) {
      std::cout << ScenarioFieldTableMarkdown();
      return 0;
    }
    return extra.Run();
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "palpate: error: %s\n", e.what());
    return kExitUsage;
  } catch (const CommandLineError& e) {
    std::fprintf(stderr, "palpate: error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "palpate: error: %s\n", e.what());
    return kExitFailed;
  }
}
