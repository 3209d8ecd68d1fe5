#include "systems/analysis/simulator.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/leaf_system.h"

namespace palpate {
namespace {

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Two event times closer than this are the same instant (times from different periods differ by rounding only).
double TimeEpsilon(double t) { return 1e-10 * std::max(1.0, std::abs(t)); }

}  // namespace

// The diagram as the integrator sees it: derivatives and witnesses evaluated at the integrator's (t, x) through a
// view on its vector (no copy). Exceptions and NaNs are caught here and reported by the Simulator.
class Simulator::DiagramOde final : public OdeSystem {
 public:
  explicit DiagramOde(Context* context) : context_(context) {}
  int num_states() const override { return static_cast<int>(context_->continuous_state().size()); }
  int num_witnesses() const override { return static_cast<int>(context_->model().witnesses.size()); }

  bool CalcDerivatives(double t, const double* x, double* xdot) override {
    const int n = num_states();
    try {
      context_->SetTimeAndContinuousStateView(t, x);
      context_->CalcTimeDerivatives(Eigen::Map<Eigen::VectorXd>(xdot, n));
    } catch (const std::exception& e) {
      error_ = fmt::format("at t = {:.9g} s, the derivatives threw: {}", t, e.what());
      return false;
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(xdot[i]) || !std::isfinite(x[i])) {
        error_ = fmt::format("at t = {:.9g} s, {}", t,
                             DescribeState(i, std::isfinite(x[i]) ? xdot[i] : x[i], std::isfinite(x[i])));
        return false;
      }
    }
    return true;
  }

  bool CalcWitnesses(double t, const double* x, double* g) override {
    try {
      context_->SetTimeAndContinuousStateView(t, x);
      context_->CalcWitnesses(g);
    } catch (const std::exception& e) {
      error_ = fmt::format("at t = {:.9g} s, a witness function threw: {}", t, e.what());
      return false;
    }
    return true;
  }

  std::string DescribeState(int i, double value, bool in_derivative) const {
    for (const LeafSlot& s : context_->model().leaves)
      if (i >= s.xc_offset && i < s.xc_offset + s.xc_size)
        return fmt::format("system '{}': {} of its continuous state component {} is {}", s.path,
                           in_derivative ? "the derivative" : "the value", i - s.xc_offset, value);
    return fmt::format("continuous state component {} is {}", i, value);
  }

  const std::string& error() const { return error_; }
  void clear_error() { error_.clear(); }

 private:
  Context* context_;
  std::string error_;
};

Simulator::Simulator(const System& system, SimulatorOptions options)
    : Simulator(system, system.CreateDefaultContext(), std::move(options)) {}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context, SimulatorOptions options)
    : system_(system), context_(std::move(context)), options_(std::move(options)) {
  if (!context_) throw std::invalid_argument("Simulator: null context");
  if (&context_->system() != &system)
    throw std::invalid_argument(
        fmt::format("Simulator: the context belongs to '{}', not to '{}'", context_->system().name(), system.name()));
  integrator_ = MakeIntegrator(options_.integrator);
  ode_ = std::make_unique<DiagramOde>(context_.get());
  const CompiledModel& m = context_->model();
  next_k_.assign(m.periodic_events.size(), 0);
  due_.reserve(m.periodic_events.size() + m.per_step_events.size());
  roots_.reserve(m.witnesses.size());
  for (const WitnessRef& w : m.witnesses)
    directions_.push_back(m.leaves[w.leaf].system->witnesses()[w.witness].direction);
}

Simulator::~Simulator() = default;

OdeSystem& Simulator::diagram_ode() { return *ode_; }

namespace {
const EventDeclaration& Declaration(const CompiledModel& m, const EventRef& r) {
  return m.leaves[r.leaf].system->events()[r.event];
}
double EventTime(const EventDeclaration& e, std::int64_t k) { return e.offset + static_cast<double>(k) * e.period; }
}  // namespace

