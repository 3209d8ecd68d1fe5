#include "hardware/safety_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

SafetyLimits SafetyLimits::ForWam(const WamConfig& config) {
  SafetyLimits s;
  s.torque_limit.resize(7);
  s.hold_kp.resize(7);
  s.hold_kd.resize(7);
  for (int i = 0; i < 7; ++i) {
    s.torque_limit[i] = config.continuous_torque[static_cast<std::size_t>(i)];
    s.hold_kp[i] = config.kp[static_cast<std::size_t>(i)];
    s.hold_kd[i] = config.kd[static_cast<std::size_t>(i)];
  }
  s.force_limit_N = 25.0;
  return s;
}

SafetyLimits SafetyLimits::Uniform(int n, double torque_limit, double kp, double kd) {
  SafetyLimits s;
  s.torque_limit = Eigen::VectorXd::Constant(n, torque_limit);
  s.hold_kp = Eigen::VectorXd::Constant(n, kp);
  s.hold_kd = Eigen::VectorXd::Constant(n, kd);
  return s;
}

SafetyMonitor::SafetyMonitor(SafetyLimits limits, double frame_period)
    : limits_(std::move(limits)), frame_period_(frame_period) {
  const int n = static_cast<int>(limits_.torque_limit.size());
  if (n == 0) throw std::invalid_argument("SafetyMonitor: SafetyLimits.torque_limit is empty (one limit per joint)");
  if ((limits_.torque_limit.array() <= 0.0).any())
    throw std::invalid_argument("SafetyMonitor: every SafetyLimits.torque_limit must be positive (N m)");
  if (limits_.hold_kp.size() != n || limits_.hold_kd.size() != n)
    throw std::invalid_argument(fmt::format("SafetyMonitor: hold_kp and hold_kd need {} gains (one per joint), got "
                                            "{} and {}",
                                            n, limits_.hold_kp.size(), limits_.hold_kd.size()));
  if (!(limits_.torque_over_limit_s >= 0.0))
    throw std::invalid_argument("SafetyMonitor: torque_over_limit_s must be >= 0 (s)");
  if (limits_.require_tactile && !(frame_period > 0.0 && limits_.stale_frame_periods > 0.0))
    throw std::invalid_argument("SafetyMonitor: the frame period and stale_frame_periods must be positive");
  over_since_ = Eigen::VectorXd::Constant(n, std::nan(""));
  over_time_ = Eigen::VectorXd::Zero(n);
  zeros_ = Eigen::VectorXd::Zero(n);
  gravity_ = Eigen::VectorXd::Zero(n);
}

void SafetyMonitor::Reset(double t) noexcept {
  over_since_.setConstant(std::nan(""));
  over_time_.setZero();
  have_frame_ = false;
  last_new_frame_t_ = t;
  detail_[0] = '\0';
}

StopReason SafetyMonitor::CheckAndSaturateTorque(double t, Eigen::Ref<Eigen::VectorXd> tau,
                                                 const double* saturated) noexcept {
  StopReason result = StopReason::kNone;
  for (int i = 0; i < tau.size(); ++i) {
    const double limit = limits_.torque_limit[i];
    if (!std::isfinite(tau[i])) {
      std::snprintf(detail_, sizeof(detail_), "joint %d torque command is not finite", i + 1);
      tau[i] = 0.0;
      result = StopReason::kTorqueLimit;
      continue;
    }
    const bool clipped_upstream = saturated != nullptr && saturated[i] != 0.0;
    if (std::abs(tau[i]) > limit || clipped_upstream) {
      if (std::isnan(over_since_[i])) over_since_[i] = t;
      over_time_[i] = t - over_since_[i];
      // Measured from the first tick over the limit: a limit of 0 s stops at once.
      if (over_time_[i] >= limits_.torque_over_limit_s - 1e-12 && result == StopReason::kNone) {
        if (std::abs(tau[i]) > limit)
          std::snprintf(detail_, sizeof(detail_),
                        "joint %d torque command %.3f N m above its limit %.3f N m for %.1f ms", i + 1, tau[i], limit,
                        over_time_[i] * 1e3);
        else
          std::snprintf(detail_, sizeof(detail_),
                        "joint %d asked for more than its torque limit (clipped by the controller's limiter) for "
                        "%.1f ms",
                        i + 1, over_time_[i] * 1e3);
        result = StopReason::kTorqueLimit;
      }
      if (std::abs(tau[i]) > limit) tau[i] = tau[i] > 0 ? limit : -limit;
    } else {
      over_since_[i] = std::nan("");
      over_time_[i] = 0.0;
    }
  }
  return result;
}

StopReason SafetyMonitor::CheckForce(double force_N) noexcept {
  if (!(limits_.force_limit_N > 0.0)) return StopReason::kNone;
  if (std::isnan(force_N) || force_N > limits_.force_limit_N) {
    std::snprintf(detail_, sizeof(detail_), "contact force estimate %.2f N above the limit %.2f N", force_N,
                  limits_.force_limit_N);
    return StopReason::kForceLimit;
  }
  return StopReason::kNone;
}

StopReason SafetyMonitor::CheckFrame(double t, const TactileReading& reading) noexcept {
  if (!limits_.require_tactile) return StopReason::kNone;
  if (reading.valid && (!have_frame_ || reading.frame.sequence != last_sequence_)) {
    have_frame_ = true;
    last_sequence_ = reading.frame.sequence;
    last_new_frame_t_ = t;
    return StopReason::kNone;
  }
  const double age = t - last_new_frame_t_;
  if (age > stale_limit_s() + 1e-9) {
    if (have_frame_)
      std::snprintf(detail_, sizeof(detail_), "no new BioTac frame for %.1f ms (limit %.1f ms; last sequence %u)",
                    age * 1e3, stale_limit_s() * 1e3, static_cast<unsigned>(last_sequence_));
    else
      std::snprintf(detail_, sizeof(detail_), "no BioTac frame at all within %.1f ms of the start", age * 1e3);
    return StopReason::kStaleSensor;
  }
  return StopReason::kNone;
}

void SafetyMonitor::CalcHoldTorque(const Eigen::Ref<const Eigen::VectorXd>& q_hold,
                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot, RobotModel* model,
                                   Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  tau = limits_.hold_kp.cwiseProduct(q_hold - q) - limits_.hold_kd.cwiseProduct(qdot);
  if (model != nullptr) {
    model->SetState(q, zeros_);
    model->CalcGravityTorques(gravity_);
    tau += gravity_;
  }
  for (int i = 0; i < tau.size(); ++i) {
    const double limit = limits_.torque_limit[i];
    if (!std::isfinite(tau[i])) tau[i] = 0.0;
    tau[i] = std::max(-limit, std::min(limit, tau[i]));
  }
}

}  // namespace palpate
