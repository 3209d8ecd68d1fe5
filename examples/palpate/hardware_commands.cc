// `palpate deploy` (the exploration controller on the hardware-clock executor, against the emulated robot or a
// driver over the bridge socket) and `palpate emulator` (a stand-in driver: palpate's plant and sensor model served
// over that socket; the world, object and pose, belongs to the emulator, as it would to the real world).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "diagrams/exploration_diagram.h"
#include "diagrams/scenario.h"
#include "examples/palpate/commands.h"
#include "examples/palpate/option_checks.h"
#include "hardware/bridge_device.h"
#include "hardware/bridge_server.h"
#include "hardware/deploy_trace.h"
#include "hardware/deployment_diagram.h"
#include "hardware/emulated/emulated_wam_biotac.h"
#include "hardware/emulated/emulator_session.h"
#include "hardware/hardware_clock_executor.h"
#include "hardware/realtime_platform.h"
#include "hardware/replay_tactile_device.h"
#include "plant/wam_biotac_plant.h"
#include "systems/controllers/exploration_supervisor.h"
#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

// `palpate deploy`'s exit code when the run ended in a safe stop (executor.stop_reason in summary.json): a fault,
// a limit, the watchdog, or SIGINT / SIGTERM.
constexpr int kSafeStopExitCode = 3;

// The longest deploy and emulator session (s): a press takes seconds; anything near this is a mistyped value.
constexpr double kMaxDeployS = 3600.0;
constexpr double kMaxEmulatorS = 86400.0;

// SIGINT and SIGTERM recorded (not fatal) for as long as the command runs, so that what it wrote is finished:
// the executor's loop and the emulator's poll the flag.
class CommandSignals {
 public:
  CommandSignals() { realtime::StopSignals::Install(); }
  ~CommandSignals() { realtime::StopSignals::Restore(); }
  CommandSignals(const CommandSignals&) = delete;
  CommandSignals& operator=(const CommandSignals&) = delete;
  static int received() { return realtime::StopSignals::Received(); }
  static const char* Name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }
};

struct WorldOptions {
  std::string material = "polyurethane_30a";
  std::vector<double> tilt, offset;
  std::string integrator;  ///< empty: the scenario's (as the simulated press)
  std::string robot;       ///< empty: the built-in WAM; else a URDF (Scenario::robot)
};

// A deploy option that sets one scenario field, over the scenario file's value (as `palpate press`'s): read as
// text and parsed by the field's own rule (diagrams/scenario.h), so a bad value is refused, never replaced.
struct DeployField {
  const char* option;
  const char* field;
  const char* prefix;  ///< what the field means to a deploy, before the field's own help
  std::string text;
  CLI::Option* given = nullptr;
};

struct DeployOptions {
  std::string device = "emulated";
  std::string tactile = "device";
  std::string scenario_file;
  std::string calibration;
  double duration = 12.0;
  std::string out;
  double period_ms = 2.0;
  bool lockstep = false;
  double max_lag_ms = EmulatedWamBioTacConfig{}.max_lag_s * 1e3;
  std::string truth;  ///< bridge: the driver's ground-truth CSV (`palpate emulator --truth-csv`), merged by drv_t_s
  std::vector<DeployField> fields = {
      {"--target-force", "target_force_N", ""},
      {"--seed", "seed", "the emulated sensor and the simulated force-plate calibration: "},
      {"--material", "material", "emulated world: "},
      {"--tilt-deg", "tilt_deg", "emulated world: "},
      {"--offset-mm", "offset_mm", "emulated world: "},
      {"--integrator", "integrator", "emulated world: "},
      {"--robot", "robot", "the robot deployed (its gravity model and torque limits, and the emulated arm): "}};
  CLI::Option *duration_given = nullptr, *period_given = nullptr;
};

// A client says hello as soon as it connects; one silent this long is dropped (BridgeServer::Accept).
constexpr double kHelloTimeoutS = 0.5;

struct EmulatorOptions {
  std::string socket;
  double max_s = 120.0;
  double accept_s = 60.0;  ///< how long to wait for a client
  double max_lag_ms = EmulatedWamBioTacConfig{}.max_lag_s * 1e3;
  bool lockstep = false;
  std::string truth_csv;
  WorldOptions world;
};