void Simulator::Handle(EventStatus s) {
  if (s.failed())
    throw std::runtime_error(fmt::format(
        "simulation of '{}' stopped at t = {:.9g} s: {}{}", system_.name(), context_->time(),
        s.system() ? fmt::format("system '{}' failed: ", s.system()->PathName()) : std::string("the monitor failed: "),
        s.message()));
  status_.KeepMoreSevere(std::move(s));
}

void Simulator::Initialize() {
  Context& c = *context_;
  const CompiledModel& m = c.model();
  status_ = EventStatus::Succeeded();
  EventStatus init;
  c.RunInitializationEvents(&init);
  Handle(std::move(init));
  const double t0 = c.time();
  for (std::size_t i = 0; i < m.periodic_events.size(); ++i) {
    const EventDeclaration& e = Declaration(m, m.periodic_events[i]);
    std::int64_t k = static_cast<std::int64_t>(std::ceil((t0 - e.offset) / e.period - 1e-9));
    if (k < 0) k = 0;
    next_k_[i] = k;
  }
  if (c.continuous_state().size() > 0) {
    IntegratorSettings s;
    s.rtol = options_.rtol;
    s.atol = options_.atol;
    s.atol_per_state = options_.atol_per_state;
    s.max_step = options_.max_step;
    s.initial_step = options_.initial_step;
    s.fixed_step = options_.fixed_step;
    integrator_->Initialize(ode_.get(), t0, c.get_mutable_continuous_state().data(), s, directions_);
  }
  initialized_ = true;
  wall_start_ = WallSeconds();
  sim_start_ = t0;
  RunDuePublishes(t0);  // the initial record of loggers
  stamp_after_step_ = c.stamp();
}

void Simulator::CollectDuePeriodic(double t, bool publishes) {
  const CompiledModel& m = context_->model();
  due_.clear();
  const double eps = TimeEpsilon(t);
  for (std::size_t i = 0; i < m.periodic_events.size(); ++i) {
    const EventDeclaration& e = Declaration(m, m.periodic_events[i]);
    if ((e.action == EventAction::kPublish) != publishes) continue;
    if (EventTime(e, next_k_[i]) <= t + eps) {
      due_.push_back(m.periodic_events[i]);
      ++next_k_[i];
    }
  }
}

void Simulator::RunDueUpdates(double t) {
  Context& c = *context_;
  const CompiledModel& m = c.model();
  CollectDuePeriodic(t, false);
  stats_.discrete_updates += static_cast<std::int64_t>(due_.size());
  const std::size_t periodic = due_.size();
  for (const EventRef& r : m.per_step_events)
    if (Declaration(m, r).action != EventAction::kPublish) due_.push_back(r);
  stats_.per_step_events += static_cast<std::int64_t>(due_.size() - periodic);
  if (due_.empty()) return;
  EventStatus s;
  const bool restart = c.RunUpdates(due_.data(), static_cast<int>(due_.size()), &s);
  Handle(std::move(s));
  if (restart && c.continuous_state().size() > 0) integrator_->Restart(t);
}

void Simulator::RunDuePublishes(double t) {
  Context& c = *context_;
  const CompiledModel& m = c.model();
  CollectDuePeriodic(t, true);
  stats_.periodic_publishes += static_cast<std::int64_t>(due_.size());
  for (const EventRef& r : m.per_step_events)
    if (Declaration(m, r).action == EventAction::kPublish) due_.push_back(r);
  if (due_.empty()) return;
  EventStatus s;
  c.RunPublishes(due_.data(), static_cast<int>(due_.size()), &s);
  Handle(std::move(s));
}

void Simulator::PaceToRealTime() {
  if (options_.realtime_rate <= 0.0) return;
  const double target = wall_start_ + (context_->time() - sim_start_) / options_.realtime_rate;
  const double now = WallSeconds();
  if (target > now) {
    const double dt = target - now;
    timespec ts{static_cast<time_t>(dt), static_cast<long>((dt - std::floor(dt)) * 1e9)};
    nanosleep(&ts, nullptr);
  }
}

