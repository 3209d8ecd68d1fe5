// deps: palpate_diagrams
// Speed and memory of one simulated press: for each material, the press of
// `palpate press` (the paper's scenario defaults, no files written) is simulated in 0.25 s chunks on one thread, and
// the table reports, per phase group (free motion before contact, and in contact), the simulated seconds, the
// thread's CPU seconds, the integrator steps and right-hand-side evaluations, and the cost of one right-hand side;
// then the press's realtime factor on CPU time and on wall time, and the process's peak resident memory.
//
// CPU time (CLOCK_THREAD_CPUTIME_ID) is what the realtime factor means on a quiet core; wall time on this shared
// machine also counts other processes. Run:
//   build/tests/benchmarks/press_benchmark [--materials aluminum,pu_30oo] [--integrator arkode-erk] [--rtol 1e-5]
//                                          [--patches 800] [--dynamics-patches 200] [--pac-knot-rates 500,0]
//                                          [--plants simbody,fast]
// --pac-knot-rates runs each material once per rate, one after the other (Scenario::pac_knot_rate_hz; 0: a contact
// solve at every one of the sensor's 2200 Hz PAC samples), so that their ratio is measured side by side. --plants
// does the same for Scenario::plant (who computes the arm's link dynamics: Simbody or the compiled recursion).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "diagrams/exploration_diagram.h"
#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "plant/wam_multibody.h"
#include "systems/analysis/simulator.h"

namespace palpate {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kB on Linux
}

struct PhaseCost {
  double sim_s = 0, cpu_s = 0;
  long steps = 0, rhs = 0;
};

void Add(PhaseCost* c, double dt, double dcpu, long dsteps, long drhs) {
  c->sim_s += dt;
  c->cpu_s += dcpu;
  c->steps += dsteps;
  c->rhs += drhs;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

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

int Main(int argc, char** argv) {
  std::vector<std::string> materials = {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo",
                                        "polyurethane_30oo"};
  Scenario base;
  std::vector<double> knot_rates = {base.pac_knot_rate_hz};
  std::vector<std::string> plants = {base.plant};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--materials") {
      materials = Split(value);
    } else if (flag == "--integrator") {
      base.integrator = value;
    } else if (flag == "--rtol") {
      base.rtol = std::stod(value);
    } else if (flag == "--patches") {
      base.patches = std::stoi(value);
    } else if (flag == "--dynamics-patches") {
      base.dynamics_patches = std::stoi(value);
    } else if (flag == "--pac-knot-rates") {
      knot_rates.clear();
      for (const std::string& r : Split(value)) knot_rates.push_back(std::stod(r));
    } else if (flag == "--plants") {
      plants = Split(value);
    } else {
      std::fprintf(stderr,
                   "press_benchmark: unknown option %s (--materials, --integrator, --rtol, --patches, "
                   "--dynamics-patches, --pac-knot-rates, --plants)\n",
                   flag.c_str());
      return 2;
    }
  }
  std::printf(
      "press benchmark: integrator %s, rtol %g, %d sensor patches, %d dynamics patches; one thread; CPU = "
      "thread CPU time\n",
      base.integrator.c_str(), base.rtol, base.patches, base.dynamics_patches);
  for (const std::string& plant : plants) ParseWamDynamics(plant, "--plants");
  std::printf("%-20s | %-34s | %-34s | %8s %8s %8s %8s | %7s\n", "", "free motion (reach, approach)",
              "in contact (press, hold)", "", "", "", "", "");
  std::printf("%-20s | %6s %6s %5s %5s %7s | %6s %6s %5s %5s %7s | %8s %8s %8s %8s | %7s\n", "material", "sim s",
              "cpu s", "st/t", "rhs/t", "us/rhs", "sim s", "cpu s", "st/t", "rhs/t", "us/rhs", "rt(cpu)", "rt(wall)",
              "F_true N", "F_est N", "peak MB");
  for (const std::string& material : materials)
    for (const double knot_rate : knot_rates)
      for (const std::string& plant : plants) {
        Scenario s = base;
        s.material = material;
        s.pac_knot_rate_hz = knot_rate;
        s.plant = plant;
        ValidateScenario(s);
        ExplorationDiagram e = BuildExplorationDiagram(s);
        Simulator sim(*e.diagram, PressSimulatorOptions(s));
        sim.Initialize();
        PhaseCost free_motion, contact;
        double cpu_prev = ThreadCpuSeconds(), t_prev = sim.time();
        SimulatorStats st_prev = sim.stats();
        const double sim_wall0 = WallSeconds(), sim_cpu0 = cpu_prev;
        AdvancePress(s, e, sim, [&](double, double, double phase) {
          const double cpu = ThreadCpuSeconds();
          const SimulatorStats st = sim.stats();
          Add(phase >= 2.0 ? &contact : &free_motion, sim.time() - t_prev, cpu - cpu_prev, st.steps - st_prev.steps,
              st.rhs_evals - st_prev.rhs_evals);
          cpu_prev = cpu;
          t_prev = sim.time();
          st_prev = st;
        });
        const double sim_cpu = ThreadCpuSeconds() - sim_cpu0, sim_wall = WallSeconds() - sim_wall0;
        const PressSummary summary = Summarize(s, e.trace->rows(sim.context()));
        auto us = [](const PhaseCost& c) { return c.rhs > 0 ? 1e6 * c.cpu_s / c.rhs : 0.0; };
        auto per_tick = [&](const PhaseCost& c, long n) {
          return c.sim_s > 0 ? n / (c.sim_s * s.control_rate_hz) : 0.0;
        };
        std::printf(
            "%-20s | %6.2f %6.2f %5.2f %5.1f %7.1f | %6.2f %6.2f %5.2f %5.1f %7.1f | %7.2fx %7.2fx %8.3f %8.3f | "
            "%7.1f\n",
            RowLabel(material, knot_rates.size() > 1, knot_rate, plants.size() > 1, plant).c_str(), free_motion.sim_s,
            free_motion.cpu_s, per_tick(free_motion, free_motion.steps), per_tick(free_motion, free_motion.rhs),
            us(free_motion), contact.sim_s, contact.cpu_s, per_tick(contact, contact.steps),
            per_tick(contact, contact.rhs), us(contact), sim.time() / sim_cpu, sim.time() / sim_wall,
            summary.hold.normal_force_true_N, summary.hold.normal_force_est_N, PeakRssMb());
        std::fflush(stdout);
      }
  std::printf(
      "st/t, rhs/t: integrator steps and right-hand sides per control tick (%.0f Hz); rt: simulated s per CPU s / per "
      "wall s\n",
      base.control_rate_hz);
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
