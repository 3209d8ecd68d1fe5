#include "diagrams/press.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "diagrams/press_samples.h"
#include "diagrams/sweep_table.h"
#include "diagrams/view_frames.h"
#include "systems/common/text_parse.h"
#include "systems/common/version.h"
#include "systems/controllers/exploration_supervisor.h"
#include "systems/perception/line_fit.h"

namespace palpate {
namespace {

using Phase = ExplorationPhase;

double WallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

bool In(const TraceRow& row, Phase phase) { return PhaseOf(row.phase) == phase; }

// The time of the trace's first row after t: its periodic publish offset + k period for the smallest k past t. A
// row due at t itself ran before the updates at t (the Simulator publishes at the end of the step that reaches a
// time, and updates at the start of the next), so it shows the state before them. The same arithmetic as the
// Simulator's event times, so the result is the row's time to the last bit.
double FirstTraceRowAfter(const ExplorationTrace& trace, double t) {
  for (const EventDeclaration& e : trace.events()) {
    if (e.trigger != EventTrigger::kPeriodic || e.action != EventAction::kPublish) continue;
    const double eps = 1e-10 * std::max(1.0, std::abs(t));  // the Simulator's "same instant"
    auto time = [&](std::int64_t k) { return e.offset + static_cast<double>(k) * e.period; };
    std::int64_t k = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((t - e.offset) / e.period)));
    while (k > 0 && time(k - 1) > t + eps) --k;
    while (time(k) <= t + eps) ++k;
    return time(k);
  }
  throw std::logic_error(fmt::format("ExplorationTrace '{}' has no periodic record", trace.name()));
}

// The compliance index of the press's features, from its rows as trace.csv holds them (so that the file gives the
// same number to `palpate features` and to a sweep).
double PressComplianceIndex(const std::vector<TraceRow>& rows, double target_force_N) {
  std::vector<TraceRow> written;
  written.reserve(rows.size());
  for (const TraceRow& r : rows) written.push_back(ExplorationTrace::AsWritten(r));
  return ComputePressFeatures(ToPressSamples(written), target_force_N).compliance_index;
}

// A JSON value of a summary's scenario as the text of a command-line option of its field (a pair as "A,B"), after
// checking its JSON type against the field's; throws ParseError naming `what`.
std::string FieldText(const ScenarioFieldInfo& f, const nlohmann::json& v, const std::string& what) {
  auto number = [&](const nlohmann::json& x) {
    if (x.is_number_unsigned()) return fmt::format("{}", x.get<std::uint64_t>());
    if (x.is_number_integer()) return fmt::format("{}", x.get<std::int64_t>());
    if (x.is_number_float()) return fmt::format("{}", x.get<double>());
    throw ParseError(fmt::format("{}: expected a number, got {}", what, x.dump()));
  };
  if (f.type == "name") {
    if (!v.is_string()) throw ParseError(fmt::format("{}: expected a string, got {}", what, v.dump()));
    return v.get<std::string>();
  }
  if (f.type == "true | false") {
    if (!v.is_boolean()) throw ParseError(fmt::format("{}: expected true or false, got {}", what, v.dump()));
    return v.get<bool>() ? "true" : "false";
  }
  if (f.type == "[A, B]") {
    if (!v.is_array() || v.size() != 2)
      throw ParseError(fmt::format("{}: expected a list of two numbers, got {}", what, v.dump()));
    return number(v[0]) + "," + number(v[1]);
  }
  return number(v);
}

}  // namespace

nlohmann::json BuildProvenanceJson() { return {{"version", PalpateVersion()}, {"commit", PalpateGitCommit()}}; }

