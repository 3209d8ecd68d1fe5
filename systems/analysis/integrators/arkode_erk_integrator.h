#pragma once
// Internal to palpate_integrators (includes SUNDIALS headers); made through MakeIntegrator.

#include "systems/analysis/integrators/sundials_integrator.h"

namespace palpate {

/// SUNDIALS ARKODE's ERKStep with an adaptive explicit Runge-Kutta pair, for non-stiff problems:
///   "arkode-erk"   Dormand-Prince 5(4): 7 stages, first same as last (FSAL), 6 right-hand sides per step;
///   "arkode-erk3"  Bogacki-Shampine 3(2): 4 stages, FSAL, 3 right-hand sides per step.
/// (ARKODE's Heun-Euler 2(1) is not offered: SUNDIALS 6.4 takes one right-hand side per step with it, reusing the
/// last stage, taken at the Euler predictor, as the next step's first, which is not the Heun method.)
/// Where the step is bounded by the events (a 500 Hz controller restarts the integrator every 2 ms) rather than by
/// the error test, the lower-order pairs take as many steps at a fraction of the right-hand sides. One-step:
/// Restart is ERKStepReset, which keeps the current step size (a full ERKStepReInit would re-estimate it at a cost
/// of about 25 right-hand sides per 2 ms window).
class ArkodeErkIntegrator final : public SundialsIntegrator {
 public:
  enum class Tableau { kDormandPrince54, kBogackiShampine32 };
  explicit ArkodeErkIntegrator(Tableau tableau);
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

  Tableau tableau_;
  void* mem_ = nullptr;
};

}  // namespace palpate
