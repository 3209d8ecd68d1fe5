#include "systems/controllers/force_controller.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

ForceController::ForceController(const ForceControllerConfig& config, std::shared_ptr<const RobotModel> model)
    : config_(config), model_(std::move(model), config.frame_name, "ForceController") {
  if (!(config_.rate_hz > 0.0))
    throw std::invalid_argument(fmt::format("ForceController: rate_hz = {} must be positive", config_.rate_hz));
  if (!(config_.window_s > 0.0) || (config_.integral_limit.array() < 0).any() || (config_.K_I.array() < 0).any())
    throw std::invalid_argument(fmt::format(
        "ForceController: window_s = {} must be positive and K_I, integral_limit non-negative", config_.window_s));
  dt_ = 1.0 / config_.rate_hz;
  window_ = std::max(1, static_cast<int>(std::lround(config_.window_s * config_.rate_hz)));
  in_enc_ = DeclareVectorInputPort("encoders", 2 * kArmJoints);
  in_f_ = DeclareVectorInputPort("force", 3);
  in_fd_ = DeclareVectorInputPort("force_d", 3);
  in_enable_ = DeclareVectorInputPort("enable", 1);
  tau_ = DeclareDiscreteState<7>("tau", Vector7d::Zero());
  integral_ = DeclareDiscreteState<3>("integral", Eigen::Vector3d::Zero());
  index_ = DeclareDiscreteState("ring_index", 0.0);
  window_buffer_ = DeclareDiscreteState<Eigen::Dynamic>("window", Eigen::VectorXd::Zero(3 * window_));
  DeclarePeriodicDiscreteUpdate(dt_, 0.0, [this](const LeafContext& c, State& next) { Update(c, next); });
  tau_out_ = DeclareVectorOutputPort(
      "tau", kArmJoints, [this](const LeafContext& c, VectorRef y) { y = tau_(c.discrete_state()); },
      Dependencies::StateOnly(), {}, "joint_torque");
  integral_out_ = DeclareVectorOutputPort(
      "integral", 3, [this](const LeafContext& c, VectorRef y) { y = integral_(c.discrete_state()); },
      Dependencies::StateOnly());
}

void ForceController::Update(const LeafContext& c, State& next) const {
  auto xn = next.discrete();
  if (EvalVectorInput(c, in_enable_)[0] < 0.5) {
    xn.setZero();
    return;
  }
  const auto enc = EvalVectorInput(c, in_enc_);
  const Eigen::Vector3d F = EvalVectorInput(c, in_f_), F_d = EvalVectorInput(c, in_fd_);
  Eigen::Vector3d e = F_d - F;
  if (!e.allFinite()) e.setZero();  // a NaN estimate must not poison the window (the supervisor stops on it)

  // Windowed integral with anti-windup: drop the oldest sample, add the new one clipped to the limit.
  const int idx = static_cast<int>(index_(xn));
  auto sample = window_buffer_(xn).segment<3>(3 * idx);
  Eigen::Vector3d I = integral_(xn) - sample;
  const Eigen::Vector3d I_new = (I + e * dt_).cwiseMax(-config_.integral_limit).cwiseMin(config_.integral_limit);
  sample = I_new - I;
  integral_(xn) = I_new;
  index_(xn) = (idx + 1) % window_;

  Eigen::Vector3d f_P = config_.K_F.cwiseProduct(e) + config_.K_I.cwiseProduct(I_new);
  if (config_.feedforward) f_P += F_d;
  if (!f_P.allFinite()) f_P.setZero();  // a broken estimate must not become a torque (the supervisor stops)

  Eigen::Isometry3d X_WP;
  Matrix67d J;
  model_.Update(enc.head<kArmJoints>(), enc.tail<kArmJoints>(), &X_WP, &J);
  tau_(xn) = J.bottomRows<3>().transpose() * (X_WP.rotation() * f_P);
}

}  // namespace palpate
