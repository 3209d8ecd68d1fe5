#include "systems/analysis/integrators/arkode_dirk_integrator.h"

#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdlib>

namespace palpate {

ArkodeDirkIntegrator::ArkodeDirkIntegrator() : SundialsIntegrator("arkode-dirk") {}

ArkodeDirkIntegrator::~ArkodeDirkIntegrator() { FreeSolver(); }

void ArkodeDirkIntegrator::FreeSolver() {
  if (mem_ != nullptr) ARKStepFree(&mem_);
  if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
  if (jacobian_ != nullptr) SUNMatDestroy(jacobian_);
  mem_ = nullptr;
  linear_solver_ = nullptr;
  jacobian_ = nullptr;
}

void ArkodeDirkIntegrator::CreateSolver(double t0) {
  const IntegratorSettings& s = settings();
  // fe = NULL, fi = f: fully implicit.
  mem_ = ARKStepCreate(nullptr, &SundialsIntegrator::RhsCallback, t0, y(), context());
  CheckNotNull(mem_, "ARKStepCreate");
  Check(ARKStepSetErrHandlerFn(mem_, &SundialsIntegrator::ErrorHandler, this), "ARKStepSetErrHandlerFn");
  Check(ARKStepSetUserData(mem_, this), "ARKStepSetUserData");
  Check(ARKStepSetTableNum(mem_, ARKODE_SDIRK_5_3_4, ARKODE_ERK_NONE), "ARKStepSetTableNum");
  if (atol_vector() != nullptr) {
    Check(ARKStepSVtolerances(mem_, s.rtol, atol_vector()), "ARKStepSVtolerances");
  } else {
    Check(ARKStepSStolerances(mem_, s.rtol, s.atol), "ARKStepSStolerances");
  }
  Check(ARKStepSetMaxNumSteps(mem_, s.max_steps_per_advance > 0 ? s.max_steps_per_advance : 100000),
        "ARKStepSetMaxNumSteps");
  if (s.max_step > 0.0) Check(ARKStepSetMaxStep(mem_, s.max_step), "ARKStepSetMaxStep");
  if (s.initial_step > 0.0) Check(ARKStepSetInitStep(mem_, s.initial_step), "ARKStepSetInitStep");
  jacobian_ = SUNDenseMatrix(vector_length(), vector_length(), context());
  CheckNotNull(jacobian_, "SUNDenseMatrix");
  linear_solver_ = SUNLinSol_Dense(y(), jacobian_, context());
  CheckNotNull(linear_solver_, "SUNLinSol_Dense");
  Check(ARKStepSetLinearSolver(mem_, linear_solver_, jacobian_), "ARKStepSetLinearSolver");
  // Newton to a tight tolerance, with the matrix I - gamma J rebuilt every step (J itself is re-evaluated only every
  // 51 steps), as ARKODE's own Robertson example does (ark_robertson.c: convergence coefficient 1e-7, 8 iterations,
  // 20 error-test failures). With ARKODE's defaults (0.1, 3, 7, matrix every 20 steps) the stage errors were far
  // above the tolerance, measured here: a harmonic oscillator at rtol 1e-6 ended 2e-3 off (6.5e-7 with these
  // settings), and Robertson failed the error test repeatedly near t = 340 s (these settings reach 4e5 s in 5e3
  // steps). The extra Newton iterations and a small dense LU per step cost little next to that.
  Check(ARKStepSetLSetupFrequency(mem_, 1), "ARKStepSetLSetupFrequency");
  Check(ARKStepSetNonlinConvCoef(mem_, 1e-7), "ARKStepSetNonlinConvCoef");
  Check(ARKStepSetMaxNonlinIters(mem_, 8), "ARKStepSetMaxNonlinIters");
  Check(ARKStepSetMaxErrTestFails(mem_, 20), "ARKStepSetMaxErrTestFails");
  if (num_witnesses() > 0) {
    Check(ARKStepRootInit(mem_, num_witnesses(), &SundialsIntegrator::RootCallback), "ARKStepRootInit");
    Check(ARKStepSetRootDirection(mem_, root_directions()), "ARKStepSetRootDirection");
    Check(ARKStepSetNoInactiveRootWarn(mem_), "ARKStepSetNoInactiveRootWarn");
  }
}

SundialsIntegrator::StepOutcome ArkodeDirkIntegrator::TakeStep(double tstop, double* t_reached, int* flag) {
  *flag = ARKStepEvolve(mem_, tstop, y(), t_reached, ARK_ONE_STEP);
  if (*flag == ARK_ROOT_RETURN) return StepOutcome::kRoot;
  if (*flag == ARK_TSTOP_RETURN) return StepOutcome::kReachedStop;
  return *flag >= 0 ? StepOutcome::kStepped : StepOutcome::kError;
}

int ArkodeDirkIntegrator::SetStopTime(double tstop) { return ARKStepSetStopTime(mem_, tstop); }

int ArkodeDirkIntegrator::Interpolate(double t) { return ARKStepGetDky(mem_, t, 0, y()); }

double ArkodeDirkIntegrator::InternalTime() const {
  double t = 0.0;
  ARKStepGetCurrentTime(mem_, &t);
  return t;
}

void ArkodeDirkIntegrator::GetRootInfo(int* roots) { ARKStepGetRootInfo(mem_, roots); }

void ArkodeDirkIntegrator::ReadSolverCounters(IntegratorStats* raw) const {
  long steps = 0, error_test_fails = 0, solve_fails = 0, jac = 0;
  ARKStepGetNumSteps(mem_, &steps);
  ARKStepGetNumErrTestFails(mem_, &error_test_fails);
  ARKStepGetNumStepSolveFails(mem_, &solve_fails);
  ARKStepGetNumJacEvals(mem_, &jac);
  raw->steps = steps;
  raw->rejected_steps = error_test_fails + solve_fails;
  raw->jacobian_evals = jac;
}

void ArkodeDirkIntegrator::RestartSolver(double t) {
  // ARKStepReset keeps the counters and the step size: a one-step method needs no history.
  Check(ARKStepReset(mem_, t, y()), "ARKStepReset");
}

std::string ArkodeDirkIntegrator::FlagName(int flag) const {
  char* name = ARKStepGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "?";
  std::free(name);
  return result;
}

}  // namespace palpate
