// palpate: the command-line program. Subcommands:
//   press       one simulated press          experiment  the seed paper's experiment (five materials)
//   graph       the exploration diagram as DOT      calibrate, features   BioTac recordings
//   deploy      the controller on the hardware-clock executor     emulator   a stand-in driver over a socket
// Run `palpate <subcommand> --help` for the options of each.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "diagrams/exploration_diagram.h"
#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "examples/palpate/commands.h"

using namespace palpate;  // NOLINT: a program's main file

namespace {

// Options shared by press-like commands: they override the scenario file's values.
struct PressOptions {
  std::string scenario_file;
  std::string material, integrator, object;
  std::vector<double> tilt, offset;
  double target_force = 0, rtol = 0, modulus = 0;
  long seed = -1;
  std::string out;
};

void AddPressOptions(CLI::App* cmd, PressOptions* o, bool with_out = true) {
  cmd->add_option("--scenario", o->scenario_file, "scenario YAML file (diagrams/scenarios/*.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--material", o->material,
                  "aluminum | neoprene_50a | polyurethane_30a | polyurethane_50oo | polyurethane_30oo");
  cmd->add_option("--modulus", o->modulus, "Young's modulus in MPa (a rubber given by modulus alone)");
  cmd->add_option("--object", o->object, ObjectSyntaxHelp());
  cmd->add_option("--tilt-deg", o->tilt, "A,B: the surface turns A degrees about the world's x axis, then B about y")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--offset-mm", o->offset, "X,Y: moves the object in the horizontal plane (mm)")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--target-force", o->target_force, "target normal force (N)");
  cmd->add_option("--integrator", o->integrator, "cvode-bdf | cvode-adams | arkode-erk | arkode-dirk | euler | rk4");
  cmd->add_option("--rtol", o->rtol, "relative tolerance");
  cmd->add_option("--seed", o->seed, "sensor seed (resting values and noise)");
  if (with_out) cmd->add_option("--out", o->out, "output directory")->required();
}

Scenario MakeScenario(const PressOptions& o) {
  Scenario s = o.scenario_file.empty() ? Scenario{} : LoadScenario(o.scenario_file);
  if (s.source.empty()) s.source = "command line";
  if (!o.material.empty()) s.material = o.material;
  if (o.modulus > 0) s.modulus_MPa = o.modulus;
  if (!o.object.empty()) s.object = o.object;
  if (o.tilt.size() == 2) s.tilt_deg[0] = o.tilt[0], s.tilt_deg[1] = o.tilt[1];
  if (o.offset.size() == 2) s.offset_mm[0] = o.offset[0], s.offset_mm[1] = o.offset[1];
  if (o.target_force > 0) s.target_force_N = o.target_force;
  if (!o.integrator.empty()) s.integrator = o.integrator;
  if (o.rtol > 0) s.rtol = o.rtol;
  if (o.seed >= 0) s.seed = static_cast<std::uint64_t>(o.seed);
  ValidateScenario(s);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"palpate: tactile exploration of object compliance (Su, Fishel, Yamamoto & Loeb 2012)"};
  app.require_subcommand(1);

  PressOptions press;
  auto* press_cmd = app.add_subcommand("press", "simulate one press; writes DIR/trace.csv and DIR/summary.json");
  AddPressOptions(press_cmd, &press);

  ExperimentOptions experiment;
  auto* exp_cmd = app.add_subcommand("experiment", "the paper's experiment: five materials from one unknown pose, "
                                                   "figures 5-11, a results table");
  exp_cmd->add_option("--out", experiment.out, "output directory")->required();
  exp_cmd->add_option("--integrator", experiment.integrator, "integrator for every press");
  exp_cmd->add_option("--materials", experiment.materials, "comma-separated subset of the five materials")
      ->delimiter(',');
  exp_cmd->add_option("--jobs", experiment.jobs, "presses run in parallel (default: one per core)");
  std::vector<double> exp_tilt, exp_offset;
  exp_cmd->add_option("--tilt-deg", exp_tilt, "A,B: the surface pose every material is pressed from (default 6,-4)")
      ->delimiter(',')
      ->expected(2);
  exp_cmd->add_option("--offset-mm", exp_offset, "X,Y: the object's offset in the horizontal plane (default 3,-2)")
      ->delimiter(',')
      ->expected(2);

  PressOptions graph;
  auto* graph_cmd = app.add_subcommand("graph", "print the exploration diagram as Graphviz DOT");
  AddPressOptions(graph_cmd, &graph, false);

  CommandRegistry extra;
  RegisterRecordingCommands(app, &extra);
  RegisterHardwareCommands(app, &extra);
  RegisterSweepCommands(app, &extra);
  RegisterPerceptionCommands(app, &extra);
  RegisterViewCommand(app, &extra);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*press_cmd) {
      const Scenario s = MakeScenario(press);
      fmt::print("palpate press: {} ({}), tilt {},{} deg, offset {},{} mm, target {} N, {}\n",
                 s.modulus_MPa > 0 ? fmt::format("E = {} MPa", s.modulus_MPa) : s.material, s.object, s.tilt_deg[0],
                 s.tilt_deg[1], s.offset_mm[0], s.offset_mm[1], s.target_force_N, s.integrator);
      const PressResult r = RunPress(s, press.out, [](double t, double total, double wall) {
        fmt::print("  t = {:5.2f} / {:5.2f} s simulated, {:5.1f} s wall\n", t, total, wall);
        std::fflush(stdout);
      });
      PrintPressLine(r.summary);
      fmt::print("wrote {}/trace.csv and {}/summary.json\n", press.out, press.out);
      return 0;
    }
    if (*exp_cmd) {
      if (exp_tilt.size() == 2) experiment.tilt_deg = {exp_tilt[0], exp_tilt[1]};
      if (exp_offset.size() == 2) experiment.offset_mm = {exp_offset[0], exp_offset[1]};
      return RunExperiment(experiment);
    }
    if (*graph_cmd) {
      const Scenario s = MakeScenario(graph);
      std::cout << BuildExplorationDiagram(s).diagram->GetGraphvizString();
      return 0;
    }
    return extra.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "palpate: error: %s\n", e.what());
    return 1;
  }
}
