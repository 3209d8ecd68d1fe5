// deps: palpate_diagrams nlohmann_json::nlohmann_json mujoco-optional
// Speed and memory of one simulated press: for each material, the press of `palpate press` (the paper's scenario
// defaults, no files written) is simulated in 0.25 s chunks on one thread (tests/benchmarks/press_timing.h), and the
// table reports, per phase group (free motion before contact, and in contact), the simulated seconds, the thread's
// CPU seconds, the integrator steps and right-hand-side evaluations per control tick, and the cost of one
// right-hand side; then the press's real-time factor on CPU time and on wall time, the hold forces, and the
// process's peak resident memory. Where MuJoCo is installed, the MuJoCo peer's press (tests/benchmarks/mujoco_peer.h)
// runs first in the same process, and the last line compares the median of the presses' real-time factors with it.
//
// CPU time (CLOCK_THREAD_CPUTIME_ID) is what the realtime factor means on a quiet core; wall time on this shared
// machine also counts other processes. Run:
//   build/tests/benchmarks/press_benchmark [--materials aluminum,pu_30oo] [--integrator arkode-erk] [--rtol 1e-5]
//                                          [--patches 800] [--dynamics-patches 200] [--pac-knot-rates 500,0]
//                                          [--plants simbody,fast] [--peer on|off] [--overhead on|off]
//                                          [--json FILE]
// --pac-knot-rates runs each material once per rate, one after the other (Scenario::pac_knot_rate_hz; 0: a contact
// solve at every one of the sensor's 2200 Hz PAC samples), so that their ratio is measured side by side. --plants
// does the same for Scenario::plant (who computes the arm's link dynamics: Simbody or the compiled recursion).
// --json FILE also writes the results as JSON: the settings, per press (material, knot rate, plant) rt_cpu, rt_wall,
// us_per_rhs, rhs_per_tick, steps_per_tick, peak_MB and the hold forces, the same for its free-motion and contact
// parts, the median rt_cpu, the peer's real-time factor (null without MuJoCo or with --peer off), and the framework
// overhead. --overhead (on by default) runs one more press, of the first material, and measures at a free-motion
// and at a contact state the cost of the plant's own derivatives against the diagram's right-hand side.
// A malformed or out-of-range option, or a FILE that cannot be written, exits 2 before anything runs.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "diagrams/exploration_diagram.h"
#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "plant/wam_biotac_plant.h"
#include "plant/wam_multibody.h"
#include "systems/analysis/integrator.h"
#include "systems/analysis/simulator.h"
#include "systems/common/text_parse.h"
#include "systems/framework/compiled_model.h"
#include "tests/benchmarks/press_timing.h"
#ifdef PALPATE_BENCH_HAVE_MUJOCO
#include "tests/benchmarks/mujoco_peer.h"
#endif

