#pragma once
// Internal to palpate_integrators (includes SUNDIALS headers); made through MakeIntegrator.

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "systems/analysis/integrators/sundials_integrator.h"

namespace palpate {

/// "arkode-dirk": SUNDIALS ARKODE's ARKStep, fully implicit (the whole right-hand side as f_I), with its default
/// 4th-order L-stable SDIRK (ARKODE_SDIRK_5_3_4, embedded 3rd order), Newton iteration and a dense direct linear
/// solver on ARKODE's finite-difference Jacobian: for stiff problems. One-step: Restart is ARKStepReset, which keeps
/// the step size.
class ArkodeDirkIntegrator final : public SundialsIntegrator {
 public:
  ArkodeDirkIntegrator();
  ~ArkodeDirkIntegrator() override;
  bool is_one_step() const override { return true; }

 private:
  void CreateSolver(double t0) override;
  void FreeSolver() override;
  StepOutcome TakeStep(double tstop, double* t_reached, int* flag) override;
  int SetStopTime(double tstop) override;
  int Interpolate(double t) override;
  double InternalTime() const override;
  void GetRootInfo(int* roots) override;
  void ReadSolverCounters(IntegratorStats* raw) const override;
  void RestartSolver(double t) override;
  std::string FlagName(int flag) const override;

  void* mem_ = nullptr;
  SUNMatrix jacobian_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
};

}  // namespace palpate
