#include "systems/controllers/exploration_supervisor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/sensors/biotac_frame.h"

namespace palpate {
namespace {

// The larger imbalance of the facet's electrode pairs E8/E9 and E7/E10: |r_a - r_b| / max(mean(r_a, r_b), min_drop),
// r = (rest - E) / rest the drop as a fraction of the electrode's resting count (rest: E7..E10).
double PairImbalance(const BioTacFrame& frame, const Eigen::Ref<const Eigen::Vector4d>& rest, double min_drop) {
  const auto r = [&](int e) { return std::max(0.0, (rest[e - 7] - frame.E(e)) / rest[e - 7]); };
  const auto pair = [&](int a, int b) { return std::abs(r(a) - r(b)) / std::max(0.5 * (r(a) + r(b)), min_drop); };
  return std::max(pair(8, 9), pair(7, 10));
}

}  // namespace
namespace {

using Phase = ExplorationPhase;

// Minimum jerk: s(tau) and ds/dt for duration T.
void MinimumJerk(double tau, double T, double* s, double* sdot) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  *s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  *sdot = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / T;
}

// The latched orientation: normalized, in the canonical hemisphere (w >= 0).
Eigen::Quaterniond Latched(const Eigen::Quaterniond& q) { return CanonicalQuaternion(q.normalized()); }

Eigen::Vector4d Wxyz(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond c = Latched(q);
  return Eigen::Vector4d(c.w(), c.x(), c.y(), c.z());
}

}  // namespace

const char* PhaseName(ExplorationPhase phase) {
  switch (phase) {
    case Phase::kReach:
      return "reach";
    case Phase::kApproach:
      return "approach";
    case Phase::kPress:
      return "press";
    case Phase::kHold:
      return "hold";
    case Phase::kRetract:
      return "retract";
    case Phase::kDone:
      return "done";
    case Phase::kStopped:
      return "stopped";
  }
  return "unknown";
}

std::optional<ExplorationPhase> PhaseOf(double phase_signal) {
  if (!std::isfinite(phase_signal)) return std::nullopt;
  const long p = std::lround(phase_signal);
  if (p < static_cast<long>(Phase::kReach) || p > static_cast<long>(Phase::kStopped)) return std::nullopt;
  return static_cast<ExplorationPhase>(p);
}

const char* PhaseName(double phase_signal) {
  const std::optional<ExplorationPhase> p = PhaseOf(phase_signal);
  return p ? PhaseName(*p) : "unknown";
}

const char* StopReasonName(SupervisorStopReason reason) {
  switch (reason) {
    case SupervisorStopReason::kNone:
      return "none";
    case SupervisorStopReason::kForceOverLimit:
      return "force_over_limit";
    case SupervisorStopReason::kLostContact:
      return "lost_contact";
    case SupervisorStopReason::kEstimatorSaturated:
      return "estimator_saturated";
    case SupervisorStopReason::kNoContact:
      return "no_contact";
  }
  return "unknown";
}

const char* StopReasonName(double reason_signal) {
  if (!std::isfinite(reason_signal)) return "unknown";
  const long r = std::lround(reason_signal);
  if (r < 0 || r > static_cast<long>(SupervisorStopReason::kNoContact)) return "unknown";
  return StopReasonName(static_cast<SupervisorStopReason>(r));
}