Scenario ScenarioFromSummary(const std::string& path, nlohmann::json* build) {
  nlohmann::json j;
  try {
    j = ReadJsonFile(path);
  } catch (const std::runtime_error& e) { throw std::invalid_argument(e.what()); }
  if (!j.is_object() || !j.contains("scenario") || !j.at("scenario").is_object())
    throw std::invalid_argument(
        fmt::format("{}: field 'scenario': missing or not an object (a summary.json written by palpate press holds the "
                    "press's scenario there)",
                    path));
  const nlohmann::json& scenario = j.at("scenario");
  std::vector<std::string> names;
  for (const ScenarioFieldInfo& f : ScenarioFields()) names.push_back(f.name);
  for (const auto& [key, value] : scenario.items())
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw std::invalid_argument(
          fmt::format("{}: field 'scenario.{}': not a scenario field of this palpate (fields: {})", path, key,
                      fmt::join(names, ", ")));
  Scenario s;
  s.source = path;
  // The object last: a lump is checked against the slab's thickness.
  std::vector<const ScenarioFieldInfo*> order;
  for (const ScenarioFieldInfo& f : ScenarioFields())
    if (f.name != "object") order.push_back(&f);
  for (const ScenarioFieldInfo& f : ScenarioFields())
    if (f.name == "object") order.push_back(&f);
  for (const ScenarioFieldInfo* f : order) {
    const std::string what = fmt::format("{}: field 'scenario.{}'", path, f->name);
    if (!scenario.contains(f->name))
      throw std::invalid_argument(fmt::format("{}: missing (allowed: {})", what, f->allowed));
    try {
      SetScenarioField(s, f->name, FieldText(*f, scenario.at(f->name), what), what);
    } catch (const ParseError& e) { throw std::invalid_argument(e.what()); }
  }
  if (j.contains("seed") && j.at("seed") != scenario.at("seed"))
    throw std::invalid_argument(fmt::format("{}: field 'seed' ({}) differs from field 'scenario.seed' ({})", path,
                                            j.at("seed").dump(), scenario.at("seed").dump()));
  try {
    ValidateScenario(s);
  } catch (const std::invalid_argument& e) { throw std::invalid_argument(fmt::format("{}: {}", path, e.what())); }
  if (build) *build = j.contains("palpate") ? j.at("palpate") : nlohmann::json();
  return s;
}

nlohmann::json ToJson(const PressSummary& s) {
  nlohmann::json j;
  j["material"] = s.material;
  j["object"] = s.object;
  j["modulus_MPa"] = s.modulus_MPa;
  j["tilt_deg"] = {s.tilt_deg[0], s.tilt_deg[1]};
  j["offset_mm"] = {s.offset_mm[0], s.offset_mm[1]};
  j["target_force_N"] = s.target_force_N;
  j["reached_target"] = s.reached_target;
  j["time_to_target_s"] = s.time_to_target_s;
  j["contact_time_s"] = s.contact_time_s;
  j["align"] = {{"paused_s", s.align.paused_s},
                {"servo_turn_press_deg", s.align.servo_turn_press_deg},
                {"servo_turn_hold_deg", s.align.servo_turn_hold_deg}};
  j["hold"] = {{"normal_force_true_N", s.hold.normal_force_true_N},
               {"normal_force_est_N", s.hold.normal_force_est_N},
               {"lateral_force_true_N", s.hold.lateral_force_true_N},
               {"axial_tangential_true_N", s.hold.axial_tangential_true_N},
               {"facet_tilt_error_deg", s.hold.facet_tilt_error_deg},
               {"facet_tilt_error_encoders_deg", s.hold.facet_tilt_error_encoders_deg},
               {"duration_s", s.hold.duration_s}};
  j["indentation_encoder_mm"] = s.indentation_encoder_mm;
  j["indentation_encoder_at_5N_mm"] = s.indentation_encoder_at_5N_mm;
  j["object_indentation_true_mm"] = s.object_indentation_true_mm;
  j["pdc_rise_counts"] = s.pdc_rise_counts;
  j["e17_drop_counts"] = s.e17_drop_counts;
  j["e7_10_drop_counts"] = s.e7_10_drop_counts;
  j["compliance_index"] = s.compliance_index;
  j["final_phase"] = s.final_phase;
  j["stop_reason"] = s.stop_reason;
  j["sim"] = {
      {"simulated_s", s.sim.simulated_s},       {"wall_s", s.sim.wall_s},    {"realtime_factor", s.sim.realtime_factor},
      {"integrator", s.sim.integrator},         {"steps", s.sim.steps},      {"rhs_evals", s.sim.rhs_evals},
      {"rejected_steps", s.sim.rejected_steps}, {"restarts", s.sim.restarts}};
  return j;
}