Scenario WorldScenario(const WorldOptions& w) {
  Scenario s;
  s.material = w.material;
  if (w.tilt.size() == 2) s.tilt_deg[0] = w.tilt[0], s.tilt_deg[1] = w.tilt[1];
  if (w.offset.size() == 2) s.offset_mm[0] = w.offset[0], s.offset_mm[1] = w.offset[1];
  if (!w.integrator.empty()) s.integrator = w.integrator;
  s.robot = w.robot;
  ValidateScenario(s);
  return s;
}

// The emulated world of a scenario: the same plant the simulated press uses, started at the same pose.
std::unique_ptr<EmulatedWamBioTac> MakeEmulated(const Scenario& s, bool lockstep,
                                                double max_lag_s = EmulatedWamBioTacConfig{}.max_lag_s,
                                                double arm_period_s = EmulatedWamBioTacConfig{}.arm_period_s) {
  const ExplorationDiagram sim = BuildExplorationDiagram(s);  // for its plant configuration
  EmulatedWamBioTacConfig c;
  c.plant = std::make_shared<WamBioTacPlantConfig>(sim.plant->config());
  c.sensor.seed = s.seed;
  c.pac_knot_rate_hz = s.pac_knot_rate_hz;
  c.simulator.integrator = s.integrator;
  c.simulator.rtol = s.rtol;
  c.simulator.atol = s.atol;
  c.simulator.max_step = s.max_step;
  c.lockstep = lockstep;
  c.max_lag_s = max_lag_s;
  c.arm_period_s = arm_period_s;
  return std::make_unique<EmulatedWamBioTac>(std::move(c));
}

void AddWorldOptions(CLI::App* cmd, WorldOptions* w) {
  cmd->add_option("--material", w->material, "the emulated object's material");
  cmd->add_option("--tilt-deg", w->tilt, "A,B: the emulated surface's tilt")
      ->delimiter(',')
      ->expected(2)
      ->check(NumberIn(ValueRange::Any()));
  cmd->add_option("--offset-mm", w->offset, "X,Y: the emulated object's offset")
      ->delimiter(',')
      ->expected(2)
      ->check(NumberIn(ValueRange::Any()));
  cmd->add_option("--integrator", w->integrator,
                  "the emulated world's integrator (default: the scenario's, as `palpate press` uses)");
  cmd->add_option("--robot", w->robot, ScenarioFieldHelp("robot"))->check(CLI::ExistingFile);
}

// The driver's ground truth (ServeEmulator's truth CSV: drv_t_s and the emulated world's trace columns) merged into
// the deploy trace row by row, matched on the time stamp of the arm state each tick read (BridgeDevice's drv_t_s
// column), so that AnalyzeDeployTrace finds the true force and normals as in an emulated run. The driver renames
// the file into place when its session ends (at our stop record): wait a little for it. Returns what it did.
nlohmann::json MergeDriverTruth(const std::string& path, double period_s, DeployTrace* trace) {
  nlohmann::json j = {{"path", path}};
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!std::filesystem::exists(path) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const DeployTrace truth = ReadDeployTrace(path);
  const std::vector<double>* key = truth.get("drv_t_s");
  const std::vector<double>* drv = trace->get("drv_t_s");
  if (truth.rows == 0 || key == nullptr || drv == nullptr) {
    j["merged"] = false;
    j["why"] =
        truth.rows == 0 ? "no truth rows (the driver wrote none, or not within 5 s of our stop)" : "no drv_t_s column";
    return j;
  }
  const std::vector<double>& keys = *key;
  const std::vector<double>& stamps = *drv;  // matched before any column is added to *trace
  std::vector<long> match(trace->rows, -1);
  long matched = 0;
  for (std::size_t i = 0; i < trace->rows; ++i) {
    const auto it = std::lower_bound(keys.begin(), keys.end(), stamps[i] - 0.25 * period_s);
    if (it != keys.end() && std::abs(*it - stamps[i]) <= 0.25 * period_s) {
      match[i] = static_cast<long>(it - keys.begin());
      ++matched;
    }
  }
  for (const auto& [name, values] : truth.columns) {
    if (name == "drv_t_s") continue;
    std::vector<double> column(trace->rows, std::nan(""));
    for (std::size_t i = 0; i < trace->rows; ++i)
      if (match[i] >= 0) column[i] = values[static_cast<std::size_t>(match[i])];
    trace->columns[name] = std::move(column);
  }
  j["merged"] = true;
  j["truth_rows"] = truth.rows;
  j["matched_rows"] = matched;
  j["trace_rows"] = trace->rows;
  return j;
}

