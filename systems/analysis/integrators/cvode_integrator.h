#pragma once
// Internal to palpate_integrators (includes SUNDIALS headers); made through MakeIntegrator.

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "systems/analysis/integrators/sundials_integrator.h"

namespace palpate {

/// SUNDIALS CVODE, a variable-order multistep integrator. "cvode-bdf": BDF (orders 1-5) with Newton iteration and
/// a dense direct linear solver on CVODE's finite-difference Jacobian, for stiff problems. "cvode-adams":
/// Adams-Moulton (orders 1-12) with fixed-point iteration, for non-stiff problems. Restart re-initializes
/// (CVodeReInit): a multistep method has no valid history after a discrete change, so it drops back to order 1 and
/// re-estimates the first step.
class CvodeIntegrator final : public SundialsIntegrator {
 public:
  enum class Method { kBdf, kAdams };
  explicit CvodeIntegrator(Method method);
  ~CvodeIntegrator() override;
  bool is_one_step() const override { return false; }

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

  Method method_;
  void* mem_ = nullptr;
  SUNMatrix jacobian_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
};

}  // namespace palpate
