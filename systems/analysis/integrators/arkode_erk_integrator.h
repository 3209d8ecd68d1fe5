#pragma once
// Internal to palpate_integrators (includes SUNDIALS headers); made through MakeIntegrator.

#include "systems/analysis/integrators/sundials_integrator.h"

namespace palpate {

/// "arkode-erk": SUNDIALS ARKODE's ERKStep with the adaptive explicit Dormand-Prince 5(4) pair (7 stages, FSAL),
/// for non-stiff problems. One-step: Restart is ERKStepReset, which keeps the current step size (a full
/// ERKStepReInit would re-estimate it at a cost of about 25 right-hand sides per 2 ms window).
class ArkodeErkIntegrator final : public SundialsIntegrator {
 public:
  ArkodeErkIntegrator();
  ~ArkodeErkIntegrator() override;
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
};

}  // namespace palpate
