#pragma once
// The timing of one simulated press, shared by press_benchmark and mujoco_peer_benchmark (header only; benchmark
// programs only): the press of `palpate press` for a scenario, run on the calling thread in the 0.25 s chunks of
// AdvancePress, with its cost split by phase group (free motion before contact: reach and approach; in contact:
// press, hold and what follows), the hold forces, and the process's peak resident memory.
//
// CPU time is the thread's (CLOCK_THREAD_CPUTIME_ID): on a shared machine it is what the real-time factor means on a
// quiet core; wall time also counts other processes.

#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "diagrams/exploration_diagram.h"
#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "systems/analysis/simulator.h"

namespace palpate::bench {

inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The process's peak resident memory so far (MB).
inline double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

/// "a,b,c" -> {"a", "b", "c"}.
inline std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

/// The cost of a stretch of simulated time.
struct PhaseCost {
  double sim_s = 0.0, cpu_s = 0.0;
  long steps = 0, rhs = 0;

  void Add(double dt, double dcpu, long dsteps, long drhs) {
    sim_s += dt;
    cpu_s += dcpu;
    steps += dsteps;
    rhs += drhs;
  }
  /// Integrator steps and right-hand sides per control tick of a controller at rate_hz.
  double steps_per_tick(double rate_hz) const { return sim_s > 0.0 ? steps / (sim_s * rate_hz) : 0.0; }
  double rhs_per_tick(double rate_hz) const { return sim_s > 0.0 ? rhs / (sim_s * rate_hz) : 0.0; }
  /// CPU microseconds per right-hand side (everything the simulation does, divided by its right-hand sides).
  double us_per_rhs() const { return rhs > 0 ? 1e6 * cpu_s / rhs : 0.0; }
  double rt_cpu() const { return cpu_s > 0.0 ? sim_s / cpu_s : 0.0; }
};

struct PressTiming {
  PhaseCost free_motion, contact;
  PhaseCost total;      ///< the whole press (free_motion + contact)
  double wall_s = 0.0;  ///< wall time of the whole press
  double control_rate_hz = 0.0;
  double hold_force_true_N = 0.0, hold_force_est_N = 0.0;
  double peak_mb = 0.0;  ///< the process's peak resident memory after the press

  double rt_wall() const { return wall_s > 0.0 ? total.sim_s / wall_s : 0.0; }
};

/// Builds and runs the press of scenario s (validated first: throws std::invalid_argument naming the field) and
/// times it. Building and initializing are not timed; the simulation from the initial state on is.
inline PressTiming TimePress(const Scenario& s) {
  ValidateScenario(s);
  ExplorationDiagram e = BuildExplorationDiagram(s);
  Simulator sim(*e.diagram, PressSimulatorOptions(s));
  PressTiming timing;
  timing.control_rate_hz = s.control_rate_hz;
  sim.Initialize();
  const double wall0 = WallSeconds();
  double cpu_prev = ThreadCpuSeconds(), t_prev = sim.time();
  SimulatorStats st_prev = sim.stats();
  AdvancePress(s, e, sim, [&](double, double, double phase) {
    const double cpu = ThreadCpuSeconds();
    const SimulatorStats st = sim.stats();
    // Phases 0 and 1 (ExplorationPhase reach, approach) are free motion; from 2 (press) on, the fingertip touches.
    PhaseCost& group = phase >= 2.0 ? timing.contact : timing.free_motion;
    group.Add(sim.time() - t_prev, cpu - cpu_prev, st.steps - st_prev.steps, st.rhs_evals - st_prev.rhs_evals);
    cpu_prev = cpu;
    t_prev = sim.time();
    st_prev = st;
  });
  timing.wall_s = WallSeconds() - wall0;
  const PhaseCost& f = timing.free_motion;
  const PhaseCost& c = timing.contact;
  timing.total.Add(f.sim_s + c.sim_s, f.cpu_s + c.cpu_s, f.steps + c.steps, f.rhs + c.rhs);
  const PressSummary summary = Summarize(s, e.trace->rows(sim.context()));
  timing.hold_force_true_N = summary.hold.normal_force_true_N;
  timing.hold_force_est_N = summary.hold.normal_force_est_N;
  timing.peak_mb = PeakRssMb();
  return timing;
}

}  // namespace palpate::bench
