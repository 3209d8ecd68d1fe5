#include "systems/controllers/orientation_servo.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/controllers/controller_math.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

OrientationServo::OrientationServo(const OrientationServoConfig& config, std::shared_ptr<const RobotModel> model)
    : config_(config), model_(std::move(model), config.frame_name, "OrientationServo") {
  if (!(config_.rate_hz > 0.0))
    throw std::invalid_argument(fmt::format("OrientationServo: rate_hz = {} must be positive", config_.rate_hz));
  if (config_.rest_frames < 1 || config_.deadband_counts < 0 || config_.pitch_step < 0 || config_.roll_step < 0 ||
      config_.proportional_gain < 0 || !(config_.max_angle > 0) || (config_.K_o.array() < 0).any() ||
      !(config_.pitch_balance > 0) || !(config_.roll_balance > 0) || !(config_.adapt_grow_s > 0) ||
      !(config_.adapt_min_fraction > 0 && config_.adapt_min_fraction <= 1))
    throw std::invalid_argument(
        "OrientationServo: deadband_counts, pitch_step, roll_step, proportional_gain and K_o must be >= 0, "
        "max_angle, pitch_balance, roll_balance, adapt_grow_s > 0 and adapt_min_fraction in (0, 1]");

  in_encoders_ = DeclareVectorInputPort("encoders", 2 * kArmJoints);
  in_frame_ = DeclareAbstractInputPort<BioTacFrame>("frame");
  in_enable_ = DeclareVectorInputPort("enable", 1);
  in_ref_ = DeclareVectorInputPort("orientation_ref", 4);
  in_omega_d_ = DeclareVectorInputPort("omega_d", 3);

  angles_ = DeclareDiscreteState<2>("angles", Eigen::Vector2d::Zero());
  enabled_ = DeclareDiscreteState("enabled", 0.0);
  ref_ = DeclareDiscreteState<4>("orientation_ref", Eigen::Vector4d(1, 0, 0, 0));
  // q_d stays a zero quaternion until the first tick: "no pose yet" for the OSC.
  q_d_ = DeclareDiscreteState<4>("orientation_d", Eigen::Vector4d::Zero());
  omega_r_ = DeclareDiscreteState<3>("omega_r", Eigen::Vector3d::Zero());
  rest_ = DeclareDiscreteState<4>("rest_counts", Eigen::Vector4d::Zero());
  rest_frames_ = DeclareDiscreteState("rest_frames", 0.0);
  last_sequence_ = DeclareDiscreteState("last_sequence", 0.0);
  step_scale_ = DeclareDiscreteState<2>("step_scale", Eigen::Vector2d::Ones());
  last_sign_ = DeclareDiscreteState<2>("last_step_sign", Eigen::Vector2d::Zero());
  same_ticks_ = DeclareDiscreteState<2>("same_direction_ticks", Eigen::Vector2d::Zero());
  DeclarePeriodicDiscreteUpdate(1.0 / config_.rate_hz, 0.0,
                                [this](const LeafContext& c, State& next) { Update(c, next); });
  orientation_d_out_ = DeclareVectorOutputPort(
      "orientation_d", 4, [this](const LeafContext& c, VectorRef y) { y = q_d_(c.discrete_state()); },
      Dependencies::StateOnly(), {"w", "x", "y", "z"});
  omega_r_out_ = DeclareVectorOutputPort(
      "omega_r", 3, [this](const LeafContext& c, VectorRef y) { y = omega_r_(c.discrete_state()); },
      Dependencies::StateOnly());
  angles_out_ = DeclareVectorOutputPort("angles", 2,
                                        [this](const LeafContext& c, VectorRef y) { y = angles_(c.discrete_state()); },
                                        Dependencies::StateOnly(), {"beta", "gamma"});
}

double OrientationServo::Step(double e_deeper_side, double e_other_side, double step) const {
  // Counts fall under compression: the higher count is the less compressed side, which must go deeper.
  const double diff = e_deeper_side - e_other_side;
  if (std::abs(diff) <= config_.deadband_counts) return 0.0;
  if (config_.mode == OrientationServoConfig::Mode::kStep) return diff > 0 ? step : -step;
  const double beyond = diff - std::copysign(config_.deadband_counts, diff);
  return std::clamp(config_.proportional_gain * beyond, -step, step);
}

double OrientationServo::AdaptStep(double raw, double& scale, double& last_sign, double& same_ticks) const {
  if (!config_.adapt_step) return raw;
  if (raw == 0.0) return 0.0;  // within the deadband: no step, the adaptation keeps its state
  const double sign = raw > 0 ? 1.0 : -1.0;
  if (last_sign != 0.0 && sign != last_sign) {
    // A reversal: the last excursion overshot the null, which lies within it. Halve the step (bisection).
    scale = std::max(config_.adapt_min_fraction, 0.5 * scale);
    same_ticks = 1.0;  // this tick is the first step the new way
  } else if (++same_ticks >= config_.adapt_grow_s * config_.rate_hz - 0.5) {
    // Stepping one way for adapt_grow_s: the null moves away faster than this step follows. Double it.
    scale = std::min(1.0, 2.0 * scale);
    same_ticks = 0.0;
  }
  last_sign = sign;
  return raw * scale;
}

