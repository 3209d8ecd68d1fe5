#pragma once
// The one interface behind which every integrator of palpate sits (SUNDIALS CVODE and ARKODE, fixed-step Euler and
// RK4). The Simulator (simulator.h) drives it; an integrator knows nothing of systems, only of an OdeSystem.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "systems/framework/crossing_direction.h"

namespace palpate {

/// The right-hand side an integrator works on: xdot = f(t, x), plus witness functions g_i(t, x) whose zero crossings
/// the integrator locates. Implementations must not throw through the integrator's C code; they return false on
/// failure (a NaN, an exception caught by the implementation) and keep the reason themselves.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int num_states() const = 0;
  /// xdot = f(t, x). Returns false if the derivatives could not be computed (the integrator then stops).
  virtual bool CalcDerivatives(double t, const double* x, double* xdot) = 0;
  virtual int num_witnesses() const { return 0; }
  /// g[i] = witness i at (t, x). Returns false on failure.
  virtual bool CalcWitnesses(double t, const double* x, double* g) { return true; }
};

// CrossingDirection (kRising, kFalling, kEither) is in systems/framework/crossing_direction.h.

struct IntegratorSettings {
  double rtol = 1e-6;
  double atol = 1e-8;                  ///< scalar absolute tolerance, used when atol_per_state is empty
  std::vector<double> atol_per_state;  ///< optional, one per state
  double max_step = 0.0;               ///< 0: no limit
  double initial_step = 0.0;           ///< 0: the integrator estimates it
  double fixed_step = 1e-3;            ///< step of the fixed-step methods
  long max_steps_per_advance = 100000;
};

struct IntegratorStats {
  std::int64_t steps = 0;
  std::int64_t rhs_evals = 0;
  std::int64_t jacobian_evals = 0;
  std::int64_t rejected_steps = 0;  ///< error-test and convergence failures
  std::int64_t restarts = 0;        ///< Restart() calls (re-initializations or resets)
  std::int64_t root_evals = 0;
};

enum class AdvanceStatus {
  kReachedTime,  ///< x holds x(tout)
  kRootFound,    ///< x holds x(t_root) with t_root <= tout; see roots_found
  kFailure       ///< see error_message
};

struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::kReachedTime;
  double t = 0.0;  ///< the time x refers to
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// The name as chosen in code and scenario files (see MakeIntegrator).
  virtual const std::string& name() const = 0;
  /// True for one-step methods (explicit RK, DIRK, fixed step): they keep their step size across Restart().
  virtual bool is_one_step() const = 0;

  /// Binds the ODE and the state storage. x has ode.num_states() doubles; the integrator reads the initial state from
  /// it and writes every result back into it (the Simulator passes the diagram's contiguous continuous state).
  /// Witness directions: one per ode.num_witnesses().
  virtual void Initialize(OdeSystem* ode, double t0, double* x, const IntegratorSettings& settings,
                          const std::vector<CrossingDirection>& witness_directions) = 0;

  /// Integrates toward tout without stepping past tstop (tstop >= tout; pass tstop = tout to stop exactly there).
  /// Where tout < tstop the integrator may step beyond tout internally and interpolate x(tout) from its dense
  /// output, so read-only events cost no restart. Stops early at the first witness crossing.
  virtual AdvanceResult Advance(double tout, double tstop) = 0;

  /// The state in x was changed discretely at time t (or something the derivatives read was): restart from it.
  /// Multistep methods re-initialize; one-step methods keep their current step size (ARKODE's Reset).
  virtual void Restart(double t) = 0;

  /// After kRootFound: for each witness, +1 rising, -1 falling, 0 no crossing.
  virtual const std::vector<int>& roots_found() const = 0;
  virtual const IntegratorStats& stats() const = 0;
  virtual const std::string& error_message() const = 0;
};

/// Names: "cvode-bdf", "cvode-adams", "arkode-erk" (adaptive explicit 5(4)), "arkode-erk3" (adaptive explicit 3(2)),
/// "arkode-dirk" (implicit, for stiff problems), "euler", "rk4". Throws std::invalid_argument naming the unknown name and listing the known ones.
std::unique_ptr<Integrator> MakeIntegrator(const std::string& name);
/// The names MakeIntegrator accepts.
const std::vector<std::string>& IntegratorNames();

}  // namespace palpate