// The scenario fields a deploy cannot use, by what makes them unusable. The world's fields describe the simulated
// world, which a deploy has only on the emulated device; the sensor model's pick the emulated sensor and the
// simulated force-plate calibration; the estimator's choose how that calibration is fitted (a calibration file
// brings its own frame and fusion). The trace of a deploy has a row every tick, whatever trace_rate_hz says.
const std::vector<std::string>& WorldFields() {
  static const std::vector<std::string> f = {
      "material",         "modulus_MPa", "object",     "thickness_mm", "tilt_deg", "offset_mm", "surface_gap_mm",
      "dynamics_patches", "plant",       "integrator", "rtol",         "atol",     "max_step",  "pac_knot_rate_hz"};
  return f;
}
const std::vector<std::string> kSensorModelFields = {"seed", "patches"};
const std::vector<std::string> kEstimatorFields = {"estimator_frame", "estimator_pdc_fusion"};

// Refuses field `name` where it was set: by its option (a command-line error, exit 2) or by the scenario file with a
// value other than the default (the file cannot be used so, exit 1).
void RefuseField(const DeployOptions& o, const Scenario& from_file, const std::string& name, const std::string& why) {
  for (const DeployField& f : o.fields)
    if (f.field == name && f.given->count() > 0) throw CommandLineError(fmt::format("{}: {}", f.option, why));
  if (o.scenario_file.empty()) return;
  const nlohmann::json given = ScenarioToJson(from_file), defaults = ScenarioToJson(Scenario{});
  if (given.at(name) != defaults.at(name))
    throw std::runtime_error(
        fmt::format("scenario '{}': field '{}' = {}: {}", o.scenario_file, name, given.at(name).dump(), why));
}

// The deploy's scenario: the file's fields, then the options over them, checked; the fields the chosen devices and
// calibration leave unused are refused (RefuseField), so that nothing given is silently ignored.
Scenario DeployScenario(const DeployOptions& o, bool bridge, bool calibration_file) {
  Scenario from_file = o.scenario_file.empty() ? Scenario{} : LoadScenario(o.scenario_file);
  Scenario s = from_file;
  if (s.source.empty()) s.source = "command line";
  for (const DeployField& f : o.fields) {
    if (f.given->count() == 0) continue;
    try {
      SetScenarioField(s, f.field, f.text, f.option);
    } catch (const ParseError& e) { throw CommandLineError(e.what()); }
  }
  try {
    ValidateScenario(s);
  } catch (const std::invalid_argument& e) {
    throw CommandLineError(fmt::format("the options with {}: {}", s.source, e.what()));
  }
  RefuseField(o, from_file, "trace_rate_hz",
              "a deploy's trace has a row every control tick (--period-ms); the field has no effect on it");
  if (bridge) {
    for (const std::string& name : WorldFields())
      RefuseField(o, from_file, name,
                  "describes the simulated world, and with --device bridge:PATH the world is the driver's (a real "
                  "robot's, or `palpate emulator`'s, which takes it)");
  }
  if (calibration_file) {
    for (const std::string& name : kEstimatorFields)
      RefuseField(o, from_file, name,
                  "chooses how the simulated force-plate calibration is fitted; --calibration gives the calibration "
                  "(its own frame and PDC fusion)");
    if (bridge)
      for (const std::string& name : kSensorModelFields)
        RefuseField(o, from_file, name,
                    "picks the simulated sensor (the emulated one and the simulated calibration's); with --device "
                    "bridge:PATH and --calibration there is none");
  }
  return s;
}

// The deploy's tactile device when it is not the --device's own: "replay:FILE.csv".
struct TactileChoice {
  bool replay = false;
  std::string path;
};

