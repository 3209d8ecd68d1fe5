#include "plant/cable_drive_fit.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

// Link-side static residual with the drives locked at theta: tau_cable(theta - q) - g(q) + J_P(q)^T [0; F].
Eigen::VectorXd Residual(DhRobotModel& model, int facet, const WamConfig& c, const Eigen::VectorXd& theta,
                         const Eigen::VectorXd& q, const Eigen::Vector3d& F) {
  model.SetState(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd g(7);
  model.CalcGravityTorques(g);
  Eigen::MatrixXd J(6, 7);
  model.CalcFrameJacobian(facet, J);
  Eigen::VectorXd r = -g + J.bottomRows<3>().transpose() * F;
  for (int j = 0; j < 7; ++j) r[j] += CableSpringTorque(CableLawOf(c, j), theta[j] - q[j]);
  return r;
}

// s fitted for a given b so that the deflection at force_high is deflection_high. The law's stretch for given
// torques scales exactly as 1/s (k_hi, k_lo and the slack's travel delta0 do), so the fixed point s <- s d / target converges in
// a few steps; only gravity's and the force's geometric stiffness do not scale.
double FitScale(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q, const CableDriveFitTargets& t,
                double b, double s) {
  for (int it = 0; it < 60; ++it) {
    const double d = CalcLockedDriveFacetDeflection(WithCableRules(config, s, t.soft_ratio, b), q, t.force_high);
    if (!(d > 0.0)) {
      throw std::runtime_error("FitCableDrive: the facet does not yield under the force (deflection " +
                               std::to_string(d) + " m at s = " + std::to_string(s) + "); check the pose");
    }
    if (std::abs(d - t.deflection_high) < 1e-10 * t.deflection_high) return s;
    s *= d / t.deflection_high;
  }
  throw std::runtime_error("FitCableDrive: the scale s did not converge for b = " + std::to_string(b));
}

}  // namespace

WamConfig WithCableRules(const WamConfig& config, double scale, double soft_ratio, double slack_fraction) {
  WamConfig c = config;
  for (int j = 0; j < 7; ++j) {
    c.cable_stiffness[j] = scale * CableStiffnessRule(c.continuous_torque[j]);
    c.cable_soft_stiffness[j] = soft_ratio * c.cable_stiffness[j];
    c.cable_slack_torque[j] = CableSlackRule(slack_fraction, c.continuous_torque[j]);
  }
  return c;
}

double CalcLockedDriveFacetDeflection(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q0,
                                      double force) {
  CheckCableLaws(config, "CalcLockedDriveFacetDeflection (plant/cable_drive_fit.cc)");
  DhRobotModel model(config);
  const int facet = model.FrameIndex("facet");
  if (facet < 0) {
    throw std::invalid_argument(
        "CalcLockedDriveFacetDeflection (plant/cable_drive_fit.cc): the config has no "
        "facet frame (include_hand is false)");
  }
  model.SetState(q0, Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X0 = model.CalcFramePose(facet);
  const Eigen::Vector3d n = X0.linear().col(2);  // outward facet normal z_P
  Eigen::VectorXd g0(7);
  model.CalcGravityTorques(g0);
  Eigen::VectorXd theta(7);  // the drives hold the arm at q0
  for (int j = 0; j < 7; ++j) theta[j] = q0[j] + CableStretchForTorque(CableLawOf(config, j), g0[j]);
  const Eigen::Vector3d F = -force * n;
  Eigen::VectorXd q = q0;
  for (int it = 0; it < 100; ++it) {
    const Eigen::VectorXd r = Residual(model, facet, config, theta, q, F);
    if (r.norm() < 1e-11) break;
    Eigen::MatrixXd D(7, 7);
    const double h = 1e-8;
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      D.col(j) =
          (Residual(model, facet, config, theta, qp, F) - Residual(model, facet, config, theta, qm, F)) / (2 * h);
    }
    Eigen::VectorXd step = D.lu().solve(r);
    // The soft zone makes the residual strongly nonlinear: no Newton step moves a joint more than 0.05 rad.
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > 0.05) step *= 0.05 / largest;
    q -= step;
  }
  model.SetState(q, Eigen::VectorXd::Zero(7));
  return -(model.CalcFramePose(facet).translation() - X0.translation()).dot(n);
}

CableFitResult FitCableStiffness(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q_press,
                                 double force, double target) {
  if (!(target > 0.0) || !(force > 0.0)) {
    throw std::invalid_argument("FitCableStiffness: force and target deflection must be > 0");
  }
  CableFitResult result;
  double s = 1.0;
  for (result.iterations = 1; result.iterations <= 50; ++result.iterations) {
    const double d = CalcLockedDriveFacetDeflection(WithCableRules(config, s, 1.0, 0.0), q_press, force);
    if (!(d > 0.0)) {
      throw std::runtime_error("FitCableStiffness: the facet does not yield under the force (deflection " +
                               std::to_string(d) + " m at s = " + std::to_string(s) + "); check the pose");
    }
    result.scale = s;
    result.deflection = d;
    if (std::abs(d - target) < 1e-9 * target) break;
    s *= d / target;  // deflection ~ 1/s: a fixed point that converges in a few steps
  }
  if (std::abs(result.deflection - target) > 1e-6 * target) {
    throw std::runtime_error("FitCableStiffness: no convergence (deflection " + std::to_string(result.deflection) +
                             " m, target " + std::to_string(target) + " m)");
  }
  for (int j = 0; j < 7; ++j) result.stiffness[j] = result.scale * CableStiffnessRule(config.continuous_torque[j]);
  return result;
}