ExplorationSupervisor::ExplorationSupervisor(const ExplorationSupervisorConfig& config,
                                             std::shared_ptr<const RobotModel> model)
    : config_(config), model_(std::move(model), config.frame_name, "ExplorationSupervisor") {
  const auto& k = config_;
  if (!(k.rate_hz > 0) || !(k.reach_duration_s > 0) || !(k.approach_speed > 0) || !(k.approach_max_distance > 0) ||
      !(k.target_force_N > 0) || !(k.force_rate_N_per_s > 0) || k.hold_duration_s < 0 || k.retract_distance < 0 ||
      !(k.retract_duration_s > 0) || !(k.max_force_N > k.target_force_N) || k.lost_contact_time_s < 0)
    throw std::invalid_argument(
        "ExplorationSupervisorConfig: rate_hz, reach_duration_s, approach_speed, approach_max_distance, "
        "target_force_N, force_rate_N_per_s, retract_duration_s must be > 0, hold_duration_s, retract_distance, "
        "lost_contact_time_s >= 0, and max_force_N > target_force_N");
  if (!(k.contact_force_N > k.lost_contact_force_N))
    throw std::invalid_argument(fmt::format(
        "ExplorationSupervisorConfig: contact_force_N ({}) must exceed lost_contact_force_N ({}), else a contact "
        "could be lost on the tick it is found",
        k.contact_force_N, k.lost_contact_force_N));
  if (!(k.align_imbalance >= 0) || !(k.align_min_force_N >= 0) || !(k.align_min_drop > 0) ||
      !(k.align_max_wait_s >= 0) || !(k.tangential_admittance >= 0) || !(k.tangential_max_speed >= 0))
    throw std::invalid_argument(
        fmt::format("ExplorationSupervisorConfig: align_imbalance ({}), align_min_force_N ({}), align_max_wait_s ({}), "
                    "tangential_admittance ({}), tangential_max_speed ({}) must be >= 0 and align_min_drop ({}) > 0",
                    k.align_imbalance, k.align_min_force_N, k.align_max_wait_s, k.tangential_admittance,
                    k.tangential_max_speed, k.align_min_drop));
  dt_ = 1.0 / k.rate_hz;
  in_enc_ = DeclareVectorInputPort("encoders", 2 * kArmJoints);
  in_f_ = DeclareVectorInputPort("force", 3);
  in_frame_ = DeclareAbstractInputPort<BioTacFrame>("frame");
  state_ = DeclareAbstractState(SupervisorState{});
  DeclarePeriodicDiscreteUpdate(dt_, 0.0, [this](const LeafContext& c, State& next) { Update(c, next); });
  // Each output copies its part of the state.
  using Calc = void (*)(const SupervisorState&, VectorRef);
  auto out = [this](const char* name, int size, Calc calc) {
    return DeclareVectorOutputPort(
        name, size, [this, calc](const LeafContext& c, VectorRef y) { calc(c.abstract_state(state_), y); },
        Dependencies::StateOnly());
  };
  out_.position_d = out("position_d", 3, [](const SupervisorState& s, VectorRef y) { y = s.position_d; });
  out_.velocity_d = out("velocity_d", 3, [](const SupervisorState& s, VectorRef y) { y = s.velocity_d; });
  out_.orientation_d = out("orientation_d", 4, [](const SupervisorState& s, VectorRef y) { y = s.orientation_d; });
  out_.omega_d = out("omega_d", 3, [](const SupervisorState& s, VectorRef y) { y = s.omega_d; });
  out_.force_d = out("force_d", 3, [](const SupervisorState& s, VectorRef y) { y = s.force_d; });
  out_.force_enable = out("force_enable", 1, [](const SupervisorState& s, VectorRef y) { y[0] = s.force_enable; });
  out_.servo_enable = out("servo_enable", 1, [](const SupervisorState& s, VectorRef y) { y[0] = s.servo_enable; });
  out_.compliant_axis = out("compliant_axis", 3, [](const SupervisorState& s, VectorRef y) { y = s.compliant_axis; });
  out_.phase = out("phase", 1, [](const SupervisorState& s, VectorRef y) { y[0] = static_cast<double>(s.phase); });
  out_.stop_reason =
      out("stop_reason", 1, [](const SupervisorState& s, VectorRef y) { y[0] = static_cast<double>(s.stop_reason); });
}

const ExplorationSupervisor::SupervisorState& ExplorationSupervisor::state(const Context& root) const {
  return root.leaf_context(*this).abstract_state(state_);
}