TactileChoice ParseTactile(const std::string& text) {
  if (text == "device") return {};
  if (text.rfind("replay:", 0) == 0 && text.size() > 7) return {true, text.substr(7)};
  throw CLI::ValidationError("--tactile",
                             fmt::format("'{}' is not a tactile source: use device or replay:FILE.csv", text));
}

nlohmann::json CalibrationJson(const ForceCalibration& c) {
  nlohmann::json j = {{"S", {c.S.x(), c.S.y(), c.S.z()}},
                      {"frame", c.frame == ForceCalibration::Frame::kFacet ? "P" : "B"},
                      {"pdc_fusion", c.has_pdc_fusion()}};
  if (c.has_pdc_fusion()) {
    j["pdc_knee_counts"] = c.pdc_knee;
    j["pdc_scale_N_per_count"] = c.pdc_scale;
  }
  if (!c.sensor_id.empty()) j["sensor_id"] = c.sensor_id;
  if (!c.fitted_from.empty()) j["fitted_from"] = c.fitted_from;
  return j;
}

int Deploy(const DeployOptions& o) {
  const CommandSignals signals;  // a signal from here on ends the run in a safe stop, with its trace written
  if (o.device != "emulated" && (o.device.rfind("bridge:", 0) != 0 || o.device.size() == 7))
    throw CLI::ValidationError("--device", fmt::format("'{}' is not a device: use emulated or bridge:PATH", o.device));
  const bool is_bridge = o.device != "emulated";
  const TactileChoice tactile_choice = ParseTactile(o.tactile);
  // Everything the run reads is read and checked before anything is written: a bad input leaves no output folder.
  const Scenario s = DeployScenario(o, is_bridge, !o.calibration.empty());
  const double duration = o.duration_given->count() > 0 ? o.duration : s.duration_s > 0.0 ? s.duration_s : o.duration;
  const double period_ms = o.period_given->count() > 0 ? o.period_ms : 1e3 / s.control_rate_hz;
  std::unique_ptr<ReplayTactileDevice> replay;
  if (tactile_choice.replay) {
    ReplayOptions r;
    // In lockstep the ticks run at the world's pace, not the wall clock's: the recording follows the ticks.
    if (o.lockstep) r.read_period_s = period_ms * 1e-3;
    replay = std::make_unique<ReplayTactileDevice>(tactile_choice.path, r);
  }
  ForceEstimatorConfig estimator;
  nlohmann::json calibration_json;
  if (!o.calibration.empty()) {
    estimator.calibration = ForceCalibration::Load(o.calibration);
    calibration_json = CalibrationJson(estimator.calibration);
    calibration_json["source"] = "file";
    calibration_json["path"] = o.calibration;
  } else {
    // The scales fitted on the simulated force plate for the scenario's sensor (as `palpate press` uses).
    estimator.calibration = SensorCalibration(s);
    calibration_json = CalibrationJson(estimator.calibration);
    calibration_json["source"] = "simulated force plate";
    calibration_json["path"] = nullptr;
    calibration_json["seed"] = s.seed;
    calibration_json["patches"] = s.patches;
  }
  std::filesystem::create_directories(o.out);
  std::shared_ptr<const RobotModel> model;
  auto controller = BuildControllerForDeployment(s, &model);
  auto diagram = BuildDeploymentDiagram(std::move(controller), DeploymentPorts{}, estimator);

  std::unique_ptr<EmulatedWamBioTac> emulated;
  std::unique_ptr<BridgeDevice> bridge;
  ArmDevice* arm = nullptr;
  TactileDevice* tactile = nullptr;
  if (o.device == "emulated") {
    // The emulated WAM runs at the control period, as libbarrett's loop clocks the real one: in lockstep each tick
    // then advances the world by exactly its own period (a 2 ms arm under a 1 ms loop ran the world at twice the
    // controller's time), and in real time each command starts one step.
    emulated = MakeEmulated(s, o.lockstep, o.max_lag_ms * 1e-3, period_ms * 1e-3);
    arm = emulated.get();
    tactile = emulated.get();
  } else {
    BridgeDeviceOptions b;
    b.socket_path = o.device.substr(7);
    b.period_s = period_ms * 1e-3;
    // Lockstep: the driver's world advances one period per command, as slowly as it must; each tick waits for its
    // state for up to a second (a wall-clock arm timeout of 20 ms would call a slow world step a dead driver), and
    // the stale-frame check counts ticks, which are the world's periods. The handshake checks the driver agrees.
    b.lockstep = o.lockstep;
    bridge = std::make_unique<BridgeDevice>(b);
    arm = bridge.get();
    tactile = bridge.get();
  }
  if (replay) tactile = replay.get();
  const WamConfig robot = ScenarioRobot(s);
  DhRobotModel gravity(robot);
  ExecutorOptions options;
  options.period_s = period_ms * 1e-3;
  options.trace_csv_path = (std::filesystem::path(o.out) / "trace.csv").string();
  options.force_output = "force_P";
  options.safety = SafetyLimits::ForWam(robot);  // the torque limits and hold gains of the robot deployed
  // The supervisor's phase and stop reason, numbers and names, as `palpate press` traces them: the hold is taken
  // from the hold phase below.
  options.trace_outputs = {{"phase", &PhaseName},
                           {"stop_reason", static_cast<const char* (*)(double)>(&StopReasonName)}};
  if (o.lockstep) {
    options.overrun_policy = OverrunPolicy::kCatchUp;
    options.watchdog_timeout_s = 2.0;
  }
  // Progress about once a second, printed from the executor's calling thread (never from the real-time one):
  // the controller's time, the supervisor's phase and the estimated force, as `palpate press` reports its time.
  options.progress = [](const ExecutorProgress& p) {
    fmt::print("  t = {:5.2f} / {:5.2f} s, phase {}{}, force {:5.2f} N estimated\n", p.t_s, p.duration_s,
               p.num_outputs > 0 ? PhaseName(p.outputs[0]) : "unknown", p.stopping ? " (safe stop)" : "", p.force_N);
    std::fflush(stdout);
  };
  options.progress_period_s = 1.0;
  TraceSource* trace_source = emulated ? static_cast<TraceSource*>(emulated.get()) : bridge.get();
  HardwareClockExecutor executor(*diagram, {arm, tactile, &gravity, trace_source}, options);
  fmt::print("palpate deploy: {}{} at {} ms for {} s{}, target {} N, calibration {}\n", o.device,
             replay ? ", tactile " + replay->name() : std::string(), period_ms, duration,
             o.lockstep ? " (lockstep)" : "", s.target_force_N,
             o.calibration.empty() ? fmt::format("the simulated force plate's (seed {})", s.seed) : o.calibration);
  std::fflush(stdout);
  const ExecutorStats stats = executor.Run(duration);

  nlohmann::json j;
  j["device"] = o.device;
  j["tactile"] = replay ? replay->name() : o.device;
  if (replay)
    j["replay"] = {{"path", tactile_choice.path},
                   {"frames", replay->num_frames()},
                   {"frames_played", replay->frames_played()},
                   {"paced_by_ticks", o.lockstep}};
  j["material"] = o.device == "emulated" ? s.material : "unknown (the driver's world)";
  if (!is_bridge) {
    j["tilt_deg"] = {s.tilt_deg[0], s.tilt_deg[1]};
    j["offset_mm"] = {s.offset_mm[0], s.offset_mm[1]};
  }
  j["target_force_N"] = s.target_force_N;
  j["seed"] = s.seed;
  j["duration_s"] = duration;
  j["period_ms"] = period_ms;
  j["lockstep"] = o.lockstep;
  j["scenario_file"] = o.scenario_file.empty() ? nlohmann::json() : nlohmann::json(o.scenario_file);
  // The resolved scenario, without the fields this deploy did not use (the world's on a bridge).
  j["scenario"] = ScenarioToJson(s, is_bridge ? WorldFields() : std::vector<std::string>{});
  j["calibration"] = calibration_json;
  j["robot"] = s.robot.empty() ? "built-in WAM" : s.robot;
  DeployTrace trace = ReadDeployTrace(options.trace_csv_path);
  if (bridge && !o.truth.empty()) j["truth"] = MergeDriverTruth(o.truth, options.period_s, &trace);
  const DeployPress press = AnalyzeDeployTrace(trace, s.target_force_N);
  j["final_phase"] = press.final_phase;
  j["supervisor_stop_reason"] = press.supervisor_stop_reason;
  j["contact_time_s"] = press.contact_time_s;
  nlohmann::json hold = {{"from", press.hold_from},
                         {"normal_force_est_N", press.normal_force_est_N},
                         {"window_start_s", press.window_start_s},
                         {"window_s", press.window_s}};
  if (press.has_truth) {
    hold["normal_force_true_N"] = press.normal_force_true_N;
    hold["facet_tilt_error_deg"] = press.facet_tilt_error_deg;
    hold["facet_tilt_error_encoders_deg"] = press.facet_tilt_error_encoders_deg;
  }
  j["hold"] = hold;
  j["reached_target"] = press.reached_target;
  // The must-show: the hold phase reached and held the target (within 0.5 N) with the facet tilt error below 2
  // degrees where the truth is known, and the run ended normally.
  j["held_target"] = press.reached_target && press.hold_from == "hold_phase" && !IsFault(stats.stop_reason) &&
                     (!press.has_truth || press.facet_tilt_error_deg < 2.0);
  j["executor"] = stats.ToJson();
  if (bridge) {
    j["bridge"] = {
        {"driver_name", bridge->driver_name()},
        {"driver_lockstep", bridge->driver_lockstep()},
        {"driver_arm_period_ms", bridge->driver_arm_period() * 1e3},
        {"records_received", bridge->records_received()},
        {"arm_timeout_ms",
         (o.lockstep ? BridgeDeviceOptions{}.lockstep_arm_timeout_s : BridgeDeviceOptions{}.arm_timeout_s) * 1e3},
        {"lockstep_waits", bridge->lockstep_waits()},
        {"lockstep_max_wait_ms", bridge->lockstep_max_wait_s() * 1e3}};
  }
  if (emulated) {
    const EmulationStats e = emulated->stats();
    j["emulation"] = {{"lockstep", e.lockstep},
                      {"steps", e.steps},
                      {"late_steps", e.late_steps},
                      {"commanded_steps", e.commanded_steps},
                      {"clamped_commands", e.clamped_commands},
                      {"sync_to_commands", emulated->config().sync_to_commands},
                      {"max_lag_ms", e.max_lag_ms},
                      {"max_lag_at_s", e.max_lag_at_s},
                      {"final_lag_ms", e.final_lag_ms},
                      {"max_lag_limit_ms", e.lockstep ? 0.0 : emulated->config().max_lag_s * 1e3},
                      {"sim_time_s", e.sim_time_s},
                      {"step_compute_us", ToJson(e.step_compute)},
                      {"sched_fifo", emulated->sched_note().empty()},
                      {"sched_note", emulated->sched_note()}};
  }
  std::ofstream((std::filesystem::path(o.out) / "summary.json").string()) << j.dump(2) << "\n";
  std::string truth;
  if (press.has_truth)
    truth = fmt::format(" ({:.2f} N true, facet tilt error {:.2f} deg)", press.normal_force_true_N,
                        press.facet_tilt_error_deg);
  std::string lag;
  if (emulated && !o.lockstep)
    lag = fmt::format("; emulation lag max {:.1f} ms, {} late steps", emulated->stats().max_lag_ms,
                      emulated->stats().late_steps);
  fmt::print(
      "  stop: {}{}; ticks {}; final phase {}; hold ({} from t = {:.2f} s) {:.2f} N estimated{}{}; {}\n"
      "  wrote {}/trace.csv and summary.json\n",
      j["executor"].value("stop_reason", std::string("?")),
      IsFault(stats.stop_reason) ? " (" + stats.stop_detail + ")" : std::string(), stats.ticks, press.final_phase,
      press.hold_from, press.window_start_s, press.normal_force_est_N, truth, lag,
      press.reached_target ? "REACHED the target" : "MISSED the target", o.out);
  // A safe stop (a fault, the watchdog, a limit, a signal) is not a normal end: scripts see it in the exit code,
  // after the trace and the summary are on disk.
  return IsFault(stats.stop_reason) || stats.stop_reason == StopReason::kSignal ? kSafeStopExitCode : 0;
}