CableDriveFitResult FitCableDrive(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q_press,
                                  const CableDriveFitTargets& t) {
  if (!(t.force_low > 0.0) || !(t.force_high > t.force_low) || !(t.deflection_low > 0.0) ||
      !(t.deflection_high > t.deflection_low) || !(t.soft_ratio > 0.0 && t.soft_ratio <= 1.0)) {
    throw std::invalid_argument(
        "FitCableDrive: need 0 < force_low < force_high, 0 < deflection_low < deflection_high and soft_ratio in "
        "(0, 1]");
  }
  CableDriveFitResult result;
  WamConfig seated = config;
  {
    DhRobotModel model(config);
    model.SetState(q_press, Eigen::VectorXd::Zero(7));
    Eigen::VectorXd g(7);
    model.CalcGravityTorques(g);
    for (int j = 0; j < 7; ++j) seated.cable_seat_torque[j] = g[j];
  }
  double s = 1.0;
  // deflection_low - target as a function of log b, with s refitted to deflection_high for each b: more slack is
  // more of the high-force deflection taken up at low force.
  auto low_error = [&](double log_b, double* s_out) {
    s = FitScale(seated, q_press, t, std::exp(log_b), s);
    *s_out = s;
    return CalcLockedDriveFacetDeflection(WithCableRules(seated, s, t.soft_ratio, std::exp(log_b)), q_press,
                                          t.force_low) -
           t.deflection_low;
  };
  // Small b: the slack is taken up far below force_low and the drive is linear at k_hi beyond it; large b: the drive
  // is linear at k_lo up to force_high. Between them the deflection at force_low has one peak. The fit takes the
  // branch above the peak, where the drive is still soft at force_low and stiffens between the two forces (the
  // paper's "nearly linear" first millimetres up to about 1 N, then the stiffening).
  constexpr int kGrid = 41;
  double peak_log_b = 0.0, peak = -1e300, s_peak = 0.0;
  for (int i = 0; i < kGrid; ++i) {
    const double log_b = std::log(1e-4) + (std::log(10.0) - std::log(1e-4)) * i / (kGrid - 1);
    double s_i = 0.0;
    const double e = low_error(log_b, &s_i);
    if (e > peak) {
      peak = e;
      peak_log_b = log_b;
      s_peak = s_i;
    }
  }
  double lo = peak_log_b, hi = std::log(10.0), s_lo = s_peak, s_hi = 0.0;
  double f_lo = peak, f_hi = low_error(hi, &s_hi);
  if (!(f_lo > 0.0 && f_hi < 0.0)) {
    throw std::runtime_error(
        "FitCableDrive: no slack fraction b in [1e-4, 10] gives " + std::to_string(1e3 * t.deflection_low) + " mm at " +
        std::to_string(t.force_low) + " N with soft_ratio " + std::to_string(t.soft_ratio) + " (at most " +
        std::to_string(1e3 * (peak + t.deflection_low)) + " mm; a smaller soft_ratio reaches more)");
  }
  // Illinois false position on log b.
  double x = lo, f = f_lo, s_x = s_lo;
  (void)s_hi;
  int side = 0;
  for (result.iterations = 1; result.iterations <= 100; ++result.iterations) {
    x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    f = low_error(x, &s_x);
    if (std::abs(f) < 1e-9 * t.deflection_low) break;
    if (f > 0.0) {
      lo = x;
      f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = x;
      f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  if (std::abs(f) > 1e-6 * t.deflection_low) {
    throw std::runtime_error("FitCableDrive: no convergence (deflection at " + std::to_string(t.force_low) +
                             " N off by " + std::to_string(1e3 * f) + " mm)");
  }
  result.scale = s_x;
  result.slack_fraction = std::exp(x);
  const WamConfig c = WithCableRules(seated, result.scale, t.soft_ratio, result.slack_fraction);
  result.seat_torque = c.cable_seat_torque;
  for (int j = 0; j < 7; ++j) {
    result.stiffness[j] = c.cable_stiffness[j];
    result.soft_stiffness[j] = c.cable_soft_stiffness[j];
    result.slack_torque[j] = c.cable_slack_torque[j];
  }
  result.deflection_low = CalcLockedDriveFacetDeflection(c, q_press, t.force_low);
  result.deflection_high = CalcLockedDriveFacetDeflection(c, q_press, t.force_high);
  return result;
}

}  // namespace palpate