void ExplorationSupervisor::Update(const LeafContext& c, State& next) const {
  const auto& k = config_;
  const double t = c.time();
  const auto enc = EvalVectorInput(c, in_enc_);
  const Eigen::Vector3d F = EvalVectorInput(c, in_f_);
  const BioTacFrame& frame = EvalInput(c, in_frame_);
  SupervisorState& x = next.abstract(state_);  // starts as a copy of the current state

  Eigen::Isometry3d X_WP;
  model_.Update(enc.head<kArmJoints>(), enc.tail<kArmJoints>(), &X_WP, nullptr);
  const Eigen::Vector3d p = X_WP.translation();
  const Eigen::Quaterniond q_WP(X_WP.rotation());
  const Eigen::Vector3d n = X_WP.rotation().col(2);  // facet normal z_P in W

  auto enter = [&](Phase phase) {
    x.phase = phase;
    x.phase_start_s = t;
  };
  auto latch_measured = [&]() {
    x.p0 = p;
    x.q0 = Latched(q_WP);
  };
  auto latch_electrode_rest = [&]() {
    for (int e = 7; e <= 10; ++e) x.electrode_rest[e - 7] = frame.E(e);
    x.align_waited_s = 0.0;
  };
  auto stop = [&](SupervisorStopReason reason) {
    enter(Phase::kStopped);
    x.stop_reason = reason;
    latch_measured();
  };

  if (!x.initialized) {
    x.initialized = true;
    enter(Phase::kReach);
    latch_measured();
  }

  bool frame_valid = false, railed = false;  // an all-zero frame: the sensor's first frame has not arrived
  for (std::uint16_t e : frame.electrodes) {
    frame_valid = frame_valid || e != 0;
    railed = railed || e <= k.electrode_min_count || e >= k.electrode_max_count;
  }
  Phase phase = x.phase;
  if (phase != Phase::kStopped && phase != Phase::kDone) {
    if ((frame_valid && railed) || !F.allFinite()) {
      stop(SupervisorStopReason::kEstimatorSaturated);
    } else if (F.norm() > k.max_force_N) {
      stop(SupervisorStopReason::kForceOverLimit);
    } else if (phase == Phase::kPress || phase == Phase::kHold) {
      // Lost only if the fluid pressure agrees: a contact found by PDC (soft objects) starts with an electrode
      // estimate still below lost_contact_force_N, which must not end the press before it has loaded the skin.
      const bool pdc_contact = frame_valid && x.pdc_rest >= 0 && frame.pdc - x.pdc_rest >= k.contact_pdc_counts;
      x.lost_contact_s = F.z() < k.lost_contact_force_N && !pdc_contact ? x.lost_contact_s + dt_ : 0.0;
      if (x.lost_contact_s >= k.lost_contact_time_s) stop(SupervisorStopReason::kLostContact);
    }
    phase = x.phase;
  }

  const double elapsed = t - x.phase_start_s;  // durations are compared half a tick early: t is a sum of ticks
  const Eigen::Vector3d p_app = k.approach_pose.translation();
  const Eigen::Quaterniond q_app(k.approach_pose.rotation());
  const Eigen::Vector3d n_app = k.approach_pose.rotation().col(2);
  Eigen::Vector3d pos_d = x.p0, vel_d = Eigen::Vector3d::Zero(), omega_d = Eigen::Vector3d::Zero();
  Eigen::Quaterniond ori_d = x.q0;
  bool force_on = false, servo_on = false;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();

  // The pressing outputs (press, hold, unloading): see the class comment for why p_d follows p along n.
  auto pressing = [&]() {
    if (k.tangential_admittance > 0 && F.allFinite()) {
      // F is the fingertip's force on the object: move the contact point the other way, in the facet's plane.
      Eigen::Vector3d v_t = -k.tangential_admittance * (X_WP.rotation() * Eigen::Vector3d(F.x(), F.y(), 0.0));
      const double speed = v_t.norm();
      if (speed > k.tangential_max_speed) v_t *= k.tangential_max_speed / speed;
      x.p0 += v_t * dt_;
    }
    const Eigen::Vector3d p_c = x.p0;
    pos_d = p_c + n * n.dot(p - p_c);
    force_on = servo_on = true;
    axis = n;
  };

  switch (phase) {
    case Phase::kReach: {
      double s, sdot;
      MinimumJerk(elapsed / k.reach_duration_s, k.reach_duration_s, &s, &sdot);
      const Eigen::Vector3d p0 = x.p0;
      const Eigen::Quaterniond q0 = x.q0;
      pos_d = p0 + s * (p_app - p0);
      vel_d = sdot * (p_app - p0);
      ori_d = q0.slerp(s, q_app);
      const Eigen::AngleAxisd rel(CanonicalQuaternion(q_app * q0.conjugate()));
      omega_d = sdot * rel.angle() * rel.axis();
      if (elapsed >= k.reach_duration_s - 0.5 * dt_) {
        enter(Phase::kApproach);
        x.p0 = p_app;
        x.q0 = Latched(q_app);
        x.pdc_rest = frame_valid ? frame.pdc : -1.0;  // -1: latch from the first real frame
        if (frame_valid) latch_electrode_rest();
      }
      break;
    }
    case Phase::kApproach: {
      const double d = k.approach_speed * elapsed;
      pos_d = p_app + n_app * d;
      vel_d = n_app * k.approach_speed;
      ori_d = q_app;
      if (x.pdc_rest < 0 && frame_valid) {
        x.pdc_rest = frame.pdc;
        latch_electrode_rest();
      }
      const bool pdc_contact = frame_valid && x.pdc_rest >= 0 && frame.pdc - x.pdc_rest >= k.contact_pdc_counts;
      const bool contact = F.z() >= k.contact_force_N || pdc_contact;
      if (contact) {
        enter(Phase::kPress);
        latch_measured();
        x.force_des_N = std::clamp(F.z(), 0.0, k.target_force_N);
        x.lost_contact_s = 0.0;
        pressing();
      } else if (d > k.approach_max_distance) {
        stop(SupervisorStopReason::kNoContact);
      }
      break;
    }
    case Phase::kPress: {
      // Wait for the facet to come normal to the surface before pressing harder (align_imbalance).
      const bool wait = k.align_imbalance > 0 && x.force_des_N >= k.align_min_force_N &&
                        x.align_waited_s < k.align_max_wait_s && frame_valid && x.electrode_rest[0] > 0 &&
                        PairImbalance(frame, x.electrode_rest, k.align_min_drop) > k.align_imbalance;
      if (wait) {
        x.align_waited_s += dt_;
      } else {
        x.force_des_N = std::min(k.target_force_N, x.force_des_N + k.force_rate_N_per_s * dt_);
      }
      pressing();
      if (x.force_des_N >= k.target_force_N) enter(Phase::kHold);
      break;
    }
    case Phase::kHold:
      x.force_des_N = k.target_force_N;
      pressing();
      if (elapsed >= k.hold_duration_s - 0.5 * dt_) {
        enter(Phase::kRetract);
        x.unloaded = false;
      }
      break;
    case Phase::kRetract:
      if (!x.unloaded) {
        x.force_des_N = std::max(0.0, x.force_des_N - k.force_rate_N_per_s * dt_);
        pressing();
        if (x.force_des_N <= 0.0) {  // unloaded: retreat from the measured pose
          x.unloaded = true;
          x.phase_start_s = t;
          latch_measured();
        }
      } else {
        double s, sdot;
        MinimumJerk(elapsed / k.retract_duration_s, k.retract_duration_s, &s, &sdot);
        const Eigen::Quaterniond q0 = x.q0;
        const Eigen::Vector3d back = -k.retract_distance * q0.toRotationMatrix().col(2);
        pos_d = x.p0 + s * back;
        vel_d = sdot * back;
        ori_d = q0;
        if (elapsed >= k.retract_duration_s - 0.5 * dt_) {
          enter(Phase::kDone);
          x.p0 += back;
        }
      }
      break;
    case Phase::kDone:
    case Phase::kStopped:
      x.force_des_N = 0.0;
      break;
  }
  if (phase == Phase::kStopped || x.phase == Phase::kStopped) {
    // Safe stop: hold the pose latched at the fault, no force, no servo.
    pos_d = x.p0;
    ori_d = x.q0;
    vel_d.setZero();
    omega_d.setZero();
    force_on = servo_on = false;
    axis.setZero();
    x.force_des_N = 0.0;
  }

  x.position_d = pos_d;
  x.velocity_d = vel_d;
  x.orientation_d = Wxyz(ori_d);
  x.omega_d = omega_d;
  x.force_d = Eigen::Vector3d(0.0, 0.0, force_on ? x.force_des_N : 0.0);
  x.force_enable = force_on;
  x.servo_enable = servo_on;
  x.compliant_axis = axis;
}

}  // namespace palpate
