#pragma once
// Scenario: everything one simulated press depends on (the seed paper's setup by default), loadable from YAML
// (diagrams/scenarios/*.yaml) and overridable from the command line. Errors name the file, line and field.
//
//   material: polyurethane_30a      # or modulus_MPa: 1.7 (a rubber given by modulus alone)
//   object: slab                    # slab | sphere:R | cylinder:R (R in mm) | lump:R:D (rigid ball R mm at depth D)
//   tilt_deg: [10, -5]              # A about the world's x axis, then B about its y axis
//   offset_mm: [3, -2]              # moves the object in the horizontal plane
//   target_force_N: 10
//   seed: 1
//   integrator: arkode-erk
//   rtol: 1.0e-6
//   ...                             # see Scenario's fields below for the rest

#include <string>
#include <vector>

#include "systems/controllers/exploration_controller.h"
#include "systems/sensors/biotac_sensor.h"

namespace palpate {

struct Scenario {
  // The object (the world's secret: the controller is not told any of this).
  std::string material = "polyurethane_30a";
  double modulus_MPa = 0.0;           ///< > 0: a rubber of this Young's modulus instead of a named material
  std::string object = "slab";        ///< slab | sphere:R | cylinder:R | lump:R:D  (mm)
  double thickness_mm = 25.4;         ///< of slabs
  double tilt_deg[2] = {0.0, 0.0};
  double offset_mm[2] = {0.0, 0.0};
  /// Depth of the object's surface below the skin at the nominal pressing pose (mm): the approach must find it.
  double surface_gap_mm = 8.0;

  // The press.
  double target_force_N = 10.0;
  double force_rate_N_per_s = 4.0;
  double hold_s = 2.0;
  /// 0: until the hold ends (reach + approach + press + hold; the limit allows for the align waits, at most 40 s).
  /// > 0: this long, or until the supervisor is done (unloaded and retracted) or stopped.
  double duration_s = 0.0;

  // The sensor and the estimator.
  std::uint64_t seed = 1;
  int patches = 800;
  /// Frame of the estimator's scales, "B" (the sensor frame) or "P" (the facet frame), fitted on the simulated force
  /// plate. P fits the plate better along the long axis (7.6% vs 12.4% of range, issue 5), but it reads the wrap of an
  /// object around the fingertip as a tangential force (-0.6 N on aluminium, -1.3 N on 30 00 at 8 N), which the force
  /// loop then servoes away: from a tilted hard surface (10, -5 deg) that pushed the finger off and lost the press.
  /// So the controller's estimator uses B by default.
  std::string estimator_frame = "B";
  /// Add the fluid-pressure term to the estimator's normal force (ForceCalibration::pdc_knee, AddPdcFusion): the
  /// electrodes alone, calibrated on a rigid plate, read the soft samples' load low (true / estimated at hold: 1.03
  /// aluminium, 1.14 neoprene, 1.3 30A, 1.6 50 00, 1.8 30 00); with it 1.03-1.16 on all five (palpate experiment,
  /// 2026-12-17). false: the seed paper's estimator alone.
  bool estimator_pdc_fusion = true;
  /// Patches of the coarser mesh the mechanics use (WamBioTacPlantConfig::dynamics_patches); 0: the sensor's mesh.
  /// 200 keeps the press's forces within about 1% of the fine mesh's at a quarter of the cost per right-hand side.
  int dynamics_patches = 200;

  // The simulation.
  /// Who computes the arm's link dynamics (WamMultibodyOptions::dynamics): simbody (Simbody's realization, the
  /// reference) | fast (the recursion compiled from the same Simbody model).
  std::string plant = "simbody";
  std::string integrator = "arkode-erk";
  double rtol = 1e-5;
  double atol = 1e-7;
  double max_step = 0.0;
  double trace_rate_hz = 100.0;  ///< rows of trace.csv per second (the BioTac's frame rate)
  /// The BioTac's PAC samples (2200 Hz) are interpolated between the plant's fluid pressure and its rate read at this
  /// rate (BioTacSensor's pressure knots; 500 Hz: at the controller's ticks); 0: the plant is evaluated at every
  /// PAC sample, which costs a contact solve at each (about 1.4x the time of a press on the soft materials). The
  /// knots cost nothing extra only where they fall on the controller's ticks: with another control_rate_hz, pick a
  /// knot rate that divides it (a knot between ticks is a contact solve at an interpolated state).
  double pac_knot_rate_hz = BioTacSensor::kDefaultKnotRateHz;

  // The controller (ExplorationControllerConfig defaults, tuned in diagrams/exploration_diagram.cc).
  double control_rate_hz = 500.0;
  double servo_step_deg = 0.01;
  double servo_deadband_counts = 4.0;
  /// The press's wait for the facet to align (ExplorationSupervisorConfig::align_imbalance and align_max_wait_s):
  /// F_des stops rising while an electrode pair's relative imbalance exceeds align_imbalance, for at most
  /// align_max_wait_s per press. 0 disables the wait. summary.json's align.paused_s says how long a press waited.
  double align_imbalance = ExplorationSupervisorConfig{}.align_imbalance;
  double align_max_wait_s = ExplorationSupervisorConfig{}.align_max_wait_s;
  /// K_I of equation 5 (1/s). With the windowed integral (0.5 s) and the feedforward, the static loop gain is
  /// 1 + K_F + K_I window, and the static error (F_needed - F_des) / (that gain) where the estimate reads below the
  /// force the arm must apply. With the electrodes alone (estimator_pdc_fusion false) the soft samples need more: at
  /// 20 a press on polyurethane_30oo held 8.95 N estimated, at 40 9.39 N. With the PDC fusion the estimate reads
  /// them within ~15% and 20 holds 9.95 N, while 40 made the same press oscillate between 6.4 and 19.8 N estimated
  /// (the fused estimate's slope on soft samples is twice the electrodes'). Measured with palpate press, 2026-12-17.
  double force_ki = 20.0;
  /// Delta t of equation 5's windowed integral (s). The windowed PI leaves a static error of
  /// (F_needed - F_des) / (1 + K_F + K_I Delta t) where the estimate reads below the force the arm must apply (the
  /// soft samples): on 30 00 2 s held 9.66 N estimated and 1 s 9.46 N where 0.5 s holds 9.0 N, but both 1 s and 2 s
  /// lost the press on aluminium tilted (10, -5) deg (the facet's edge touches first and reads low; the loop drives
  /// the true force past 30 N and the finger rolls off), which 0.5 s holds at 9.84 N. Measured with palpate press.
  double force_window_s = 0.5;

  std::string source;  ///< where it came from (file name or "defaults"), for messages
};

/// Reads a scenario file; unknown keys, wrong types and bad values throw std::invalid_argument with
/// "FILE:LINE: field 'x': what is wrong (allowed: ...)".
Scenario LoadScenario(const std::string& path);
/// Checks the values (names, ranges); throws std::invalid_argument naming the field and what is allowed.
void ValidateScenario(const Scenario& s);
/// The object shapes accepted by Scenario::object, for help texts.
std::string ObjectSyntaxHelp();

}  // namespace palpate
