#pragma once
// The palpate program's subcommands beyond `press` and `graph` (examples/palpate/main.cc).

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "diagrams/press.h"

namespace palpate {

/// A command line that is wrong in a way CLI11 cannot see: an option's value malformed or out of range, or listed
/// twice. main prints it and exits with 2, as for CLI11's own errors.
class CommandLineError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Subcommands registered by other files: each adds its CLI11 subcommand and a function to run when it was chosen.
class CommandRegistry {
 public:
  void Add(CLI::App* command, std::function<int()> run) { commands_.push_back({command, std::move(run)}); }
  /// Runs the chosen one; returns its exit code (2 if none was chosen).
  int Run() const {
    for (const auto& c : commands_)
      if (*c.first) return c.second();
    return 2;
  }

 private:
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands_;
};

struct ExperimentOptions {
  std::string out;
  std::string integrator = Scenario{}.integrator;
  std::vector<std::string> materials;
  int jobs = 0;  ///< 0: one per core
  /// The one surface pose every material is pressed from, unknown to the controller (Scenario's tilt_deg and
  /// offset_mm). One pose for all five, so that the figures and the table compare materials, not poses: the
  /// wrist cables' stretch along the facet normal, most of the encoder indentation, changes with the pose.
  std::array<double, 2> tilt_deg{6.0, -4.0};
  std::array<double, 2> offset_mm{3.0, -2.0};
  std::string robot;  ///< Scenario::robot of every press (empty: the built-in WAM)
};

/// `palpate experiment`: the five materials, from an orientation the controller does not know.
int RunExperiment(const ExperimentOptions& options);
/// One line per press: material, forces, indentation, PDC, E17, the compliance index, realtime factor and how the
/// press ended (the phase it ended in, or the supervisor's stop reason).
void PrintPressLine(const PressSummary& s);
/// Before `press --from-summary FILE` runs: which build first ran that press, and a note when this build is
/// another commit (or either is unknown or had uncommitted changes), where the numbers may differ.
void PrintRerunNote(const std::string& summary_path);
/// `palpate calibrate`, `palpate features` (examples/palpate/recording_commands.cc).
void RegisterRecordingCommands(CLI::App& app, CommandRegistry* registry);
/// `palpate deploy`, `palpate emulator` (examples/palpate/hardware_commands.cc).
void RegisterHardwareCommands(CLI::App& app, CommandRegistry* registry);
/// `palpate sweep`, `palpate sweep-merge` (examples/palpate/sweep_commands.cc).
void RegisterSweepCommands(CLI::App& app, CommandRegistry* registry);
/// `palpate classify` (examples/palpate/perception_commands.cc).
void RegisterPerceptionCommands(CLI::App& app, CommandRegistry* registry);
/// `palpate view` (examples/palpate/view_command.cc).
void RegisterViewCommand(CLI::App& app, CommandRegistry* registry);
/// The page `palpate view DIR` writes, DIR/view.html; returns its path. Throws std::runtime_error as the command.
std::string WriteViewPage(const std::string& dir);

}  // namespace palpate