SimulatorStatus Simulator::AdvanceTo(double t_final) {
  Context& c = *context_;
  if (!initialized_) Initialize();
  if (t_final < c.time())
    throw std::invalid_argument(
        fmt::format("Simulator::AdvanceTo({}) is before the current time {}", t_final, c.time()));
  const double wall0 = WallSeconds();
  const CompiledModel& m = c.model();
  const bool continuous = c.continuous_state().size() > 0;
  // State changed by hand since the last step: the integrator must start from it.
  if (continuous && c.stamp() != stamp_after_step_) integrator_->Restart(c.time());

  // A termination of the initialization events ends the first AdvanceTo before it steps.
  while (status_.succeeded()) {
    const double t = c.time();
    if (t >= t_final) break;
    // 1-2. Discrete updates due now, and per-step updates. A termination among them ends the advance here.
    RunDueUpdates(t);
    if (!status_.succeeded()) break;
    // 3. Integrate to the next event that restarts (tstop), stopping on the way at read-only events (tout).
    double t_stop = t_final;
    double t_out = t_final;
    for (std::size_t i = 0; i < m.periodic_events.size(); ++i) {
      const EventRef& r = m.periodic_events[i];
      const EventDeclaration& e = Declaration(m, r);
      const double te = EventTime(e, next_k_[i]);
      t_out = std::min(t_out, te);
      const bool restarts = e.action != EventAction::kPublish && m.leaves[r.leaf].update_restarts_integrator;
      if (restarts) t_stop = std::min(t_stop, te);
    }
    t_out = std::min(t_out, t_stop);
    ++stats_.advance_calls;
    if (!continuous) {
      c.SetTime(t_out);
    } else {
      ode_->clear_error();
      const AdvanceResult result = integrator_->Advance(t_out, t_stop);
      c.ReleaseContinuousStateView();
      c.SetTime(result.t);
      if (result.status == AdvanceStatus::kFailure) {
        const std::string& why = ode_->error().empty() ? integrator_->error_message() : ode_->error();
        throw std::runtime_error(fmt::format("simulation of '{}' failed at t = {:.9g} s with integrator '{}': {}",
                                             system_.name(), result.t, integrator_->name(), why));
      }
      if (result.status == AdvanceStatus::kRootFound) {
        roots_.clear();
        const auto& found = integrator_->roots_found();
        for (int w = 0; w < static_cast<int>(found.size()); ++w)
          if (found[w] != 0) roots_.push_back(w);
        stats_.witness_events += static_cast<std::int64_t>(roots_.size());
        EventStatus s;
        c.RunWitnessHandlers(roots_.data(), static_cast<int>(roots_.size()), &s);
        Handle(std::move(s));
        integrator_->Restart(result.t);
      }
    }
    // 4. Publishes due at the new time.
    RunDuePublishes(c.time());
    // 5. The monitor.
    if (monitor_) Handle(monitor_(c));
    PaceToRealTime();
  }
  stamp_after_step_ = c.stamp();
  stats_.wall_s += WallSeconds() - wall0;
  SimulatorStatus result;
  result.time = c.time();
  if (status_.reached_termination()) {
    result.reason = SimulatorStatus::Reason::kReachedTermination;
    result.system = status_.system();
    result.message = status_.message();
    status_ = EventStatus::Succeeded();  // a later AdvanceTo goes on from here
  }
  return result;
}

SimulatorStats Simulator::stats() const {
  SimulatorStats s = stats_;
  const IntegratorStats& i = integrator_->stats();
  s.steps = i.steps;
  s.rhs_evals = i.rhs_evals;
  s.jacobian_evals = i.jacobian_evals;
  s.rejected_steps = i.rejected_steps;
  s.integrator_restarts = i.restarts;
  return s;
}

}  // namespace palpate
