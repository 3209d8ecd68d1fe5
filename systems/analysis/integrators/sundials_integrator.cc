#include "systems/analysis/integrators/sundials_integrator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace palpate {

SundialsIntegrator::SundialsIntegrator(std::string name) : name_(std::move(name)) {
  // SUNDIALS 6: the context is mandatory, created before and freed after every other SUNDIALS object.
  if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr) {
    throw std::runtime_error(name_ + ": SUNContext_Create failed");
  }
}

SundialsIntegrator::~SundialsIntegrator() {
  // The subclass destructor has freed the solver already (FreeSolver); the vectors and the context go last.
  ReleaseVectors();
  SUNContext_Free(&ctx_);
}

void SundialsIntegrator::ReleaseVectors() {
  if (y_ != nullptr) N_VDestroy(y_);  // N_VMake_Serial vector: does not own x
  if (atol_ != nullptr) N_VDestroy(atol_);
  y_ = nullptr;
  atol_ = nullptr;
}

void SundialsIntegrator::Check(int flag, const char* call) const {
  if (flag >= 0) return;
  throw std::runtime_error(fmt::format("{}: {} failed with {} ({}){}{}", name_, call, FlagName(flag), flag,
                                       solver_message_.empty() ? "" : ": ", solver_message_));
}

void SundialsIntegrator::CheckNotNull(const void* p, const char* call) const {
  if (p == nullptr) throw std::runtime_error(fmt::format("{}: {} returned NULL (out of memory?)", name_, call));
}

void SundialsIntegrator::Initialize(OdeSystem* ode, double t0, double* x, const IntegratorSettings& settings,
                                    const std::vector<CrossingDirection>& witness_directions) {
  if (ode == nullptr) throw std::invalid_argument(name_ + ": Initialize got a null OdeSystem");
  const int n = ode->num_states();
  const int nw = ode->num_witnesses();
  if (n < 0 || nw < 0) throw std::invalid_argument(name_ + ": OdeSystem reports a negative size");
  if (n > 0 && x == nullptr) throw std::invalid_argument(name_ + ": Initialize got a null state pointer");
  if (static_cast<int>(witness_directions.size()) != nw) {
    throw std::invalid_argument(
        fmt::format("{}: Initialize got {} witness directions for {} witnesses; pass one "
                    "CrossingDirection per witness",
                    name_, witness_directions.size(), nw));
  }
  if (!(settings.rtol > 0.0)) {
    throw std::invalid_argument(fmt::format("{}: IntegratorSettings::rtol = {} must be > 0", name_, settings.rtol));
  }
  if (!settings.atol_per_state.empty() && static_cast<int>(settings.atol_per_state.size()) != n) {
    throw std::invalid_argument(fmt::format("{}: IntegratorSettings::atol_per_state has {} entries for {} states",
                                            name_, settings.atol_per_state.size(), n));
  }
  if (!(settings.atol >= 0.0) ||
      std::any_of(settings.atol_per_state.begin(), settings.atol_per_state.end(), [](double a) { return !(a >= 0); })) {
    throw std::invalid_argument(name_ + ": IntegratorSettings absolute tolerances must be >= 0");
  }
  FreeSolver();
  ReleaseVectors();
  initialized_ = false;
  ode_ = ode;
  n_ = n;
  nw_ = nw;
  settings_ = settings;
  dummy_x_[0] = 0.0;
  y_ = N_VMake_Serial(vector_length(), n > 0 ? x : dummy_x_, ctx_);
  CheckNotNull(y_, "N_VMake_Serial");
  if (!settings.atol_per_state.empty() && n > 0) {
    atol_ = N_VNew_Serial(n, ctx_);
    CheckNotNull(atol_, "N_VNew_Serial");
    std::copy(settings.atol_per_state.begin(), settings.atol_per_state.end(), N_VGetArrayPointer(atol_));
  }
  root_dirs_.resize(nw);
  for (int i = 0; i < nw; ++i) {
    // SUNDIALS: +1 counts increasing crossings only, -1 decreasing only, 0 both.
    const CrossingDirection d = witness_directions[i];
    root_dirs_[i] = d == CrossingDirection::kRising ? 1 : d == CrossingDirection::kFalling ? -1 : 0;
  }
  roots_found_.assign(nw, 0);
  pending_roots_.assign(nw, 0);
  stats_ = IntegratorStats{};
  folded_ = IntegratorStats{};
  rhs_evals_ = root_evals_ = restarts_ = 0;
  ode_failure_.clear();
  solver_message_.clear();
  error_message_.clear();
  CreateSolver(t0);
  failed_ = false;
  pending_root_ = false;
  after_root_ = false;
  t_last_ = t0;
  initialized_ = true;
}