double OrientationServo::PairDifference(double dE_a, double rest_a, double dE_b, double rest_b, double balance) const {
  // Without resting counts (no frame seen while off) the changes are the raw counts: compare them as Table 1 does.
  if (!(rest_a > 1.0) || !(rest_b > 1.0)) return dE_a - dE_b;
  if (!config_.normalize_by_rest) return dE_a - balance * dE_b;
  return (dE_a / rest_a - balance * dE_b / rest_b) * 0.5 * (rest_a + rest_b);
}

void OrientationServo::Update(const LeafContext& c, State& next) const {
  const auto enc = EvalVectorInput(c, in_encoders_);
  const BioTacFrame& frame = EvalInput(c, in_frame_);
  const bool enable = EvalVectorInput(c, in_enable_)[0] > 0.5;
  const auto ref = EvalVectorInput(c, in_ref_);
  const Eigen::Vector3d omega_d = EvalVectorInput(c, in_omega_d_);
  const auto x = c.discrete_state();
  auto xn = next.discrete();

  const Vector7d q = enc.head<kArmJoints>(), v = enc.tail<kArmJoints>();
  Eigen::Isometry3d X_WP;
  model_.Update(q, v, &X_WP, nullptr);
  const Eigen::Quaterniond q_WP(X_WP.rotation());

  Eigen::Quaterniond q_d;
  if (enable) {
    Eigen::Quaterniond q_ref;
    double beta = angles_(x)[0], gamma = angles_(x)[1];
    Eigen::Vector2d scale = step_scale_(x), last = last_sign_(x), same = same_ticks_(x);
    if (enabled_(x) < 0.5) {  // rising edge: latch the FK, start from zero angles and the full step
      q_ref = CanonicalQuaternion(q_WP);
      beta = gamma = 0.0;
      scale.setOnes();
      last.setZero();
      same.setZero();
    } else {
      const Eigen::Vector4d r = ref_(x);
      q_ref = Eigen::Quaterniond(r[0], r[1], r[2], r[3]);
    }
    // Table 1: pitch from E8 vs E9, roll from E7 vs E10, on the changes from rest (see rest_frames).
    const auto rest = [&](int k) { return rest_(x)[k - 7]; };
    const auto dE = [&](int k) { return frame.E(k) - rest(k); };
    const double pitch_diff = PairDifference(dE(8), rest(8), dE(9), rest(9), config_.pitch_balance);
    const double roll_diff = PairDifference(dE(7), rest(7), dE(10), rest(10), config_.roll_balance);
    const double d_beta = AdaptStep(Step(pitch_diff, 0.0, config_.pitch_step), scale[0], last[0], same[0]);
    const double d_gamma = AdaptStep(Step(roll_diff, 0.0, config_.roll_step), scale[1], last[1], same[1]);
    beta = std::clamp(beta + d_beta, -config_.max_angle, config_.max_angle);
    gamma = std::clamp(gamma + d_gamma, -config_.max_angle, config_.max_angle);
    step_scale_(xn) = scale;
    last_sign_(xn) = last;
    same_ticks_(xn) = same;
    q_d = CanonicalQuaternion(Eigen::Quaterniond(q_ref.toRotationMatrix() * LocalPitchRoll(beta, gamma)));
    angles_(xn) << beta, gamma;
    enabled_(xn) = 1.0;
    ref_(xn) << q_ref.w(), q_ref.x(), q_ref.y(), q_ref.z();
  } else {
    // Off: learn the resting counts from each new frame (a running mean over the last rest_frames frames).
    if (frame.sequence > 0 && frame.sequence != static_cast<std::uint32_t>(last_sequence_(x))) {
      const double n = std::min<double>(rest_frames_(x) + 1.0, config_.rest_frames);
      for (int k = 7; k <= 10; ++k) rest_(xn)[k - 7] = rest_(x)[k - 7] + (frame.E(k) - rest_(x)[k - 7]) / n;
      rest_frames_(xn) = n;
      last_sequence_(xn) = frame.sequence;
    }
    q_d = Eigen::Quaterniond(ref[0], ref[1], ref[2], ref[3]);
    const double norm = q_d.norm();
    q_d = norm > 1e-9 ? CanonicalQuaternion(Eigen::Quaterniond(q_d.coeffs() / norm)) : CanonicalQuaternion(q_WP);
    angles_(xn).setZero();
    enabled_(xn) = 0.0;
  }
  q_d_(xn) << q_d.w(), q_d.x(), q_d.y(), q_d.z();
  // Equations 1-2.
  omega_r_(xn) = omega_d - config_.K_o.cwiseProduct(QuaternionError(q_WP, q_d));
}

}  // namespace palpate
