#pragma once
// Internal to palpate_integrators (includes SUNDIALS headers; only the .cc files of this folder include it). The
// part every SUNDIALS-backed integrator shares: the SUNContext, the N_Vector that wraps the caller's state storage,
// the C callbacks that forward to the OdeSystem, and the Advance/Restart logic of integrator.h.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <string>
#include <vector>

#include "systems/analysis/integrator.h"

namespace palpate {

/// Base of the SUNDIALS integrators (CVODE, ARKODE ERKStep, ARKODE ARKStep).
///
/// Advance is a loop of one-step calls (CV_ONE_STEP / ARK_ONE_STEP) toward tstop, and x(tout) is interpolated from
/// the solver's dense output. Why not the solvers' "normal" mode with tout: the first step after an initialization
/// or restart is estimated from the distance to tout, so intermediate read-only touts would change the step sequence
/// and the result. Here steps depend on tstop only, and an intermediate tout changes nothing (tested to 1e-10).
/// A root the solver reports beyond tout (it searches the whole step) is kept pending and returned by the next
/// Advance whose tout reaches it, so the caller sees x(tout) first and the root afterwards, in time order.
class SundialsIntegrator : public Integrator {
 public:
  ~SundialsIntegrator() override;
  SundialsIntegrator(const SundialsIntegrator&) = delete;
  SundialsIntegrator& operator=(const SundialsIntegrator&) = delete;

  const std::string& name() const override { return name_; }
  void Initialize(OdeSystem* ode, double t0, double* x, const IntegratorSettings& settings,
                  const std::vector<CrossingDirection>& witness_directions) final;
  AdvanceResult Advance(double tout, double tstop) final;
  void Restart(double t) final;
  const std::vector<int>& roots_found() const override { return roots_found_; }
  const IntegratorStats& stats() const override { return stats_; }
  const std::string& error_message() const override { return error_message_; }

 protected:
  explicit SundialsIntegrator(std::string name);

  enum class StepOutcome { kStepped, kReachedStop, kRoot, kError };

  // Hooks of the concrete solver. Setup hooks throw std::runtime_error (use Check); per-step hooks return flags.
  virtual void CreateSolver(double t0) = 0;
  /// Frees the solver memory, linear and nonlinear solvers (idempotent). Called by the subclass destructor too.
  virtual void FreeSolver() = 0;
  /// One internal step toward tstop (the stop time is already set); *t_reached is the time y() now holds.
  virtual StepOutcome TakeStep(double tstop, double* t_reached, int* flag) = 0;
  virtual int SetStopTime(double tstop) = 0;
  /// Dense output: y() = x(t), t within the last step.
  virtual int Interpolate(double t) = 0;
  virtual double InternalTime() const = 0;
  virtual void GetRootInfo(int* roots) = 0;
  /// The solver's own counters since its last (re-)initialization: steps, jacobian_evals, rejected_steps.
  virtual void ReadSolverCounters(IntegratorStats* raw) const = 0;
  /// Restart the solver from y() at t. Multistep: re-initialize (call FoldSolverCounters first, the counters drop to
  /// zero); one-step: reset keeping the step size.
  virtual void RestartSolver(double t) = 0;
  virtual std::string FlagName(int flag) const = 0;

  /// Throws std::runtime_error naming the call, the flag and SUNDIALS' message when flag < 0.
  void Check(int flag, const char* call) const;
  void CheckNotNull(const void* p, const char* call) const;
  /// Adds the solver's counters to the running totals, before a re-initialization zeroes them.
  void FoldSolverCounters();

  SUNContext context() const { return ctx_; }
  N_Vector y() const { return y_; }
  /// Per-state absolute tolerances, or nullptr when the scalar settings().atol applies.
  N_Vector atol_vector() const { return atol_; }
  const IntegratorSettings& settings() const { return settings_; }
  int vector_length() const { return n_ > 0 ? n_ : 1; }
  int num_witnesses() const { return nw_; }
  int* root_directions() { return root_dirs_.data(); }

  static int RhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data);
  static int RootCallback(double t, N_Vector y, double* g, void* user_data);
  static void ErrorHandler(int error_code, const char* module, const char* function, char* msg, void* user_data);

 private:
  void ReleaseVectors();
  void UpdateStats();
  AdvanceResult Fail(double t, const std::string& what);
  AdvanceResult Reached(double t, AdvanceStatus status);

  std::string name_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector atol_ = nullptr;
  OdeSystem* ode_ = nullptr;
  int n_ = 0;
  int nw_ = 0;
  double dummy_x_[1] = {0.0};  ///< SUNDIALS cannot integrate a vector of length 0: one constant state stands in
  IntegratorSettings settings_;
  std::vector<int> root_dirs_;
  std::vector<int> roots_found_;
  std::vector<int> pending_roots_;
  bool initialized_ = false;
  bool failed_ = false;
  bool pending_root_ = false;  ///< the solver reported a root beyond the last tout
  double t_pending_ = 0.0;
  bool after_root_ = false;  ///< a root was returned: the rest of the last step is still to be searched
  double t_last_ = 0.0;      ///< the time x refers to
  IntegratorStats stats_;
  IntegratorStats folded_;  ///< solver counters of earlier (re-)initializations
  std::int64_t rhs_evals_ = 0;
  std::int64_t root_evals_ = 0;
  std::int64_t restarts_ = 0;
  // Failure reports from the callbacks (filled only on the failure path).
  std::string ode_failure_;
  std::string solver_message_;
  std::string error_message_;
};

}  // namespace palpate
