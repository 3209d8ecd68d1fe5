#pragma once
// The deploy trace (the executor's trace.csv of `palpate deploy`) read back, and the press fields a robot can know
// taken from it as diagrams/press.cc takes them from the simulated press: the hold is the last second of the
// supervisor's hold phase (the trace's "phase" column, ExecutorOptions.trace_outputs). Without a phase column (an
// older trace) or a hold phase (the run stopped before it), the hold falls back to the press's plateau: the
// one-second window of highest mean estimated force. Where the trace has the emulated world's ground truth
// (EmulatedWamBioTac's trace columns) also the true normal force and the facet tilt errors against the true object
// normal under the contact (diagrams/exploration_trace.cc): of the true facet (the links' pose) and of the facet the
// robot believes (forward kinematics of the drive-side encoders, which the cable stretch turns away).

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace palpate {

/// The trace as columns of numbers (text columns such as phase_name read as NaN).
struct DeployTrace {
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;
  /// The column, or nullptr if the trace has none of that name.
  const std::vector<double>* get(const std::string& name) const;
};

/// Reads a trace CSV with a header line. A missing or empty file gives no rows.
DeployTrace ReadDeployTrace(const std::string& path);

struct DeployPress {
  std::string final_phase = "unknown";             ///< the supervisor's phase at the last tick that ran it
  std::string supervisor_stop_reason = "unknown";  ///< its stop_reason there
  double contact_time_s = -1.0;                    ///< first row in press or hold; -1: none
  std::string hold_from = "none";                  ///< "hold_phase", "plateau" or "none"
  double window_start_s = 0.0, window_s = 0.0;
  double normal_force_est_N = 0.0;  ///< the force_N column's mean over the window
  bool has_truth = false;           ///< the emulated world's ground truth is in the trace
  double normal_force_true_N = 0.0;
  /// The true facet (links' pose) against the true object normal, over the window's rows in contact; NaN if none.
  double facet_tilt_error_deg = 0.0;
  double facet_tilt_error_encoders_deg = 0.0;  ///< the facet the robot believes (encoders' forward kinematics)
  bool reached_target = false;                 ///< |normal_force_est_N - target| <= 0.5 N
};

DeployPress AnalyzeDeployTrace(const DeployTrace& trace, double target_force_N);

}  // namespace palpate
