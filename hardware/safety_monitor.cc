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
  s.q_min.resize(7);
  s.q_max.resize(7);
  for (int i = 0; i < 7; ++i) {
    s.q_min[i] = config.q_min[static_cast<std::size_t>(i)] - kWamReadingMargin;
    s.q_max[i] = config.q_max[static_cast<std::size_t>(i)] + kWamReadingMargin;
  }
  s.qdot_max = kWamMaxRate;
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
    throw std::invalid_argument(
        fmt::format("SafetyMonitor: hold_kp and hold_kd need {} gains (one per joint), got "
                    "{} and {}",
                    n, limits_.hold_kp.size(), limits_.hold_kd.size()));
  if (!(limits_.torque_over_limit_s >= 0.0))
    throw std::invalid_argument("SafetyMonitor: torque_over_limit_s must be >= 0 (s)");
  if (limits_.q_min.size() != limits_.q_max.size() || (limits_.q_min.size() != 0 && limits_.q_min.size() != n))
    throw std::invalid_argument(
        fmt::format("SafetyMonitor: q_min and q_max need {} angles each (one per joint) or "
                    "none, got {} and {}",
                    n, limits_.q_min.size(), limits_.q_max.size()));
  if (limits_.q_min.size() != 0 && !(limits_.q_min.array() < limits_.q_max.array()).all())
    throw std::invalid_argument("SafetyMonitor: every q_min must be below its q_max (rad)");
  if (std::isnan(limits_.qdot_max)) throw std::invalid_argument("SafetyMonitor: qdot_max is NaN");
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
  have_arm_t_ = false;
  last_arm_t_ = 0.0;
  detail_[0] = '\0';
}

StopReason SafetyMonitor::CheckArmReading(const char* device, const ArmReading& reading) noexcept {
  const int n = num_joints();
  const bool bounded = limits_.q_min.size() == n;
  for (int i = 0; i < n && i < reading.q.size(); ++i) {
    const double q = reading.q[i], qdot = reading.qdot[i];
    if (!std::isfinite(q)) {
      std::snprintf(detail_, sizeof(detail_), "arm device '%s' read q%d = %g: not a finite joint angle", device, i + 1,
                    q);
      return StopReason::kDeviceFault;
    }
    if (bounded && !(q >= limits_.q_min[i] && q <= limits_.q_max[i])) {
      std::snprintf(detail_, sizeof(detail_),
                    "arm device '%s' read q%d = %.4g rad: outside the joint's possible range [%.3g, %.3g] rad", device,
                    i + 1, q, limits_.q_min[i], limits_.q_max[i]);
      return StopReason::kDeviceFault;
    }
    if (!std::isfinite(qdot)) {
      std::snprintf(detail_, sizeof(detail_), "arm device '%s' read qdot%d = %g: not a finite joint rate", device,
                    i + 1, qdot);
      return StopReason::kDeviceFault;
    }
    if (limits_.qdot_max > 0.0 && std::abs(qdot) > limits_.qdot_max) {
      std::snprintf(detail_, sizeof(detail_),
                    "arm device '%s' read qdot%d = %.4g rad/s: faster than any joint moves "
                    "(%.3g rad/s)",
                    device, i + 1, qdot, limits_.qdot_max);
      return StopReason::kDeviceFault;
    }
  }
  if (!std::isfinite(reading.t)) {
    std::snprintf(detail_, sizeof(detail_), "arm device '%s' read time stamp t = %g: not finite", device, reading.t);
    return StopReason::kDeviceFault;
  }
  if (have_arm_t_ && reading.t < last_arm_t_) {
    std::snprintf(detail_, sizeof(detail_), "arm device '%s' read time stamp t = %.6f s, behind the previous %.6f s",
                  device, reading.t, last_arm_t_);
    return StopReason::kDeviceFault;
  }
  have_arm_t_ = true;
  last_arm_t_ = reading.t;
  return StopReason::kNone;
}

StopReason SafetyMonitor::CheckTactileReading(const char* device, const TactileReading& reading) noexcept {
  if (!reading.valid) return StopReason::kNone;
  const BioTacFrame& f = reading.frame;
  if (!std::isfinite(f.t)) {
    std::snprintf(detail_, sizeof(detail_), "tactile device '%s' frame %u: time stamp t = %g is not finite", device,
                  static_cast<unsigned>(f.sequence), f.t);
    return StopReason::kDeviceFault;
  }
  auto bad = [&](const char* field, int index, unsigned value) {
    char name[16];
    if (index > 0)
      std::snprintf(name, sizeof(name), "%s%d", field, index);
    else
      std::snprintf(name, sizeof(name), "%s", field);
    std::snprintf(detail_, sizeof(detail_),
                  "tactile device '%s' frame %u: %s = %u counts, outside the 12-bit range 0..4095", device,
                  static_cast<unsigned>(f.sequence), name, value);
    return StopReason::kDeviceFault;
  };
  constexpr unsigned kMax = 4095;
  for (int k = 0; k < BioTacFrame::kNumElectrodes; ++k)
    if (f.electrodes[static_cast<std::size_t>(k)] > kMax)
      return bad("E", k + 1, f.electrodes[static_cast<std::size_t>(k)]);
  if (f.pdc > kMax) return bad("PDC", 0, f.pdc);
  for (int k = 0; k < BioTacFrame::kPacPerFrame; ++k)
    if (f.pac[static_cast<std::size_t>(k)] > kMax) return bad("PAC", k + 1, f.pac[static_cast<std::size_t>(k)]);
  if (f.tdc > kMax) return bad("TDC", 0, f.tdc);
  if (f.tac > kMax) return bad("TAC", 0, f.tac);
  return StopReason::kNone;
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
