#pragma once
// Scenario: everything one simulated press depends on (the seed paper's setup by default), loadable from YAML
// (diagrams/scenarios/*.yaml) and overridable from the command line.
//
//   material: polyurethane_30a      # or modulus_MPa: 1.7 (a rubber given by modulus alone)
//   object: slab                    # slab | sphere:R | cylinder:R (R in mm) | lump:R:D (rigid ball R mm at depth D)
//   tilt_deg: [10, -5]              # A about the world's x axis, then B about its y axis
//   target_force_N: 10
//
// Each field is described once, in PALPATE_SCENARIO_FIELDS below: its group, type, name, default, unit, the values
// allowed and a one-line doc. That one row declares the member of Scenario and drives the YAML loader, the checks,
// the JSON echo (sweep.json), the --help text of the options that set the field and the field table of
// docs/scenario.md (`palpate scenario-fields` prints it; a test keeps the doc in step). docs/scenario.md shows what
// adding a field takes.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "systems/controllers/exploration_controller.h"
#include "systems/sensors/biotac_sensor.h"

namespace palpate {

/// Two numbers of one field (a tilt A, B or an offset X, Y).
using ScenarioPair = std::array<double, 2>;

// F(group, type, name, default, unit, allowed, doc). `allowed` is a rule evaluated only in scenario.cc: Range(r) for
// numbers and each number of a pair (r a ValueRange), Whole(lo, hi) for integers, AnyUnsigned() for the seed,
// OneOf(list or function) for names, ObjectShape() for the object, KnotRate() for pac_knot_rate_hz, Flag() for
// true | false, RobotFile() for a robot description file (a relative path in a scenario file is taken from the
// file's folder).
#define PALPATE_SCENARIO_FIELDS(F)                                                                                  \
  F(object, std::string, material, "polyurethane_30a", "", OneOf(KnownMaterialNames),                               \
    "the object's material, one of the paper's five (used when modulus_MPa is 0)")                                  \
  F(object, double, modulus_MPa, 0.0, "MPa", Range(ValueRange{0.0, 1e6, false, true}),                              \
    "> 0: a rubber of this Young's modulus instead of the named material")                                          \
  F(object, std::string, object, "slab", "", ObjectShape(),                                                         \
    "the object's shape; R a radius in mm, D the depth of a rigid lump's centre in mm")                             \
  F(object, double, thickness_mm, 25.4, "mm", Range(ValueRange{1.0, 500.0, true, true}), "thickness of slabs")      \
  F(object, ScenarioPair, tilt_deg, (ScenarioPair{0.0, 0.0}), "deg", Range(ValueRange::Closed(-30.0, 30.0)),        \
    "the surface turned A about the world's x axis, then B about its y axis; beyond 30 the arm cannot follow")      \
  F(object, ScenarioPair, offset_mm, (ScenarioPair{0.0, 0.0}), "mm", Range(ValueRange::Closed(-50.0, 50.0)),        \
    "the object moved X, Y in the horizontal plane")                                                                \
  F(object, double, surface_gap_mm, 8.0, "mm", Range(ValueRange{0.0, 60.0, false, true}),                           \
    "depth of the surface below the skin at the nominal pressing pose: the approach must find it")                  \
  F(press, double, target_force_N, 10.0, "N", Range(ValueRange::OpenClosed(0.0, 20.0)),                             \
    "the normal force the press ramps to and holds (ExplorationSupervisorConfig::target_force_N)")                  \
  F(press, double, force_rate_N_per_s, 4.0, "N/s", Range(ValueRange::Closed(0.1, 100.0)),                           \
    "ramp of the desired force, up in the press and down in the unload")                                            \
  F(press, double, hold_s, 2.0, "s", Range(ValueRange::Closed(0.0, 600.0)), "how long the target force is held")    \
  F(press, double, duration_s, 0.0, "s", Range(ValueRange::Closed(0.0, 600.0)),                                     \
    "0: the run ends with the hold; > 0: this long, or until the supervisor is done or stopped")                    \
  F(press, double, reach_duration_s, 1.5, "s", Range(ValueRange::OpenClosed(0.0, 30.0)),                            \
    "the minimum-jerk reach from the start pose to the approach pose")                                              \
  F(press, double, approach_speed_mm_per_s, 10.0, "mm/s", Range(ValueRange::Closed(1.0, 100.0)),                    \
    "speed of the approach along the facet normal until contact")                                                   \
  F(sensor, std::uint64_t, seed, 1, "", AnyUnsigned(), "the sensor's seed: its resting values, gains and noise")    \
  F(sensor, int, patches, 800, "", Whole(50, 5000), "patches of the skin mesh the sensor reads")                    \
  F(sensor, std::string, estimator_frame, "B", "", OneOf({"B", "P"}),                                               \
    "frame of the estimator's fitted scales: B the sensor frame, P the facet frame")                                \
  F(sensor, bool, estimator_pdc_fusion, true, "", Flag(),                                                           \
    "add the fluid-pressure term to the estimated normal force; false: the electrodes alone, as in the paper")      \
  F(sensor, int, dynamics_patches, 200, "", Whole(0, 5000),                                                         \
    "patches of the coarser mesh the mechanics use: 0 the sensor's mesh, else in [50, patches]")                    \
  F(simulation, std::string, plant, "fast", "", OneOf({"fast", "simbody"}),                                         \
    "who computes the arm's link dynamics: fast (the recursion compiled from the Simbody model) or simbody itself") \
  F(simulation, std::string, robot, "", "", RobotFile(),                                                            \
    "the arm, hand and BioTac: a URDF with its .drives.yaml beside it (docs/robot-description.md); empty: the "     \
    "built-in WAM, which robots/wam7_bh280_biotac.urdf describes")                                                  \
  F(simulation, std::string, integrator, "arkode-erk3", "", OneOf(IntegratorNames),                                 \
    "the integrator of the plant (arkode-erk3: docs/integrator-choice.md)")                                         \
  F(simulation, double, rtol, 1e-3, "", Range(ValueRange{0.0, 0.1, true, true}),                                    \
    "the integrator's relative tolerance")                                                                          \
  F(simulation, double, atol, 1e-7, "", Range(ValueRange::OpenClosed(0.0, 0.1)),                                    \
    "the integrator's absolute tolerance")                                                                          \
  F(simulation, double, max_step, 0.0, "s", Range(ValueRange::Closed(0.0, 1.0)),                                    \
    "the integrator's largest step; 0: no limit")                                                                   \
  F(simulation, double, trace_rate_hz, 100.0, "Hz", Range(ValueRange::OpenClosed(0.0, 2200.0)),                     \
    "rows of trace.csv per second (the BioTac's frame rate)")                                                       \
  F(simulation, double, pac_knot_rate_hz, BioTacSensor::kDefaultKnotRateHz, "Hz", KnotRate(),                       \
    "rate of the fluid-pressure knots PAC is interpolated between; 0: the plant at every PAC sample")               \
  F(controller, double, control_rate_hz, 500.0, "Hz", Range(ValueRange::Closed(100.0, 2000.0)),                     \
    "rate of the controller's ticks")                                                                               \
  F(controller, double, servo_step_deg, 0.01, "deg", Range(ValueRange{0.0, 1.0, true, true}),                       \
    "the orientation servo's step per tick (Table 1)")                                                              \
  F(controller, double, servo_deadband_counts, 4.0, "counts", Range(ValueRange::Closed(0.0, 4095.0)),               \
    "electrode-pair difference at or below which the servo does not step")                                          \
  F(controller, bool, servo_adapt_step, true, "", Flag(),                                                           \
    "halve the servo's step when it reverses, double it after 0.5 s one way; false: Table 1's fixed step")          \
  F(controller, double, align_imbalance, ExplorationSupervisorConfig{}.align_imbalance, "",                         \
    Range(ValueRange::Closed(0.0, 2.0)),                                                                            \
    "the press's desired force waits while an electrode pair is out of balance by more than this; 0: no wait")      \
  F(controller, double, align_max_wait_s, ExplorationSupervisorConfig{}.align_max_wait_s, "s",                      \
    Range(ValueRange::Closed(0.0, 30.0)), "the longest the press waits for the facet to align")                     \
  F(controller, double, force_ki, 20.0, "1/s", Range(ValueRange::Closed(0.0, 1000.0)),                              \
    "K_I of equation 5, the force loop's integral gain")                                                            \
  F(controller, double, force_window_s, 0.5, "s", Range(ValueRange::Closed(0.01, 30.0)),                            \
    "Delta t of equation 5's windowed integral")

struct Scenario {
#define PALPATE_DECLARE_SCENARIO_FIELD(group, type, name, default_value, unit, allowed, doc) type name = default_value;
  PALPATE_SCENARIO_FIELDS(PALPATE_DECLARE_SCENARIO_FIELD)
#undef PALPATE_DECLARE_SCENARIO_FIELD