int Emulator(const EmulatorOptions& o) {
  const CommandSignals signals;  // SIGINT / SIGTERM end the session: the arm holds, the client is told, the socket
                                 // file is removed (the server's destructor), exit 130 / 143
  const Scenario s = WorldScenario(o.world);
  auto device = MakeEmulated(s, o.lockstep, o.max_lag_ms * 1e-3);
  // Build the world before the socket exists: a client that connects gets its hello_ack and first arm state
  // within its connect timeout (2 s), not after the plant's set-up.
  device->Configure();
  BridgeServerOptions so;
  so.arm_period_s = device->config().arm_period_s;
  so.frame_period_s = device->frame_period();
  so.driver_name = o.lockstep ? "palpate-emulator (lockstep)" : "palpate-emulator";
  so.lockstep = o.lockstep;
  // As the WAM's own safety would: finite commands limited to the joints' continuous torques (non-finite ones
  // end the session).
  so.torque_limit = Eigen::Map<const Eigen::VectorXd>(device->config().plant->arm.continuous_torque.data(), 7);
  BridgeServer server(o.socket, so);
  fmt::print("palpate emulator: {} ({}, tilt {},{} deg){} on {}; waiting for a client\n", s.material, s.object,
             s.tilt_deg[0], s.tilt_deg[1], o.lockstep ? " in lockstep" : "", o.socket);
  std::fflush(stdout);
  try {
    server.Accept(o.accept_s, kHelloTimeoutS, [] { return CommandSignals::received() != 0; });
  } catch (const AcceptInterrupted&) {
    const int sig = CommandSignals::received();
    fmt::print("palpate emulator: {} received while waiting for a client; {} removed\n", CommandSignals::Name(sig),
               o.socket);
    return 128 + sig;
  }
  const EmulatorSessionResult r = ServeEmulator(server, *device, o.max_s, o.truth_csv, []() -> const char* {
    const int sig = CommandSignals::received();
    return sig == 0 ? nullptr : sig == SIGINT ? "SIGINT received" : "SIGTERM received";
  });
  const EmulationStats e = device->stats();
  fmt::print(
      "palpate emulator: {} ({} arm states, {} frames, {} torque commands; world {:.3f} s in {} steps, step "
      "p50/p99/max {:.0f}/{:.0f}/{:.0f} us{}){}\n",
      r.end, r.arm_states_sent, r.frames_sent, r.torque_commands, e.sim_time_s, e.steps, e.step_compute.p50_us,
      e.step_compute.p99_us, e.step_compute.max_us, o.lockstep ? "" : fmt::format(", lag max {:.1f} ms", e.max_lag_ms),
      o.truth_csv.empty() ? "" : fmt::format("; {} truth rows in {}", r.truth_rows, o.truth_csv));
  if (r.refused_clients > 0)
    fmt::print("palpate emulator: {} other client(s) connected during the session and were told it was busy\n",
               r.refused_clients);
  std::fflush(stdout);
  if (const int sig = CommandSignals::received()) return 128 + sig;
  if (r.failed) {
    std::fprintf(stderr, "palpate emulator: error: the session failed: %s\n", r.end.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

void RegisterHardwareCommands(CLI::App& app, CommandRegistry* registry) {
  static DeployOptions deploy;
  auto* d = app.add_subcommand("deploy", "run the exploration controller on the hardware-clock executor");
  d->footer(
      "Exit code: 0 after a normal end, 3 after a safe stop (a fault, a limit, the watchdog, SIGINT or SIGTERM; "
      "executor.stop_reason in summary.json says which; the trace and summary are written first), 1 on an error "
      "before the run, 2 for a wrong command line.");
  d->add_option("--device", deploy.device,
                "emulated | bridge:PATH (a driver's Unix-domain socket); default emulated (palpate's plant and sensor "
                "model in this process)");
  d->add_option("--tactile", deploy.tactile,
                "device | replay:FILE.csv: the BioTac the controller reads: the --device's own (default device), or "
                "a recording (t_s, E1..E19, PDC, PAC, TDC, TAC; a press's or a deploy's trace.csv) played at its "
                "rate (with --lockstep: at the ticks' pace)");
  d->add_option("--scenario", deploy.scenario_file,
                "scenario YAML file (the one `palpate press` takes; docs/scenario.md): the press and controller "
                "fields drive the controller, the world's fields the emulated world; a field this deploy cannot use "
                "(the world's with bridge:PATH, trace_rate_hz, the estimator's with --calibration) is refused; the "
                "options below override its fields")
      ->check(CLI::ExistingFile);
  d->add_option("--calibration", deploy.calibration,
                "the force estimator's calibration, a `palpate calibrate` result (CAL.json); default: the one fitted "
                "on the simulated force plate for the scenario's sensor (seed, patches, estimator_frame, "
                "estimator_pdc_fusion), as `palpate press` uses");
  deploy.duration_given =
      d->add_option(
           "--duration", deploy.duration,
           fmt::format("seconds to run, in (0, {}]; default the scenario's duration_s if > 0, else 12", kMaxDeployS))
          ->check(NumberIn(ValueRange::OpenClosed(0.0, kMaxDeployS)));
  d->add_option("--out", deploy.out, "output directory (trace.csv, summary.json)")->required();
  deploy.period_given = d->add_option("--period-ms", deploy.period_ms,
                                      "control period (ms) in [0.5, 10]; default 1000 / the scenario's "
                                      "control_rate_hz (2 ms at its default 500 Hz)")
                            ->check(NumberIn(ValueRange::Closed(0.5, 10.0)));
  d->add_flag("--lockstep", deploy.lockstep,
              "advance the world one period per tick instead of in real time (for machines too slow to simulate the "
              "contact in real time); with bridge:PATH the driver must run in lockstep too (`palpate emulator "
              "--lockstep`)");
  d->add_option("--truth", deploy.truth,
                "bridge: the driver's ground-truth CSV (`palpate emulator --truth-csv`), merged into the analysis "
                "(true force, facet tilt error)");
  const ValueRange lag_range{-std::numeric_limits<double>::infinity(), 1000.0};
  const char* lag_help =
      "real time: the emulated world faults (device_fault) when it falls this far behind the wall "
      "clock (ms, at most 1000); <= 0: no limit (the lag is still reported)";
  d->add_option("--max-lag-ms", deploy.max_lag_ms,
                fmt::format("emulated, {}; default {}", lag_help, EmulatedWamBioTacConfig{}.max_lag_s * 1e3))
      ->check(NumberIn(lag_range));
  for (DeployField& f : deploy.fields)
    f.given = d->add_option(f.option, f.text, std::string(f.prefix) + ScenarioFieldHelp(f.field));
  registry->Add(d, [] { return Deploy(deploy); });

  static EmulatorOptions emulator;
  auto* e = app.add_subcommand("emulator", "serve palpate's plant and sensor model as a driver over a socket");
  e->add_option("--socket", emulator.socket,
                "socket path to create (0600; refused while another driver serves it; removed at the end)")
      ->required();
  e->footer(
      "Exit code: 0 after a session that ended normally, 1 if it failed (a malformed record or a non-finite "
      "torque command from the client, an emulation fault) or could not start, 2 for a wrong command line, "
      "130 / 143 after SIGINT / SIGTERM.");
  e->add_option("--max-s", emulator.max_s,
                fmt::format("end the session after this many seconds, in (0, {}] (default 120)", kMaxEmulatorS))
      ->check(NumberIn(ValueRange::OpenClosed(0.0, kMaxEmulatorS)));
  e->add_option("--max-lag-ms", emulator.max_lag_ms, lag_help)->check(NumberIn(lag_range));
  e->add_option("--accept-s", emulator.accept_s, "how long to wait for a client (s, default 60)")
      ->check(NumberIn(ValueRange::OpenClosed(0.0, kMaxEmulatorS)));
  e->add_flag("--lockstep", emulator.lockstep,
              "advance the world one arm period per torque command (the client must run `palpate deploy "
              "--lockstep`)");
  e->add_option("--truth-csv", emulator.truth_csv,
                "write the world's ground truth per arm state sent (renamed into place when the session ends)");
  AddWorldOptions(e, &emulator.world);
  registry->Add(e, [] { return Emulator(emulator); });
}

}  // namespace palpate
