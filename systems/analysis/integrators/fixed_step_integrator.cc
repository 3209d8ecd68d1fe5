#include "systems/analysis/integrators/fixed_step_integrator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>

namespace palpate {

FixedStepIntegrator::FixedStepIntegrator(Method method)
    : name_(method == Method::kEuler ? "euler" : "rk4"), method_(method) {}

void FixedStepIntegrator::Initialize(OdeSystem* ode, double t0, double* x, const IntegratorSettings& settings,
                                     const std::vector<CrossingDirection>& witness_directions) {
  if (ode == nullptr) throw std::invalid_argument(name_ + ": Initialize got a null OdeSystem");
  const int n = ode->num_states();
  const int nw = ode->num_witnesses();
  if (n < 0 || nw < 0) throw std::invalid_argument(name_ + ": OdeSystem reports a negative size");
  if (n > 0 && x == nullptr) throw std::invalid_argument(name_ + ": Initialize got a null state pointer");
  if (static_cast<int>(witness_directions.size()) != nw) {
    throw std::invalid_argument(
        fmt::format("{}: Initialize got {} witness directions for {} witnesses; pass one "
                    "CrossingDirection per witness",
                    name_, witness_directions.size(), nw));
  }
  if (!(settings.fixed_step > 0.0) || !std::isfinite(settings.fixed_step)) {
    throw std::invalid_argument(fmt::format("{}: IntegratorSettings::fixed_step = {} must be a positive step in s",
                                            name_, settings.fixed_step));
  }
  ode_ = ode;
  x_ = x;
  n_ = n;
  nw_ = nw;
  h_ = settings.fixed_step;
  max_steps_ = settings.max_steps_per_advance > 0 ? settings.max_steps_per_advance : 100000;
  directions_ = witness_directions;
  for (std::vector<double>* v : {&xa_, &fa_, &xb_, &fb_, &k2_, &k3_, &k4_, &stage_, &x_mid_}) v->assign(n, 0.0);
  for (std::vector<double>* v : {&g_search_, &g_end_, &g_lo_, &g_hi_, &g_mid_}) v->assign(nw, 0.0);
  roots_found_.assign(nw, 0);
  stats_ = IntegratorStats{};
  error_message_.clear();
  initialized_ = true;
  Restart(t0);
  stats_.restarts = 0;  // the initialization is no restart
  if (failed_) {
    throw std::runtime_error(fmt::format("{}: the initial derivatives or witnesses failed: {}", name_, error_message_));
  }
}

void FixedStepIntegrator::Restart(double t) {
  if (!initialized_) return;
  failed_ = false;
  ta_ = tb_ = t_search_ = t_out_ = t;
  std::copy(x_, x_ + n_, xb_.begin());
  ++stats_.restarts;
  if (!Derivatives(t, xb_.data(), fb_.data())) {
    failed_ = true;
    return;
  }
  if (nw_ > 0 && !Witnesses(t, xb_.data(), g_search_.data())) failed_ = true;
}

bool FixedStepIntegrator::Derivatives(double t, const double* x, double* xdot) {
  ++stats_.rhs_evals;
  if (!ode_->CalcDerivatives(t, x, xdot)) {
    error_message_ = fmt::format("{}: OdeSystem::CalcDerivatives failed at t = {:.17g}", name_, t);
    return false;
  }
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(xdot[i])) {
      error_message_ = fmt::format("{}: the derivative of state {} is {} at t = {:.17g} (state {} = {})", name_, i,
                                   xdot[i], t, i, x[i]);
      return false;
    }
  }
  return true;
}

bool FixedStepIntegrator::Witnesses(double t, const double* x, double* g) {
  ++stats_.root_evals;
  if (!ode_->CalcWitnesses(t, x, g)) {
    error_message_ = fmt::format("{}: OdeSystem::CalcWitnesses failed at t = {:.17g}", name_, t);
    return false;
  }
  return true;
}