namespace palpate {
namespace {

// "pu_30oo" for "polyurethane_30oo": a row label that fits the table with its knot rate.
std::string ShortName(const std::string& material) {
  const std::string pu = "polyurethane_";
  return material.rfind(pu, 0) == 0 ? "pu_" + material.substr(pu.size()) : material;
}

// The material, with the knot rate and the plant when several of those are compared.
std::string RowLabel(const std::string& material, bool with_rate, double knot_rate, bool with_plant,
                     const std::string& plant) {
  if (!with_rate && !with_plant) return material;
  std::string label = ShortName(material);
  if (with_rate) label += fmt::format(" k{:g}", knot_rate);
  if (with_plant) label += " " + plant;
  return label;
}

nlohmann::json CostJson(const bench::PhaseCost& c, double rate_hz) {
  return {{"sim_s", c.sim_s},
          {"cpu_s", c.cpu_s},
          {"rt_cpu", c.rt_cpu()},
          {"us_per_rhs", c.us_per_rhs()},
          {"rhs_per_tick", c.rhs_per_tick(rate_hz)},
          {"steps_per_tick", c.steps_per_tick(rate_hz)}};
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The framework's overhead on a right-hand side: the plant's own derivatives (WamBioTacPlant::CalcTimeDerivatives on
// its leaf context, which reads the held torque through its input port) against the whole diagram's as the
// integrator calls them (Simulator::diagram_ode(): every leaf with continuous state, through the context, with the
// finiteness check), at one state of the press. Two states 1e-9 rad apart in the first joint angle are alternated,
// so that the plant's evaluation cache (keyed on the state's values) misses at every call, as at the integrator's
// stages. Each is timed in rounds of kCalls calls, the two interleaved; the least CPU time per call over the rounds is kept
// (the machine is shared: the least is the one least disturbed).
struct RhsOverhead {
  double t = 0.0;
  double raw_us = 0.0, diagram_us = 0.0;
  double max_difference = 0.0;  ///< |xdot_diagram - xdot_plant| over the plant's states (both at the same state)
  int plant_states = 0, diagram_states = 0;
  double ratio() const { return raw_us > 0.0 ? diagram_us / raw_us : 0.0; }
};

RhsOverhead MeasureRhsOverhead(Simulator& sim, const ExplorationDiagram& e) {
  constexpr int kRounds = 41, kCalls = 50;
  Context& c = sim.context();
  RhsOverhead r;
  r.t = c.time();
  const LeafSlot& slot = c.model().leaves[c.leaf_index(*e.plant)];
  const Eigen::VectorXd xa = c.continuous_state();
  Eigen::VectorXd xb = xa;
  xb[slot.xc_offset] += 1e-9;
  r.plant_states = slot.xc_size;
  r.diagram_states = static_cast<int>(xa.size());
  Eigen::VectorXd xdot_raw = Eigen::VectorXd::Zero(xa.size()), xdot_diagram = xdot_raw;
  OdeSystem& ode = sim.diagram_ode();
  const LeafContext& leaf = c.leaf_context(*e.plant);
  bool ok = true;
  auto raw = [&](const Eigen::VectorXd& x) {
    c.SetTimeAndContinuousStateView(r.t, x.data());
    e.plant->CalcTimeDerivatives(leaf, xdot_raw.segment(slot.xc_offset, slot.xc_size));
  };
  auto diagram = [&](const Eigen::VectorXd& x) { ok = ode.CalcDerivatives(r.t, x.data(), xdot_diagram.data()) && ok; };
  r.raw_us = r.diagram_us = 1e300;
  auto time_calls = [&](auto&& f) {
    const double cpu0 = bench::ThreadCpuSeconds();
    for (int k = 0; k < kCalls; ++k) f(k % 2 == 0 ? xa : xb);
    return 1e6 * (bench::ThreadCpuSeconds() - cpu0) / kCalls;
  };
  for (int round = 0; round < kRounds; ++round) {
    // Which goes first alternates, so that neither always runs on the other's warm caches.
    const double first = round % 2 == 0 ? time_calls(raw) : time_calls(diagram);
    const double second = round % 2 == 0 ? time_calls(diagram) : time_calls(raw);
    r.raw_us = std::min(r.raw_us, round % 2 == 0 ? first : second);
    r.diagram_us = std::min(r.diagram_us, round % 2 == 0 ? second : first);
  }
  raw(xa);
  diagram(xa);
  c.ReleaseContinuousStateView();
  if (!ok) throw std::runtime_error("the diagram's derivatives failed at the overhead benchmark's state");
  r.max_difference =
      (xdot_diagram.segment(slot.xc_offset, slot.xc_size) - xdot_raw.segment(slot.xc_offset, slot.xc_size))
          .cwiseAbs()
          .maxCoeff();
  return r;
}

// Runs the press of s and measures the overhead at the first chunk past 1 s of free motion and the first chunk of
// the hold (ExplorationPhase 3). Its own press: the measurement touches the context, so the timed presses stay
// untouched.
std::pair<RhsOverhead, RhsOverhead> MeasureFrameworkOverhead(const Scenario& s) {
  ExplorationDiagram e = BuildExplorationDiagram(s);
  Simulator sim(*e.diagram, PressSimulatorOptions(s));
  sim.Initialize();
  RhsOverhead free_motion, contact;
  bool have_free = false, have_contact = false;
  AdvancePress(s, e, sim, [&](double t, double, double phase) {
    if (!have_free && phase < 2.0 && t >= 1.0) {
      free_motion = MeasureRhsOverhead(sim, e);
      have_free = true;
    } else if (!have_contact && phase == 3.0) {
      contact = MeasureRhsOverhead(sim, e);
      have_contact = true;
    }
  });
  if (!have_free || !have_contact)
    throw std::runtime_error(
        fmt::format("the overhead press on {} reached no {}", s.material, have_free ? "hold" : "free motion past 1 s"));
  return {free_motion, contact};
}

nlohmann::json OverheadJson(const RhsOverhead& r) {
  return {{"t_s", r.t},
          {"plant_us_per_rhs", r.raw_us},
          {"diagram_us_per_rhs", r.diagram_us},
          {"ratio", r.ratio()},
          {"max_xdot_difference", r.max_difference}};
}

struct Options {
  std::vector<std::string> materials = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo",
                                        "polyurethane_30oo"};
  Scenario base;
  std::vector<double> knot_rates;
  std::vector<std::string> plants;
  bool peer = true;
  bool overhead = true;
  std::string json_path;
};

const std::vector<std::string>& OptionNames() {
  static const std::vector<std::string> names = {
      "--materials",      "--integrator", "--rtol", "--patches",  "--dynamics-patches",
      "--pac-knot-rates", "--plants",     "--peer", "--overhead", "--json"};
  return names;
}

// Reads the command line into *o; throws std::invalid_argument (ParseError included) naming the option.
void ParseOptions(int argc, char** argv, Options* o) {
  o->knot_rates = {o->base.pac_knot_rate_hz};
  o->plants = {o->base.plant};
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    const std::vector<std::string>& names = OptionNames();
    if (std::find(names.begin(), names.end(), flag) == names.end())
      throw std::invalid_argument(fmt::format("unknown option '{}' (options: {})", flag, fmt::join(names, ", ")));
    if (i + 1 >= argc)
      throw std::invalid_argument(
          fmt::format("{} needs a value{}", flag, flag == "--json" ? " (the file to write)" : ""));
    const std::string value = argv[i + 1];
    if (flag == "--materials") {
      o->materials = bench::SplitList(value);
      if (o->materials.empty()) throw std::invalid_argument("--materials: no material given");
    } else if (flag == "--integrator") {
      o->base.integrator = ParseChoice(value, "--integrator", IntegratorNames());
    } else if (flag == "--rtol") {
      o->base.rtol = ParseDouble(value, "--rtol", ValueRange::OpenClosed(0.0, 0.1));
    } else if (flag == "--patches") {
      o->base.patches = static_cast<int>(ParseInteger(value, "--patches", 1, 1000000));
    } else if (flag == "--dynamics-patches") {
      o->base.dynamics_patches = static_cast<int>(ParseInteger(value, "--dynamics-patches", 0, 1000000));
    } else if (flag == "--pac-knot-rates") {
      o->knot_rates.clear();
      for (const std::string& r : bench::SplitList(value))
        o->knot_rates.push_back(ParseDouble(r, "--pac-knot-rates", ValueRange::NonNegative()));
      if (o->knot_rates.empty()) throw std::invalid_argument("--pac-knot-rates: no rate given");
    } else if (flag == "--plants") {
      o->plants = bench::SplitList(value);
      if (o->plants.empty()) throw std::invalid_argument("--plants: no plant given");
      for (const std::string& p : o->plants) ParseWamDynamics(p, "--plants");
    } else if (flag == "--peer") {
      o->peer = ParseChoice(value, "--peer", {"on", "off"}) == "on";
    } else if (flag == "--overhead") {
      o->overhead = ParseChoice(value, "--overhead", {"on", "off"}) == "on";
    } else if (flag == "--json") {
      if (value.empty()) throw std::invalid_argument("--json needs a file name");
      o->json_path = value;
    }
  }
  // Every press's scenario is valid (its fields' ranges and the checks between them), before any of them runs.
  for (const std::string& material : o->materials)
    for (const double rate : o->knot_rates)
      for (const std::string& plant : o->plants) {
        Scenario s = o->base;
        s.material = material;
        s.pac_knot_rate_hz = rate;
        s.plant = plant;
        try {
          ValidateScenario(s);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(fmt::format("the press of --materials {}, --pac-knot-rates {:g}, --plants {}: {}",
                                                  material, rate, plant, e.what()));
        }
      }
}

int Main(int argc, char** argv) {
  Options o;
  try {
    ParseOptions(argc, argv, &o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "press_benchmark: %s\n", e.what());
    return 2;
  }
  // Opened now, so that a path that cannot be written stops the run before minutes of presses.
  std::ofstream json_file;
  if (!o.json_path.empty()) {
    json_file.open(o.json_path, std::ios::out | std::ios::trunc);
    if (!json_file) {
      std::fprintf(stderr, "press_benchmark: --json %s: cannot open the file for writing: %s\n", o.json_path.c_str(),
                   std::strerror(errno));
      return 2;
    }
  }
  const Scenario& base = o.base;
  nlohmann::json json = {{"benchmark", "press_benchmark"},
                         {"integrator", base.integrator},
                         {"rtol", base.rtol},
                         {"atol", base.atol},
                         {"patches", base.patches},
                         {"dynamics_patches", base.dynamics_patches},
                         {"control_rate_hz", base.control_rate_hz},
                         {"cpu_time", "thread"},
                         {"peer", nullptr}};
  double peer_rt = 0.0;
#ifdef PALPATE_BENCH_HAVE_MUJOCO
  if (o.peer) {
    const bench::PeerResult peer = bench::RunMujocoPeer();
    peer_rt = peer.rt_cpu();
    std::printf(
        "MuJoCo %s peer press (one soft contact, model checked against palpate's to %.1e): %.1f s simulated in "
        "%.3f s CPU, %.2f us per %g ms step, %.1fx real time, hold force %.3f N\n",
        peer.mujoco_version.c_str(), std::max({peer.check.gravity, peer.check.mass_matrix, peer.check.facet_position}),
        peer.run.sim_s, peer.run.cpu_s, peer.us_per_step(), 1e3 * peer.timestep_s, peer_rt, peer.run.hold_force_N);
    json["peer"] = {{"simulator", "MuJoCo " + peer.mujoco_version},
                    {"rt_cpu", peer_rt},
                    {"us_per_step", peer.us_per_step()},
                    {"timestep_s", peer.timestep_s},
                    {"sim_s", peer.run.sim_s},
                    {"cpu_s", peer.run.cpu_s},
                    {"hold_force_N", peer.run.hold_force_N},
                    {"warnings", peer.run.warnings},
                    {"model_check",
                     {{"gravity", peer.check.gravity},
                      {"mass_matrix", peer.check.mass_matrix},
                      {"facet_position", peer.check.facet_position}}}};
  }
#else
  if (o.peer) std::printf("MuJoCo peer: not built (libmujoco-dev not found when configuring)\n");
#endif
  std::printf(
      "press benchmark: integrator %s, rtol %g, %d sensor patches, %d dynamics patches; one thread; CPU = "
      "thread CPU time\n",
      base.integrator.c_str(), base.rtol, base.patches, base.dynamics_patches);
  std::printf("%-20s | %-34s | %-34s | %8s %8s %8s %8s | %7s\n", "", "free motion (reach, approach)",
              "in contact (press, hold)", "", "", "", "", "");
  std::printf("%-20s | %6s %6s %5s %5s %7s | %6s %6s %5s %5s %7s | %8s %8s %8s %8s | %7s\n", "material", "sim s",
              "cpu s", "st/t", "rhs/t", "us/rhs", "sim s", "cpu s", "st/t", "rhs/t", "us/rhs", "rt(cpu)", "rt(wall)",
              "F_true N", "F_est N", "peak MB");
  nlohmann::json presses = nlohmann::json::array();
  std::vector<double> rts;
  for (const std::string& material : o.materials)
    for (const double knot_rate : o.knot_rates)
      for (const std::string& plant : o.plants) {
        Scenario s = base;
        s.material = material;
        s.pac_knot_rate_hz = knot_rate;
        s.plant = plant;
        const bench::PressTiming t = bench::TimePress(s);
        const double rate = t.control_rate_hz;
        const bench::PhaseCost &f = t.free_motion, &c = t.contact;
        std::printf(
            "%-20s | %6.2f %6.2f %5.2f %5.1f %7.1f | %6.2f %6.2f %5.2f %5.1f %7.1f | %7.2fx %7.2fx %8.3f %8.3f | "
            "%7.1f\n",
            RowLabel(material, o.knot_rates.size() > 1, knot_rate, o.plants.size() > 1, plant).c_str(), f.sim_s,
            f.cpu_s, f.steps_per_tick(rate), f.rhs_per_tick(rate), f.us_per_rhs(), c.sim_s, c.cpu_s,
            c.steps_per_tick(rate), c.rhs_per_tick(rate), c.us_per_rhs(), t.total.rt_cpu(), t.rt_wall(),
            t.hold_force_true_N, t.hold_force_est_N, t.peak_mb);
        std::fflush(stdout);
        rts.push_back(t.total.rt_cpu());
        nlohmann::json press = CostJson(t.total, rate);
        press["material"] = material;
        press["pac_knot_rate_hz"] = knot_rate;
        press["plant"] = plant;
        press["rt_wall"] = t.rt_wall();
        press["peak_MB"] = t.peak_mb;
        press["hold_force_true_N"] = t.hold_force_true_N;
        press["hold_force_est_N"] = t.hold_force_est_N;
        press["free_motion"] = CostJson(f, rate);
        press["contact"] = CostJson(c, rate);
        presses.push_back(std::move(press));
      }
  const double median_rt = Median(rts);
  std::printf(
      "st/t, rhs/t: integrator steps and right-hand sides per control tick (%.0f Hz); rt: simulated s per CPU s / per "
      "wall s; peak MB: the process's so far\n",
      base.control_rate_hz);
  if (peer_rt > 0.0)
    std::printf("median rt(cpu) %.2fx; MuJoCo peer %.1fx in the same run: median / peer = %.3f\n", median_rt, peer_rt,
                median_rt / peer_rt);
  else
    std::printf("median rt(cpu) %.2fx\n", median_rt);
  if (o.overhead) {
    Scenario s = base;
    s.material = o.materials.front();
    s.pac_knot_rate_hz = o.knot_rates.front();
    s.plant = o.plants.front();
    const auto [free_motion, contact] = MeasureFrameworkOverhead(s);
    std::printf(
        "framework overhead (%s, %s plant; least CPU per call over rounds): plant's own derivatives vs the diagram's "
        "right-hand side (%d of %d states are the plant's)\n",
        s.material.c_str(), s.plant.c_str(), free_motion.plant_states, free_motion.diagram_states);
    for (const auto& [label, r] : {std::pair<const char*, const RhsOverhead&>{"free motion", free_motion},
                                   std::pair<const char*, const RhsOverhead&>{"in contact", contact}}) {
      std::printf(
          "  %-11s t = %5.2f s: plant %7.2f us, diagram %7.2f us, diagram / plant = %.3f (xdot equal to %.1e)\n", label,
          r.t, r.raw_us, r.diagram_us, r.ratio(), r.max_difference);
    }
    json["framework_overhead"] = {{"material", s.material},
                                  {"plant", s.plant},
                                  {"free_motion", OverheadJson(free_motion)},
                                  {"contact", OverheadJson(contact)}};
  }
  if (json_file.is_open()) {
    json["presses"] = std::move(presses);
    json["median_rt_cpu"] = median_rt;
    json["median_rt_cpu_over_peer"] = peer_rt > 0.0 ? nlohmann::json(median_rt / peer_rt) : nlohmann::json(nullptr);
    json_file << json.dump(2) << "\n";
    json_file.close();
    if (!json_file) {
      std::fprintf(stderr, "press_benchmark: --json %s: writing the file failed\n", o.json_path.c_str());
      return 1;
    }
    std::printf("wrote %s\n", o.json_path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace palpate

int main(int argc, char** argv) {
  try {
    return palpate::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "press_benchmark: %s\n", e.what());
    return 1;
  }
}