PressSummary Summarize(const Scenario& s, const std::vector<TraceRow>& rows) {
  PressSummary p;
  p.material = s.modulus_MPa > 0 ? fmt::format("E={}MPa", s.modulus_MPa) : s.material;
  p.object = s.object;
  p.modulus_MPa = s.modulus_MPa > 0 ? s.modulus_MPa : ScenarioMaterial(s).youngs_modulus * 1e-6;
  p.tilt_deg[0] = s.tilt_deg[0];
  p.tilt_deg[1] = s.tilt_deg[1];
  p.offset_mm[0] = s.offset_mm[0];
  p.offset_mm[1] = s.offset_mm[1];
  p.target_force_N = s.target_force_N;
  if (rows.empty()) return p;
  p.final_phase = PhaseName(rows.back().phase);
  p.stop_reason = StopReasonName(rows.back().stop_reason);

  // Resting levels: the frames of the first 0.5 s (before the reach ends, far from the object).
  int rest_n = 0;
  double pdc_rest = 0, e17_rest = 0, e710_rest = 0;
  for (const TraceRow& r : rows) {
    if (r.t > 0.5) break;
    if (r.frame.sequence == 0) continue;  // no frame yet
    pdc_rest += r.frame.pdc;
    e17_rest += r.frame.E(17);
    e710_rest += 0.25 * (r.frame.E(7) + r.frame.E(8) + r.frame.E(9) + r.frame.E(10));
    ++rest_n;
  }
  if (rest_n > 0) {
    pdc_rest /= rest_n;
    e17_rest /= rest_n;
    e710_rest /= rest_n;
  }
  // Contact: the first row in press (or hold).
  int contact = -1;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    if (In(rows[i], Phase::kPress) || In(rows[i], Phase::kHold)) {
      contact = i;
      break;
    }
  if (contact < 0) return p;
  p.contact_time_s = rows[contact].t;
  const Eigen::Vector3d p0 = rows[contact].p_WP_encoders;
  const Eigen::Vector3d n0 = rows[contact].z_P_encoders;
  // Indentation at 5 N: the least-squares line of encoder indentation against estimated force over the press
  // phase's rows with 4 N <= F_est <= 6 N, read at 5 N. The force loop's ripple (a few tenths of a newton at
  // 1-3 Hz) moves the row where F_est first crosses 5 N by up to 0.5 mm of travel, as much as the hard samples
  // differ; the line over the band averages it out. Fewer than 5 rows in the band: the first crossing.
  LineFit d_on_f;
  double first_crossing = 0;
  for (int i = contact; i < static_cast<int>(rows.size()); ++i) {
    const double f = rows[i].F_est_P.z(), d = (rows[i].p_WP_encoders - p0).dot(n0) * 1e3;
    if (p.time_to_target_s < 0 && f >= 0.95 * s.target_force_N) p.time_to_target_s = rows[i].t - p.contact_time_s;
    if (first_crossing == 0 && f >= 5.0) first_crossing = d;
    if (In(rows[i], Phase::kPress) && f >= 4.0 && f <= 6.0) d_on_f.Add(f, d);
  }
  // Alignment: the ramp's pauses and the servo's turning. F_des ramps at force_rate whenever it does not pause, so
  // the pauses are the press's duration less the time its rise took at that rate (from the first press row to the
  // first hold row, or the last press row if the press never reached the hold). Independent of the trace and
  // control rates: with more rows than control ticks, F_des is flat between ticks.
  bool has_fdes = false, held = false;
  int press_end = contact;
  for (int i = contact + 1; i < static_cast<int>(rows.size()); ++i) {
    const TraceRow &a = rows[i - 1], &b = rows[i];
    const double turn_deg = (std::abs(b.beta - a.beta) + std::abs(b.gamma - a.gamma)) * 180.0 / M_PI;
    if (In(b, Phase::kPress)) {
      p.align.servo_turn_press_deg += turn_deg;
      has_fdes = has_fdes || b.F_des_P.z() > 0;
      press_end = i;
    } else if (In(b, Phase::kHold)) {
      if (!held) press_end = i;  // the first hold row: F_des at the target
      held = true;
      p.align.servo_turn_hold_deg += turn_deg;
    }
  }
  const double rise = rows[press_end].F_des_P.z() - rows[contact].F_des_P.z();
  p.align.paused_s = has_fdes ? std::max(0.0, rows[press_end].t - rows[contact].t - rise / s.force_rate_N_per_s) : -1.0;
  const double d5 = d_on_f.At(5.0);
  p.indentation_encoder_at_5N_mm = d_on_f.n >= 5 && std::isfinite(d5) ? d5 : first_crossing;
  // Hold window: the last second of the hold phase.
  int hold_end = -1;
  for (int i = static_cast<int>(rows.size()) - 1; i >= 0; --i)
    if (In(rows[i], Phase::kHold)) {
      hold_end = i;
      break;
    }
  if (hold_end < 0) return p;
  int hold_begin = hold_end;
  while (hold_begin > 0 && In(rows[hold_begin - 1], Phase::kHold) &&
         rows[hold_end].t - rows[hold_begin - 1].t <= 1.0 + 1e-9)
    --hold_begin;
  const int n = hold_end - hold_begin + 1;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  double pdc = 0, e17 = 0, e710 = 0;
  for (int i = hold_begin; i <= hold_end; ++i) {
    const TraceRow& r = rows[i];
    p.hold.normal_force_true_N += r.F_true_P.z() / n;
    p.hold.normal_force_est_N += r.F_est_P.z() / n;
    p.hold.lateral_force_true_N += r.F_true_P.x() / n;
    p.hold.axial_tangential_true_N += r.F_ref_B.x() / n;
    p.hold.facet_tilt_error_deg += r.tilt_error_deg / n;
    p.hold.facet_tilt_error_encoders_deg += r.tilt_error_encoders_deg / n;
    p.object_indentation_true_mm += r.object_indentation_max * 1e3 / n;
    pos += r.p_WP_encoders / n;
    pdc += static_cast<double>(r.frame.pdc) / n;
    e17 += static_cast<double>(r.frame.E(17)) / n;
    e710 += 0.25 * (r.frame.E(7) + r.frame.E(8) + r.frame.E(9) + r.frame.E(10)) / n;
  }
  p.hold.duration_s = rows[hold_end].t - rows[hold_begin].t;
  p.indentation_encoder_mm = (pos - p0).dot(n0) * 1e3;
  p.pdc_rise_counts = pdc - pdc_rest;
  p.e17_drop_counts = e17_rest - e17;
  p.e7_10_drop_counts = e710_rest - e710;
  p.reached_target = std::abs(p.hold.normal_force_est_N - s.target_force_N) <= 0.5;
  p.compliance_index = PressComplianceIndex(rows, s.target_force_N);
  return p;
}

