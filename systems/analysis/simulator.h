#pragma once
// Simulator: advances a System (usually a Diagram) and its Context through time with a variable-step (or fixed-step)
// integrator from systems/analysis/integrator.h, handling the diagram's events.
//
//   SimulatorOptions options;
//   options.integrator = "arkode-erk";
//   Simulator sim(*diagram, options);
//   sim.set_monitor([&](const Context& c) { ... return EventStatus::Succeeded(); });   // optional
//   const SimulatorStatus status = sim.AdvanceTo(12.0);   // status.reason: boundary time or termination
//
// The step, as implemented in AdvanceTo (t is the current time, events of a kind run in declaration order):
//
//   Initialize():
//     run initialization updates; t_k of every periodic event = offset + k*period for the smallest k with t_k >= t
//     integrator.Initialize(x = context's contiguous continuous state, in place)
//   loop while t < t_final:
//     1. discrete updates due at t (periodic events whose t_k == t, all reading the same state; committed together)
//        if any of them changed what the derivatives read (compiled-model analysis) -> integrator.Restart(t)
//     2. per-step discrete updates (same restart rule)
//     3. t_next = min(next timed event that RESTARTS, t_final); t_sample = min(next timed event, t_next)
//        integrate toward t_sample without passing t_next (tout = t_sample, tstop = t_next): events that only
//        read the state (samplers, loggers) get x(t_sample) from the integrator's dense output and cost no restart
//        if a witness crossed first: t = t_root, run its handler (unrestricted update), integrator.Restart(t)
//     4. publishes due at t (periodic publishes with t_k == t, then per-step publishes)
//     5. the monitor, if one is set, sees the context at t
//     ReachedTermination ends AdvanceTo early (its status names who asked and why): from an update in 1-2 at t,
//     before integrating on; from a witness handler, a publish or the monitor, at the end of that step
//   Periodic event times are computed as offset + k*period from integer k: they never drift.
//
// Failure: an integrator failure, or a NaN/Inf in the derivatives, throws std::runtime_error naming the time, the
// system and the state component (for NaNs) and the integrator's message; so does an event or the monitor that
// returns Failed (naming the time, the system and its message).
//
// Optional real-time pacing: with realtime_rate > 0 the simulator sleeps so simulated time advances at most that
// many times faster than wall time.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "systems/analysis/integrator.h"
#include "systems/framework/context.h"
#include "systems/framework/event_status.h"
#include "systems/framework/system.h"

namespace palpate {

struct SimulatorOptions {
  std::string integrator = "arkode-erk";  ///< see IntegratorNames()
  double rtol = 1e-6;
  double atol = 1e-8;
  std::vector<double> atol_per_state;
  double max_step = 0.0;
  double initial_step = 0.0;
  double fixed_step = 1e-3;    ///< for "euler" and "rk4"
  double realtime_rate = 0.0;  ///< 0: as fast as possible
};

struct SimulatorStats {
  std::int64_t steps = 0;
  std::int64_t rhs_evals = 0;
  std::int64_t jacobian_evals = 0;
  std::int64_t rejected_steps = 0;
  std::int64_t integrator_restarts = 0;
  std::int64_t discrete_updates = 0;  ///< periodic discrete-update events run
  std::int64_t periodic_publishes = 0;
  std::int64_t per_step_events = 0;
  std::int64_t witness_events = 0;
  std::int64_t advance_calls = 0;  ///< calls into the integrator
  double wall_s = 0.0;
};

/// Why AdvanceTo returned.
struct SimulatorStatus {
  enum class Reason { kReachedBoundaryTime, kReachedTermination };
  Reason reason = Reason::kReachedBoundaryTime;
  double time = 0.0;
  const System* system = nullptr;  ///< who asked to terminate (null for the monitor)
  std::string message;             ///< why (a termination's message)
  bool reached_termination() const { return reason == Reason::kReachedTermination; }
};

/// Called after every step with the context at the step's end (step 5 above). ReachedTermination ends AdvanceTo
/// there; Failed throws.
using SimulatorMonitor = std::function<EventStatus(const Context&)>;

class Simulator {
 public:
  /// Creates its own default context for system.
  explicit Simulator(const System& system, SimulatorOptions options = {});
  Simulator(const System& system, std::unique_ptr<Context> context, SimulatorOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  Context& context() { return *context_; }
  const Context& context() const { return *context_; }
  const SimulatorOptions& options() const { return options_; }
  double time() const { return context_->time(); }

  /// Runs initialization events and starts the integrator at the context's time. AdvanceTo calls it if needed.
  void Initialize();
  /// Advances to t_final (>= time()), handling every event on the way, or until an event or the monitor reaches
  /// termination. Throws on failure (see above).
  SimulatorStatus AdvanceTo(double t_final);

  void set_monitor(SimulatorMonitor monitor) { monitor_ = std::move(monitor); }
  void clear_monitor() { monitor_ = nullptr; }

  /// Steps, right-hand sides, Jacobians, rejected steps (from the integrator) and events of each kind.
  SimulatorStats stats() const;
  const Integrator& integrator() const { return *integrator_; }
  /// The diagram as the integrator sees it: derivatives and witnesses of the whole diagram at an (t, x) the caller
  /// passes, through the context (call context().ReleaseContinuousStateView() afterwards; the next AdvanceTo then
  /// restarts the integrator). For measuring the cost of a right-hand side.
  OdeSystem& diagram_ode();

 private:
  class DiagramOde;
  void ScheduleEvents();
  // Fills due_ with the periodic updates (or publishes) due at t and advances their k.
  void CollectDuePeriodic(double t, bool publishes);
  void RunDueUpdates(double t);
  void RunDuePublishes(double t);
  // A Failed status throws; a termination is kept in status_.
  void Handle(EventStatus s);
  void PaceToRealTime();

  const System& system_;
  std::unique_ptr<Context> context_;
  SimulatorOptions options_;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<DiagramOde> ode_;
  bool initialized_ = false;
  SimulatorStats stats_;

  // Periodic events: the next index k of each (time = offset + k * period), preallocated scratch lists.
  std::vector<std::int64_t> next_k_;
  std::vector<EventRef> due_;
  std::vector<int> roots_;
  std::vector<CrossingDirection> directions_;
  double wall_start_ = 0.0;
  double sim_start_ = 0.0;
  std::uint64_t stamp_after_step_ = 0;
  SimulatorMonitor monitor_;
  EventStatus status_;  // the most severe status of the current step
};

}  // namespace palpate
