#include "systems/analysis/integrators/arkode_erk_integrator.h"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cstdlib>

namespace palpate {

namespace {

const char* TableauName(ArkodeErkIntegrator::Tableau t) {
  switch (t) {
    case ArkodeErkIntegrator::Tableau::kBogackiShampine32:
      return "arkode-erk3";
    case ArkodeErkIntegrator::Tableau::kDormandPrince54:
      break;
  }
  return "arkode-erk";
}

ARKODE_ERKTableID TableauId(ArkodeErkIntegrator::Tableau t) {
  switch (t) {
    case ArkodeErkIntegrator::Tableau::kBogackiShampine32:
      return ARKODE_BOGACKI_SHAMPINE_4_2_3;
    case ArkodeErkIntegrator::Tableau::kDormandPrince54:
      break;
  }
  return ARKODE_DORMAND_PRINCE_7_4_5;
}

}  // namespace

ArkodeErkIntegrator::ArkodeErkIntegrator(Tableau tableau)
    : SundialsIntegrator(TableauName(tableau)), tableau_(tableau) {}

ArkodeErkIntegrator::~ArkodeErkIntegrator() { FreeSolver(); }

void ArkodeErkIntegrator::FreeSolver() {
  if (mem_ != nullptr) ERKStepFree(&mem_);
  mem_ = nullptr;
}

void ArkodeErkIntegrator::CreateSolver(double t0) {
  const IntegratorSettings& s = settings();
  mem_ = ERKStepCreate(&SundialsIntegrator::RhsCallback, t0, y(), context());
  CheckNotNull(mem_, "ERKStepCreate");
  Check(ERKStepSetErrHandlerFn(mem_, &SundialsIntegrator::ErrorHandler, this), "ERKStepSetErrHandlerFn");
  Check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
  Check(ERKStepSetTableNum(mem_, TableauId(tableau_)), "ERKStepSetTableNum");
  // A cubic Hermite interpolant needs only the right-hand sides at the step's ends, which the FSAL method has;
  // the default (degree 5 for a 5th-order method) evaluates the right-hand side six more times inside each step
  // that ends at an output or stop time, which at 500 Hz restarts nearly doubled the cost of a press. Dense output
  // is only read at read-only events and witness localization, where third order is ample at these steps.
  Check(ERKStepSetInterpolantDegree(mem_, 3), "ERKStepSetInterpolantDegree");
  if (atol_vector() != nullptr) {
    Check(ERKStepSVtolerances(mem_, s.rtol, atol_vector()), "ERKStepSVtolerances");
  } else {
    Check(ERKStepSStolerances(mem_, s.rtol, s.atol), "ERKStepSStolerances");
  }
  Check(ERKStepSetMaxNumSteps(mem_, s.max_steps_per_advance > 0 ? s.max_steps_per_advance : 100000),
        "ERKStepSetMaxNumSteps");
  if (s.max_step > 0.0) Check(ERKStepSetMaxStep(mem_, s.max_step), "ERKStepSetMaxStep");
  if (s.initial_step > 0.0) Check(ERKStepSetInitStep(mem_, s.initial_step), "ERKStepSetInitStep");
  if (num_witnesses() > 0) {
    Check(ERKStepRootInit(mem_, num_witnesses(), &SundialsIntegrator::RootCallback), "ERKStepRootInit");
    Check(ERKStepSetRootDirection(mem_, root_directions()), "ERKStepSetRootDirection");
    Check(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
  }
}

SundialsIntegrator::StepOutcome ArkodeErkIntegrator::TakeStep(double tstop, double* t_reached, int* flag) {
  *flag = ERKStepEvolve(mem_, tstop, y(), t_reached, ARK_ONE_STEP);
  if (*flag == ARK_ROOT_RETURN) return StepOutcome::kRoot;
  if (*flag == ARK_TSTOP_RETURN) return StepOutcome::kReachedStop;
  return *flag >= 0 ? StepOutcome::kStepped : StepOutcome::kError;
}

int ArkodeErkIntegrator::SetStopTime(double tstop) { return ERKStepSetStopTime(mem_, tstop); }

int ArkodeErkIntegrator::Interpolate(double t) { return ERKStepGetDky(mem_, t, 0, y()); }

double ArkodeErkIntegrator::InternalTime() const {
  double t = 0.0;
  ERKStepGetCurrentTime(mem_, &t);
  return t;
}

void ArkodeErkIntegrator::GetRootInfo(int* roots) { ERKStepGetRootInfo(mem_, roots); }

void ArkodeErkIntegrator::ReadSolverCounters(IntegratorStats* raw) const {
  long steps = 0, error_test_fails = 0;
  ERKStepGetNumSteps(mem_, &steps);
  ERKStepGetNumErrTestFails(mem_, &error_test_fails);
  raw->steps = steps;
  raw->rejected_steps = error_test_fails;
  raw->jacobian_evals = 0;
}

void ArkodeErkIntegrator::RestartSolver(double t) {
  // A one-step method needs no history, but ERKStepReset forgets the step size and estimates a new one (several
  // right-hand sides) at every restart: at a 500 Hz controller's restarts that was half the cost of a press. The
  // last accepted step, doubled, is the first step after a jump of the inputs instead (a step cut short by the stop
  // time would otherwise shrink the steps tick after tick); the error test rejects it if the jump needs a smaller
  // one, and the solver clips it at the stop time.
  double h_last = 0.0;
  if (ERKStepGetLastStep(mem_, &h_last) == ARK_SUCCESS && h_last > 0.0) {
    const IntegratorSettings& s = settings();
    double h0 = 2.0 * h_last;
    if (s.max_step > 0.0) h0 = std::min(h0, s.max_step);
    Check(ERKStepReset(mem_, t, y()), "ERKStepReset");
    Check(ERKStepSetInitStep(mem_, h0), "ERKStepSetInitStep");  // after the reset, which clears it
    return;
  }
  Check(ERKStepReset(mem_, t, y()), "ERKStepReset");
}

std::string ArkodeErkIntegrator::FlagName(int flag) const {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "?";
  std::free(name);
  return result;
}

}  // namespace palpate