bool FixedStepIntegrator::Step(double h, double t_end) {
  const double* xa = xa_.data();
  const double* k1 = fa_.data();
  double* xb = xb_.data();
  if (method_ == Method::kEuler) {
    for (int i = 0; i < n_; ++i) xb[i] = xa[i] + h * k1[i];
  } else {
    double* s = stage_.data();
    for (int i = 0; i < n_; ++i) s[i] = xa[i] + 0.5 * h * k1[i];
    if (!Derivatives(ta_ + 0.5 * h, s, k2_.data())) return false;
    for (int i = 0; i < n_; ++i) s[i] = xa[i] + 0.5 * h * k2_[i];
    if (!Derivatives(ta_ + 0.5 * h, s, k3_.data())) return false;
    for (int i = 0; i < n_; ++i) s[i] = xa[i] + h * k3_[i];
    if (!Derivatives(t_end, s, k4_.data())) return false;
    for (int i = 0; i < n_; ++i) xb[i] = xa[i] + (h / 6.0) * (k1[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
  }
  tb_ = t_end;
  ++stats_.steps;
  // The end derivative: the Hermite interpolant's second slope and the next step's first stage.
  return Derivatives(tb_, xb, fb_.data());
}

void FixedStepIntegrator::Interpolate(double t, double* out) const {
  const double h = tb_ - ta_;
  if (h <= 0.0) {
    std::copy(xb_.begin(), xb_.end(), out);
    return;
  }
  const double s = (t - ta_) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
  for (int i = 0; i < n_; ++i) { out[i] = h00 * xa_[i] + h10 * h * fa_[i] + h01 * xb_[i] + h11 * h * fb_[i]; }
}

bool FixedStepIntegrator::Counts(int i, double g_before, double g_after) const {
  const bool falling = g_before > 0.0 && g_after <= 0.0;
  const bool rising = g_before < 0.0 && g_after >= 0.0;
  switch (directions_[i]) {
    case CrossingDirection::kFalling:
      return falling;
    case CrossingDirection::kRising:
      return rising;
    case CrossingDirection::kEither:
      return falling || rising;
  }
  return false;
}

bool FixedStepIntegrator::FindRoot(double t_end, const double* g_end, bool* found) {
  *found = false;
  double t_root = t_end;
  for (int i = 0; i < nw_; ++i) {
    if (!Counts(i, g_search_[i], g_end[i])) continue;
    *found = true;
    // Illinois method on g_i(t, x(t)): a secant step that halves the stale end's value when the same end is kept
    // twice, with a bisection every fourth iteration as a guarantee. b stays on the crossed side.
    const double g0 = g_search_[i];
    double a = t_search_, b = t_end, fa = g0, fb = g_end[i];
    int side = 0;
    const double tol = std::max(1e-12, 8.0 * DBL_EPSILON * std::max(std::abs(a), std::abs(b)));
    for (int it = 0; it < 200 && b - a > tol; ++it) {
      double c = (it % 4 == 3 || fb == fa) ? 0.5 * (a + b) : (a * fb - b * fa) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      Interpolate(c, x_mid_.data());
      if (!Witnesses(c, x_mid_.data(), g_mid_.data())) return false;
      if (Counts(i, g0, g_mid_[i])) {
        b = c;
        fb = g_mid_[i];
        if (side == 1) fa *= 0.5;
        side = 1;
      } else {
        a = c;
        fa = g_mid_[i];
        if (side == -1) fb *= 0.5;
        side = -1;
      }
    }
    t_root = std::min(t_root, b);
  }
  if (!*found) return true;
  if (t_root == tb_) {
    std::copy(xb_.begin(), xb_.end(), x_mid_.begin());
  } else {
    Interpolate(t_root, x_mid_.data());
  }
  if (!Witnesses(t_root, x_mid_.data(), g_hi_.data())) return false;
  for (int i = 0; i < nw_; ++i) {
    roots_found_[i] = Counts(i, g_search_[i], g_hi_[i]) ? (g_hi_[i] > g_search_[i] ? 1 : -1) : 0;
  }
  // Continue the search after the root from its crossed side, so the same crossing is not found again.
  std::swap(g_search_, g_hi_);
  t_search_ = t_root;
  t_out_ = t_root;
  return true;
}

AdvanceResult FixedStepIntegrator::Fail(double t, const std::string& what) {
  failed_ = true;
  if (!what.empty()) error_message_ = name_ + ": " + what;
  AdvanceResult r;
  r.status = AdvanceStatus::kFailure;
  r.t = t;
  return r;
}

AdvanceResult FixedStepIntegrator::Done(double t, AdvanceStatus status) {
  t_out_ = t;
  AdvanceResult r;
  r.status = status;
  r.t = t;
  return r;
}

AdvanceResult FixedStepIntegrator::Advance(double tout, double tstop) {
  if (!initialized_) return Fail(0.0, "Advance called before Initialize");
  if (failed_) return Fail(tb_, "");
  if (!(tout >= t_out_)) {
    return Fail(t_out_, fmt::format("Advance to tout = {:.17g} is behind the current time t = {:.17g}", tout, t_out_));
  }
  tstop = std::max(tstop, tout);
  std::fill(roots_found_.begin(), roots_found_.end(), 0);
  for (long steps = 0;; ++steps) {
    const double t_end = std::min(tb_, tout);
    if (nw_ > 0 && t_end > t_search_) {
      const double* x_end = xb_.data();
      if (t_end < tb_) {
        Interpolate(t_end, x_mid_.data());
        x_end = x_mid_.data();
      }
      if (!Witnesses(t_end, x_end, g_end_.data())) return Fail(t_end, "");
      bool found = false;
      if (!FindRoot(t_end, g_end_.data(), &found)) return Fail(t_end, "");
      if (found) {
        std::copy(x_mid_.begin(), x_mid_.end(), x_);
        return Done(t_out_, AdvanceStatus::kRootFound);
      }
      t_search_ = t_end;
      std::swap(g_search_, g_end_);
    }
    if (tout <= tb_) {
      if (tout == tb_) {
        std::copy(xb_.begin(), xb_.end(), x_);
      } else {
        Interpolate(tout, x_);
      }
      return Done(tout, AdvanceStatus::kReachedTime);
    }
    if (steps >= max_steps_) {
      return Fail(tb_, fmt::format("more than {} steps of {} s before tout = {:.17g}; reached t = {:.17g}", max_steps_,
                                   h_, tout, tb_));
    }
    // Shorten (or stretch by at most 1e-6 of a step, to avoid a sliver step) to land exactly on tstop.
    double t_next = tb_ + h_;
    if (t_next >= tstop - 1e-6 * h_) t_next = tstop;
    std::swap(xa_, xb_);
    std::swap(fa_, fb_);
    ta_ = tb_;
    if (!Step(t_next - ta_, t_next)) return Fail(ta_, "");
  }
}

}  // namespace palpate
