#include "systems/analysis/integrators/arkode_erk_integrator.h"

#include <arkode/arkode_erkstep.h>

#include <cstdlib>

namespace palpate {

ArkodeErkIntegrator::ArkodeErkIntegrator() : SundialsIntegrator("arkode-erk") {}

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
  Check(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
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
  // ERKStepReset keeps the counters and the step size: a one-step method needs no history.
  Check(ERKStepReset(mem_, t, y()), "ERKStepReset");
}

std::string ArkodeErkIntegrator::FlagName(int flag) const {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "?";
  std::free(name);
  return result;
}

}  // namespace palpate