SimulatorOptions PressSimulatorOptions(const Scenario& s) {
  SimulatorOptions options;
  options.integrator = s.integrator;
  options.rtol = s.rtol;
  options.atol = s.atol;
  options.max_step = s.max_step;
  return options;
}

void AdvancePress(const Scenario& s, const ExplorationDiagram& e, Simulator& sim, const PressChunkCallback& chunk) {
  // The supervisor's phase after every step (a simulator monitor) ends the run: once it is done or stopped, or, with
  // the automatic duration (s.duration_s 0), hold_s after the trace's first row of the hold, so that every press's
  // trace ends at the same point of its movement whatever it waited to align. A scenario duration runs that long.
  const ExplorationSupervisor& supervisor = *e.supervisor;
  constexpr double kChunk = 0.25;  // simulated seconds between calls of chunk
  double end = e.duration_s, next_chunk = sim.time() + kChunk;
  bool watch_hold = s.duration_s <= 0;
  sim.set_monitor([&](const Context& c) {
    const Phase phase = supervisor.state(c).phase;
    if (chunk && c.time() >= next_chunk) {
      chunk(c.time(), end, static_cast<double>(phase));
      next_chunk = c.time() + kChunk;
    }
    if ((phase == Phase::kDone || phase == Phase::kStopped) && c.time() > 1.0)
      return EventStatus::ReachedTermination(&supervisor, PhaseName(phase));
    if (watch_hold && (phase == Phase::kHold || phase == Phase::kRetract))
      return EventStatus::ReachedTermination(&supervisor, "the hold began");
    return EventStatus::Succeeded();
  });
  for (;;) {
    const SimulatorStatus status = sim.AdvanceTo(end);
    const ExplorationSupervisor::SupervisorState& state = supervisor.state(sim.context());
    if (!status.reached_termination() || !watch_hold) break;  // at the end, done or stopped
    // The hold began at state.phase_start_s (or, retracting already, a hold shorter than a step ended then).
    watch_hold = false;
    const double hold_start = state.phase == Phase::kHold ? state.phase_start_s : sim.time();
    const double first_row = FirstTraceRowAfter(*e.trace, hold_start);
    const bool row_in_hold = state.phase == Phase::kHold && first_row <= hold_start + s.hold_s;
    end = std::min(e.duration_s, first_row + (row_in_hold ? s.hold_s : 0.0));
  }
  sim.clear_monitor();
  if (chunk) chunk(sim.time(), end, static_cast<double>(supervisor.state(sim.context()).phase));
}