void SundialsIntegrator::FoldSolverCounters() {
  IntegratorStats raw;
  ReadSolverCounters(&raw);
  // With no step since the last re-initialization the counters were folded already (CVODE zeroes its linear
  // solver's counters only lazily, at the first step after CVodeReInit).
  if (raw.steps == 0) return;
  folded_.steps += raw.steps;
  folded_.jacobian_evals += raw.jacobian_evals;
  folded_.rejected_steps += raw.rejected_steps;
}

void SundialsIntegrator::UpdateStats() {
  IntegratorStats raw;
  ReadSolverCounters(&raw);
  stats_.steps = folded_.steps + raw.steps;
  stats_.jacobian_evals = folded_.jacobian_evals + raw.jacobian_evals;
  stats_.rejected_steps = folded_.rejected_steps + raw.rejected_steps;
  stats_.rhs_evals = rhs_evals_;  // counted in the callback: includes finite-difference Jacobian evaluations
  stats_.root_evals = root_evals_;
  stats_.restarts = restarts_;
}

AdvanceResult SundialsIntegrator::Fail(double t, const std::string& what) {
  failed_ = true;
  error_message_ = fmt::format("{}: {}", name_, what);
  UpdateStats();
  AdvanceResult r;
  r.status = AdvanceStatus::kFailure;
  r.t = t;
  return r;
}

AdvanceResult SundialsIntegrator::Reached(double t, AdvanceStatus status) {
  t_last_ = t;
  UpdateStats();
  AdvanceResult r;
  r.status = status;
  r.t = t;
  return r;
}

AdvanceResult SundialsIntegrator::Advance(double tout, double tstop) {
  if (!initialized_) return Fail(t_last_, "Advance called before Initialize");
  if (failed_) {
    AdvanceResult r;
    r.status = AdvanceStatus::kFailure;
    r.t = t_last_;
    return r;
  }
  if (!(tout >= t_last_)) {
    return Fail(t_last_,
                fmt::format("Advance to tout = {:.17g} is behind the current time t = {:.17g}", tout, t_last_));
  }
  if (tstop < tout) tstop = tout;
  std::fill(roots_found_.begin(), roots_found_.end(), 0);

  if (pending_root_) {
    if (t_pending_ <= tout) {
      pending_root_ = false;
      after_root_ = true;
      roots_found_ = pending_roots_;
      if (Interpolate(t_pending_) < 0) return Fail(t_pending_, "dense output at a pending root failed");
      return Reached(t_pending_, AdvanceStatus::kRootFound);
    }
    if (Interpolate(tout) < 0) return Fail(tout, "dense output failed");
    return Reached(tout, AdvanceStatus::kReachedTime);
  }
  if (tout == t_last_) return Reached(tout, AdvanceStatus::kReachedTime);
  // Within the last step and no root left to search there: read-only output, no solver step.
  if (!after_root_ && tout <= InternalTime()) {
    if (Interpolate(tout) < 0) return Fail(tout, "dense output failed");
    return Reached(tout, AdvanceStatus::kReachedTime);
  }
  if (tstop > InternalTime()) {
    const int flag = SetStopTime(tstop);
    if (flag < 0) return Fail(t_last_, fmt::format("setting the stop time {:.17g} failed: {}", tstop, FlagName(flag)));
  }

  const long max_steps = settings_.max_steps_per_advance > 0 ? settings_.max_steps_per_advance : 100000;
  for (long steps = 0;; ++steps) {
    if (steps >= max_steps) {
      return Fail(InternalTime(), fmt::format("more than {} steps between t = {:.17g} and tout = {:.17g}; reached "
                                              "t = {:.17g} (raise IntegratorSettings::max_steps_per_advance or "
                                              "check the problem's stiffness)",
                                              max_steps, t_last_, tout, InternalTime()));
    }
    double t_reached = 0.0;
    int flag = 0;
    const StepOutcome outcome = TakeStep(tstop, &t_reached, &flag);
    after_root_ = false;
    if (!ode_failure_.empty()) {
      // An OdeSystem failure stops the integration even where the solver would treat it as recoverable (CVODE's
      // fixed-point iteration shrinks the step and creeps toward the failing time forever).
      return Fail(InternalTime(), fmt::format("{} (solver at t = {:.17g})", ode_failure_, InternalTime()));
    }
    switch (outcome) {
      case StepOutcome::kError: {
        const double t_fail = InternalTime();
        std::string what =
            ode_failure_.empty()
                ? fmt::format("the solver failed at t = {:.17g} with {} ({})", t_fail, FlagName(flag), flag)
                : fmt::format("{} (solver stopped at t = {:.17g} with {})", ode_failure_, t_fail, FlagName(flag));
        if (!solver_message_.empty()) what += ": " + solver_message_;
        return Fail(t_fail, what);
      }
      case StepOutcome::kRoot:
        if (t_reached <= tout) {
          GetRootInfo(roots_found_.data());
          after_root_ = true;
          return Reached(t_reached, AdvanceStatus::kRootFound);
        }
        GetRootInfo(pending_roots_.data());
        pending_root_ = true;
        t_pending_ = t_reached;
        if (Interpolate(tout) < 0) return Fail(tout, "dense output failed");
        return Reached(tout, AdvanceStatus::kReachedTime);
      case StepOutcome::kReachedStop:
      case StepOutcome::kStepped:
        if (t_reached >= tout || outcome == StepOutcome::kReachedStop) {
          if (t_reached != tout && Interpolate(tout) < 0) return Fail(tout, "dense output failed");
          return Reached(tout, AdvanceStatus::kReachedTime);
        }
        break;
    }
  }
}

