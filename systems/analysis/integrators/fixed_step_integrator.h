#pragma once
// Internal to palpate_integrators; made through MakeIntegrator ("euler", "rk4").

#include <string>
#include <vector>

#include "systems/analysis/integrator.h"

namespace palpate {

/// Fixed-step explicit Euler (order 1) and classical Runge-Kutta (order 4), for comparison with the variable-step
/// integrators. Steps of IntegratorSettings::fixed_step from the last Initialize/Restart; a step is shortened only to
/// land exactly on tstop, never for tout: x(tout) comes from a cubic Hermite interpolant over the step (the
/// endpoint states and derivatives; the end derivative is the next step's first stage, so it costs nothing).
/// Witness crossings are located on the same interpolant by the Illinois (modified regula falsi) method to 1e-12 s.
/// Everything Advance needs is allocated in Initialize.
class FixedStepIntegrator final : public Integrator {
 public:
  enum class Method { kEuler, kRk4 };
  explicit FixedStepIntegrator(Method method);

  const std::string& name() const override { return name_; }
  bool is_one_step() const override { return true; }
  void Initialize(OdeSystem* ode, double t0, double* x, const IntegratorSettings& settings,
                  const std::vector<CrossingDirection>& witness_directions) override;
  AdvanceResult Advance(double tout, double tstop) override;
  void Restart(double t) override;
  const std::vector<int>& roots_found() const override { return roots_found_; }
  const IntegratorStats& stats() const override { return stats_; }
  const std::string& error_message() const override { return error_message_; }

 private:
  bool Derivatives(double t, const double* x, double* xdot);
  bool Witnesses(double t, const double* x, double* g);
  /// One step of size h from (ta_, xa_, fa_) into (tb_, xb_, fb_).
  bool Step(double h, double t_end);
  /// x(t) on the Hermite interpolant of the last step [ta_, tb_].
  void Interpolate(double t, double* out) const;
  bool Counts(int i, double g_before, double g_after) const;
  /// Finds the earliest counted crossing in (t_search_, t_end]; on success leaves t_root_, x_ and g_root_ set.
  bool FindRoot(double t_end, const double* g_end, bool* found);
  AdvanceResult Fail(double t, const std::string& what);
  AdvanceResult Done(double t, AdvanceStatus status);

  std::string name_;
  Method method_;
  OdeSystem* ode_ = nullptr;
  double* x_ = nullptr;
  int n_ = 0;
  int nw_ = 0;
  double h_ = 1e-3;
  long max_steps_ = 100000;
  std::vector<CrossingDirection> directions_;
  // The last step [ta_, tb_]; the integrator's own state is (tb_, xb_, fb_).
  double ta_ = 0.0;
  double tb_ = 0.0;
  std::vector<double> xa_, fa_, xb_, fb_;
  std::vector<double> k2_, k3_, k4_, stage_;
  // Root search: witnesses are searched from (t_search_, g_search_) onward.
  double t_search_ = 0.0;
  std::vector<double> g_search_, g_end_, g_lo_, g_hi_, g_mid_, x_mid_;
  double t_out_ = 0.0;  ///< the time x_ refers to
  bool initialized_ = false;
  bool failed_ = false;
  std::vector<int> roots_found_;
  IntegratorStats stats_;
  std::string error_message_;
};

}  // namespace palpate