PressResult RunPress(const Scenario& s, const std::string& out_dir, const PressProgress& progress) {
  std::string trace_path;
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    trace_path = (std::filesystem::path(out_dir) / "trace.csv").string();
  }
  ExplorationDiagram e = BuildExplorationDiagram(s, trace_path);
  Simulator sim(*e.diagram, PressSimulatorOptions(s));
  const double wall0 = WallNow();
  double last_report = wall0;
  PressResult result;
  try {
    sim.Initialize();
    AdvancePress(s, e, sim, [&](double t, double end, double) {
      if (progress && WallNow() - last_report > 1.0) {
        progress(t, end, WallNow() - wall0);
        last_report = WallNow();
      }
    });
  } catch (...) {
    e.trace->Flush(sim.context());
    throw;
  }
  e.trace->Flush(sim.context());
  result.rows = e.trace->rows(sim.context());
  result.summary = Summarize(s, result.rows);
  const SimulatorStats st = sim.stats();
  result.summary.sim.simulated_s = sim.time();
  result.summary.sim.wall_s = WallNow() - wall0;
  result.summary.sim.realtime_factor = sim.time() / std::max(1e-9, result.summary.sim.wall_s);
  result.summary.sim.integrator = s.integrator;
  result.summary.sim.steps = st.steps;
  result.summary.sim.rhs_evals = st.rhs_evals;
  result.summary.sim.rejected_steps = st.rejected_steps;
  result.summary.sim.restarts = st.integrator_restarts;
  if (!out_dir.empty()) {
    // The scenario the press ran with, every field, beside what it measured.
    nlohmann::json summary = ToJson(result.summary);
    summary["seed"] = s.seed;
    summary["scenario"] = ScenarioToJson(s);
    summary["palpate"] = BuildProvenanceJson();
    std::ofstream((std::filesystem::path(out_dir) / "summary.json").string()) << summary.dump(2) << "\n";
    // What `palpate view` needs beyond the trace: the true poses, the object and the skin's load (view_frames.h).
    WriteViewFrames(e, result.rows, (std::filesystem::path(out_dir) / "view.json").string());
  }
  return result;
}

}  // namespace palpate
