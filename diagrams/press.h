#pragma once
// One press of the seed paper's experiment, simulated: build the exploration diagram from a Scenario, simulate it,
// write DIR/trace.csv as it goes and DIR/summary.json at the end.

#include <functional>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "diagrams/exploration_diagram.h"
#include "diagrams/scenario.h"
#include "systems/analysis/simulator.h"

namespace palpate {

/// The fields of summary.json. Forces at hold are means over the last second of the hold (or all of
/// it if shorter), in the facet frame P: normal = along z_P (what the controller regulates), lateral = along x_P
/// (across the finger, the paper's "X force"), axial tangential = along x_B (the BioTac's long axis, the paper's
/// ~4 N at 10 N from the 30-degree facet).
struct PressSummary {
  std::string material;
  std::string object;
  double modulus_MPa = 0;
  double tilt_deg[2] = {0, 0};
  double offset_mm[2] = {0, 0};
  double target_force_N = 0;
  bool reached_target = false;
  /// From contact to 95% of the target (estimated force; the band of reached_target at 10 N and PressFeatures'
  /// target_tolerance); -1 if never.
  double time_to_target_s = -1;
  double contact_time_s = -1;
  /// How the press aligned the facet: the seed paper explains its soft samples' slower rise by the fingertip
  /// re-aligning on them, so these say how long the ramp waited and how far the servo turned.
  struct Align {
    /// Time from contact to the hold during which F_des did not rise (the supervisor's align wait,
    /// ExplorationSupervisorConfig::align_imbalance); -1 when the trace has no F_des (a deployed press's).
    double paused_s = -1;
    /// |d beta| + |d gamma| summed over the trace's rows (the servo's corrections as sampled at the trace rate;
    /// back-and-forth steps within one row cancel): during the press phase, and during the hold.
    double servo_turn_press_deg = 0, servo_turn_hold_deg = 0;
  } align;
  struct Hold {
    double normal_force_true_N = 0, normal_force_est_N = 0, lateral_force_true_N = 0, axial_tangential_true_N = 0;
    double facet_tilt_error_deg = 0;  ///< true facet normal (link side) vs the true surface normal under the contact
    double facet_tilt_error_encoders_deg = 0;  ///< the encoders' facet normal vs the same (adds the cable stretch)
    double duration_s = 0;
  } hold;
  double indentation_encoder_mm = 0;        ///< facet travel along its normal since contact, from the encoders
  double indentation_encoder_at_5N_mm = 0;  ///< the same at 5 N estimated: a line over 4-6 N of the press (press.cc)
  double object_indentation_true_mm = 0;
  double pdc_rise_counts = 0, e17_drop_counts = 0, e7_10_drop_counts = 0;
  /// The compliance index of the press (systems/perception/compliance_index.h, higher = softer), of its features
  /// as trace.csv holds them (ExplorationTrace::AsWritten): the number `palpate features` gives for the trace and
  /// a sweep's compliance_index column. NaN (null in summary.json) if the press gave no measurable index.
  double compliance_index = std::numeric_limits<double>::quiet_NaN();
  std::string final_phase, stop_reason;
  struct Sim {
    double simulated_s = 0, wall_s = 0, realtime_factor = 0;
    std::string integrator;
    long steps = 0, rhs_evals = 0, rejected_steps = 0, restarts = 0;
  } sim;
};

nlohmann::json ToJson(const PressSummary& s);
/// The build a result came from, for summary.json: {"version": ..., "commit": ...} (systems/common/version.h).
nlohmann::json BuildProvenanceJson();
/// The scenario a summary.json's press ran with (its "scenario" object, every field of the field table), for `palpate
/// press --from-summary`. Throws std::invalid_argument naming the file and the field ("FILE: field 'scenario.rtol':
/// ...") for a file that is not JSON, a missing, unknown or mistyped field, or a value its field does not allow.
/// `build` (optional) receives the summary's "palpate" object (null if it has none).
Scenario ScenarioFromSummary(const std::string& path, nlohmann::json* build = nullptr);
/// Summarizes trace rows (also used for traces of deployed presses).
PressSummary Summarize(const Scenario& s, const std::vector<TraceRow>& rows);

/// Progress callback: simulated time, total, wall seconds so far.
using PressProgress = std::function<void(double t, double t_total, double wall_s)>;

struct PressResult {
  PressSummary summary;
  std::vector<TraceRow> rows;
};

/// The simulator settings of a scenario (integrator, tolerances, maximum step).
SimulatorOptions PressSimulatorOptions(const Scenario& s);

/// Called about every 0.25 s of simulated time and once at the end: simulated time, the end the run is heading for
/// (the hold's end once known), and the supervisor's phase (an ExplorationPhase as a number).
using PressChunkCallback = std::function<void(double t, double end, double phase)>;

/// Simulates an initialized press to its end: the supervisor done or stopped, the end of the hold (automatic
/// duration, s.duration_s 0) or e.duration_s. RunPress and press_benchmark both run this.
void AdvancePress(const Scenario& s, const ExplorationDiagram& e, Simulator& sim,
                  const PressChunkCallback& chunk = nullptr);

/// Runs one press. out_dir empty: nothing written; else DIR/trace.csv, DIR/view.json and DIR/summary.json: ToJson
/// of the summary, the fully resolved scenario ("scenario", every field), its "seed" and the build it ran on
/// ("palpate", BuildProvenanceJson), so that `palpate press --from-summary DIR/summary.json` runs it again. Throws std::runtime_error (with the time and block) if the
/// simulation fails; the trace up to that point is on disk.
PressResult RunPress(const Scenario& s, const std::string& out_dir, const PressProgress& progress = nullptr);

}  // namespace palpate