void SundialsIntegrator::Restart(double t) {
  if (!initialized_) return;
  pending_root_ = false;
  after_root_ = false;
  failed_ = false;
  ode_failure_.clear();
  solver_message_.clear();
  RestartSolver(t);
  ++restarts_;
  t_last_ = t;
  stats_.restarts = restarts_;
}

int SundialsIntegrator::RhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<SundialsIntegrator*>(user_data);
  ++self->rhs_evals_;
  const double* x = N_VGetArrayPointer(y);
  double* xdot = N_VGetArrayPointer(ydot);
  if (self->n_ == 0) {
    xdot[0] = 0.0;
    double unused[1];
    return self->ode_->CalcDerivatives(t, x, unused) ? 0 : -1;
  }
  if (!self->ode_->CalcDerivatives(t, x, xdot)) {
    self->ode_failure_ = fmt::format("OdeSystem::CalcDerivatives failed at t = {:.17g}", t);
    return -1;  // unrecoverable: the integrator stops (integrator.h)
  }
  for (int i = 0; i < self->n_; ++i) {
    if (!std::isfinite(xdot[i])) {
      self->ode_failure_ =
          fmt::format("the derivative of state {} is {} at t = {:.17g} (state {} = {})", i, xdot[i], t, i, x[i]);
      return -1;
    }
  }
  return 0;
}

int SundialsIntegrator::RootCallback(double t, N_Vector y, double* g, void* user_data) {
  auto* self = static_cast<SundialsIntegrator*>(user_data);
  ++self->root_evals_;
  if (!self->ode_->CalcWitnesses(t, N_VGetArrayPointer(y), g)) {
    self->ode_failure_ = fmt::format("OdeSystem::CalcWitnesses failed at t = {:.17g}", t);
    return -1;
  }
  return 0;
}

void SundialsIntegrator::ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                                      void* user_data) {
  // Warnings (error_code > 0) are dropped; errors are kept for error_message() instead of being printed.
  if (error_code >= 0) return;
  auto* self = static_cast<SundialsIntegrator*>(user_data);
  self->solver_message_ = fmt::format("{} {}: {}", module ? module : "", function ? function : "", msg ? msg : "");
}

}  // namespace palpate
