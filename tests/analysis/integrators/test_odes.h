#pragma once
// OdeSystems with known solutions, shared by the integrator tests (header only; test programs only).

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "systems/analysis/integrator.h"

namespace palpate::test {

/// x' = -lambda x.
class ExponentialDecay : public OdeSystem {
 public:
  explicit ExponentialDecay(double lambda = 1.0) : lambda_(lambda) {}
  int num_states() const override { return 1; }
  bool CalcDerivatives(double, const double* x, double* xdot) override {
    xdot[0] = -lambda_ * x[0];
    return true;
  }
  double Exact(double x0, double t) const { return x0 * std::exp(-lambda_ * t); }

 private:
  double lambda_;
};

/// p' = v, v' = -omega^2 p: p = cos(omega t) from p = 1, v = 0.
class HarmonicOscillator : public OdeSystem {
 public:
  explicit HarmonicOscillator(double omega) : omega_(omega) {}
  int num_states() const override { return 2; }
  bool CalcDerivatives(double, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -omega_ * omega_ * x[0];
    return true;
  }
  void Exact(double t, double* x) const {
    x[0] = std::cos(omega_ * t);
    x[1] = -omega_ * std::sin(omega_ * t);
  }

 private:
  double omega_;
};

/// Robertson's chemical kinetics (Robertson 1966; Hairer & Wanner, Solving ODEs II, sec. IV.1), stiff.
class Robertson : public OdeSystem {
 public:
  int num_states() const override { return 3; }
  bool CalcDerivatives(double, const double* y, double* ydot) override {
    ydot[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    ydot[2] = 3e7 * y[1] * y[1];
    ydot[1] = -ydot[0] - ydot[2];
    return true;
  }
};

/// A ball in free fall: h' = v, v' = -g, one witness on the height.
class FallingBall : public OdeSystem {
 public:
  static constexpr double kG = 9.81;
  int num_states() const override { return 2; }
  bool CalcDerivatives(double, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -kG;
    return true;
  }
  int num_witnesses() const override { return 1; }
  bool CalcWitnesses(double, const double* x, double* g) override {
    g[0] = x[0];
    return true;
  }
};

/// A damped oscillator driven by a held input u (the zero-order hold of a discrete controller).
class DrivenOscillator : public OdeSystem {
 public:
  double u = 0.0;
  int num_states() const override { return 2; }
  bool CalcDerivatives(double, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -400.0 * x[0] - 4.0 * x[1] + u;
    return true;
  }
};

/// x' = -x until t_bad, then a NaN derivative (or a reported failure when report_failure).
class TurnsBad : public OdeSystem {
 public:
  TurnsBad(double t_bad, bool report_failure) : t_bad_(t_bad), report_failure_(report_failure) {}
  int num_states() const override { return 1; }
  bool CalcDerivatives(double t, const double* x, double* xdot) override {
    if (t <= t_bad_) {
      xdot[0] = -x[0];
      return true;
    }
    if (report_failure_) return false;
    xdot[0] = std::numeric_limits<double>::quiet_NaN();
    return true;
  }

 private:
  double t_bad_;
  bool report_failure_;
};

/// Integrates x' = -x from x = 1 over `windows` windows of 10 ms, each ended exactly (tstop = its end), with or
/// without a Restart() at every window's end (what a 100 Hz discrete update does); returns the stats and, in *x1,
/// x at the end.
inline IntegratorStats RunDecayWindows(const std::string& name, int windows, bool restart, double* x1,
                                       double rtol = 1e-8) {
  ExponentialDecay ode(1.0);
  std::vector<double> x = {1.0};
  auto integrator = MakeIntegrator(name);
  IntegratorSettings s;
  s.rtol = rtol;
  s.atol = 1e-2 * rtol;
  integrator->Initialize(&ode, 0.0, x.data(), s, {});
  for (int w = 1; w <= windows; ++w) {
    const double t = 0.01 * w;
    if (integrator->Advance(t, t).status != AdvanceStatus::kReachedTime) return {};
    if (restart) integrator->Restart(t);
  }
  *x1 = x[0];
  return integrator->stats();
}

inline const std::vector<std::string>& VariableStepNames() {
  static const std::vector<std::string> names = {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"};
  return names;
}

}  // namespace palpate::test