  std::string source;  ///< where it came from (file name or "defaults"), for messages; not a field
};

/// Reads a scenario file (one YAML document, a map of fields). Unknown or repeated keys, a second document, wrong
/// types and bad values throw std::invalid_argument with "FILE:LINE: field 'x': what is wrong (allowed: ...)".
Scenario LoadScenario(const std::string& path);
/// Checks every field against its allowed values and the checks between fields (dynamics_patches <= patches, a
/// lump inside its slab); throws std::invalid_argument naming the field and what is allowed.
void ValidateScenario(const Scenario& s);
/// The object shapes accepted by Scenario::object, for help texts.
std::string ObjectSyntaxHelp();

/// One field's description, as the table gives it.
struct ScenarioFieldInfo {
  std::string group, name, type, unit, allowed, default_text, doc;
};
/// Every field, in the table's order.
const std::vector<ScenarioFieldInfo>& ScenarioFields();
/// The field called `name`; throws std::invalid_argument listing the fields if there is none.
const ScenarioFieldInfo& ScenarioFieldByName(std::string_view name);
/// Sets field `name` of `s` from text as typed on a command line (a pair as "A,B"), checked against the field's
/// allowed values (and, for the object, against s's thickness). Throws ParseError naming `what` (the option), the
/// text and what is allowed; std::invalid_argument for a name that is no field.
void SetScenarioField(Scenario& s, std::string_view name, std::string_view text, std::string_view what);
/// The --help text of an option that sets field `name`: its doc, unit, allowed values and default.
std::string ScenarioFieldHelp(std::string_view name);
/// The fields of `s` as a JSON object, except those named in `except`.
nlohmann::json ScenarioToJson(const Scenario& s, const std::vector<std::string>& except = {});
/// The field table of docs/scenario.md (Markdown), made from the field table.
std::string ScenarioFieldTableMarkdown();

}  // namespace palpate
