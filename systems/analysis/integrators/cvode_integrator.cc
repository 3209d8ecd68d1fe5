#include "systems/analysis/integrators/cvode_integrator.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>

namespace palpate {

CvodeIntegrator::CvodeIntegrator(Method method)
    : SundialsIntegrator(method == Method::kBdf ? "cvode-bdf" : "cvode-adams"), method_(method) {}

CvodeIntegrator::~CvodeIntegrator() { FreeSolver(); }

void CvodeIntegrator::FreeSolver() {
  if (mem_ != nullptr) CVodeFree(&mem_);
  if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
  if (jacobian_ != nullptr) SUNMatDestroy(jacobian_);
  if (nonlinear_solver_ != nullptr) SUNNonlinSolFree(nonlinear_solver_);
  mem_ = nullptr;
  linear_solver_ = nullptr;
  jacobian_ = nullptr;
  nonlinear_solver_ = nullptr;
}

void CvodeIntegrator::CreateSolver(double t0) {
  const IntegratorSettings& s = settings();
  mem_ = CVodeCreate(method_ == Method::kBdf ? CV_BDF : CV_ADAMS, context());
  CheckNotNull(mem_, "CVodeCreate");
  Check(CVodeSetErrHandlerFn(mem_, &SundialsIntegrator::ErrorHandler, this), "CVodeSetErrHandlerFn");
  Check(CVodeInit(mem_, &SundialsIntegrator::RhsCallback, t0, y()), "CVodeInit");
  Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  if (atol_vector() != nullptr) {
    Check(CVodeSVtolerances(mem_, s.rtol, atol_vector()), "CVodeSVtolerances");
  } else {
    Check(CVodeSStolerances(mem_, s.rtol, s.atol), "CVodeSStolerances");
  }
  // Advance counts steps itself (one-step mode); CVODE's own limit applies per call and stays out of the way.
  Check(CVodeSetMaxNumSteps(mem_, s.max_steps_per_advance > 0 ? s.max_steps_per_advance : 100000),
        "CVodeSetMaxNumSteps");
  if (s.max_step > 0.0) Check(CVodeSetMaxStep(mem_, s.max_step), "CVodeSetMaxStep");
  if (s.initial_step > 0.0) Check(CVodeSetInitStep(mem_, s.initial_step), "CVodeSetInitStep");
  if (method_ == Method::kBdf) {
    jacobian_ = SUNDenseMatrix(vector_length(), vector_length(), context());
    CheckNotNull(jacobian_, "SUNDenseMatrix");
    linear_solver_ = SUNLinSol_Dense(y(), jacobian_, context());
    CheckNotNull(linear_solver_, "SUNLinSol_Dense");
    // No Jacobian function: CVODE builds it by finite differences (its calls counted as rhs evaluations).
    Check(CVodeSetLinearSolver(mem_, linear_solver_, jacobian_), "CVodeSetLinearSolver");
  } else {
    nonlinear_solver_ = SUNNonlinSol_FixedPoint(y(), 0, context());
    CheckNotNull(nonlinear_solver_, "SUNNonlinSol_FixedPoint");
    Check(CVodeSetNonlinearSolver(mem_, nonlinear_solver_), "CVodeSetNonlinearSolver");
  }
  if (num_witnesses() > 0) {
    Check(CVodeRootInit(mem_, num_witnesses(), &SundialsIntegrator::RootCallback), "CVodeRootInit");
    Check(CVodeSetRootDirection(mem_, root_directions()), "CVodeSetRootDirection");
    Check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }
}

SundialsIntegrator::StepOutcome CvodeIntegrator::TakeStep(double tstop, double* t_reached, int* flag) {
  *flag = CVode(mem_, tstop, y(), t_reached, CV_ONE_STEP);
  if (*flag == CV_ROOT_RETURN) return StepOutcome::kRoot;
  if (*flag == CV_TSTOP_RETURN) return StepOutcome::kReachedStop;
  return *flag >= 0 ? StepOutcome::kStepped : StepOutcome::kError;
}

int CvodeIntegrator::SetStopTime(double tstop) { return CVodeSetStopTime(mem_, tstop); }

int CvodeIntegrator::Interpolate(double t) { return CVodeGetDky(mem_, t, 0, y()); }

double CvodeIntegrator::InternalTime() const {
  double t = 0.0;
  CVodeGetCurrentTime(mem_, &t);
  return t;
}

void CvodeIntegrator::GetRootInfo(int* roots) { CVodeGetRootInfo(mem_, roots); }

void CvodeIntegrator::ReadSolverCounters(IntegratorStats* raw) const {
  long steps = 0, error_test_fails = 0, solve_fails = 0, jac = 0;
  CVodeGetNumSteps(mem_, &steps);
  CVodeGetNumErrTestFails(mem_, &error_test_fails);
  CVodeGetNumStepSolveFails(mem_, &solve_fails);
  if (method_ == Method::kBdf) CVodeGetNumJacEvals(mem_, &jac);
  raw->steps = steps;
  raw->rejected_steps = error_test_fails + solve_fails;
  raw->jacobian_evals = jac;
}

void CvodeIntegrator::RestartSolver(double t) {
  FoldSolverCounters();  // CVodeReInit zeroes CVODE's counters
  // Keeps the root functions, directions, tolerances and solvers; the history and the step size start afresh.
  Check(CVodeReInit(mem_, t, y()), "CVodeReInit");
}

std::string CvodeIntegrator::FlagName(int flag) const {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
  std::string result = name != nullptr ? name : "?";
  std::free(name);
  return result;
}

}  // namespace palpate
