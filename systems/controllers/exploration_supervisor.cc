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
  const auto pair = [&](int a, int b) {
    return std::abs(r(a) - r(b)) / std::max(0.5 * (r(a) + r(b)), min_drop);
  };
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

Eigen::Quaterniond ReadQuat(const Eigen::Ref<const Eigen::VectorXd>& x, int i) {
  return Eigen::Quaterniond(x[i], x[i + 1], x[i + 2], x[i + 3]);
}

void WriteQuat(Eigen::Map<Eigen::VectorXd>& x, int i, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond c = CanonicalQuaternion(q.normalized());
  x.segment<4>(i) << c.w(), c.x(), c.y(), c.z();
}

}  // namespace

const char* PhaseName(double phase) {
  switch (static_cast<int>(std::lround(phase))) {
    case 0: return "reach";
    case 1: return "approach";
    case 2: return "press";
    case 3: return "hold";
    case 4: return "retract";
    case 5: return "done";
    case 6: return "stopped";
    default: return "unknown";
  }
}

const char* StopReasonName(double reason) {
  switch (static_cast<int>(std::lround(reason))) {
    case 0: return "none";
    case 1: return "force_over_limit";
    case 2: return "lost_contact";
    case 3: return "estimator_saturated";
    case 4: return "no_contact";
    default: return "unknown";
  }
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
    throw std::invalid_argument(fmt::format(
        "ExplorationSupervisorConfig: align_imbalance ({}), align_min_force_N ({}), align_max_wait_s ({}), "
        "tangential_admittance ({}), tangential_max_speed ({}) must be >= 0 and align_min_drop ({}) > 0",
        k.align_imbalance, k.align_min_force_N, k.align_max_wait_s, k.tangential_admittance, k.tangential_max_speed,
        k.align_min_drop));
  dt_ = 1.0 / k.rate_hz;
  in_enc_ = DeclareVectorInputPort("encoders", 2 * kArmJoints);
  in_f_ = DeclareVectorInputPort("force", 3);
  in_frame_ = DeclareAbstractInputPort<BioTacFrame>("frame");
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(kSize);
  x0[kQ0] = 1.0;  // kOriD stays a zero quaternion until the first tick: "no pose yet" for the servo and the OSC
  DeclareDiscreteState(x0);
  DeclarePeriodicDiscreteUpdate(dt_, 0.0, [this](const LeafContext& c, State& next) { Update(c, next); });
  auto out = [this](const char* name, int offset, int size) {
    DeclareVectorOutputPort(
        name, size, [offset, size](const LeafContext& c, VectorRef y) { y = c.discrete_state().segment(offset, size); },
        Dependencies::StateOnly());
  };
  out("position_d", kPosD, 3);
  out("velocity_d", kVelD, 3);
  out("orientation_d", kOriD, 4);
  out("omega_d", kOmegaD, 3);
  out("force_d", kForceD, 3);
  out("force_enable", kForceEn, 1);
  out("servo_enable", kServoEn, 1);
  out("compliant_axis", kAxis, 3);
  out("phase", kPhase, 1);
  out("stop_reason", kReason, 1);
}

void ExplorationSupervisor::Update(const LeafContext& c, State& next) const {
  const auto& k = config_;
  const double t = c.time();
  const auto enc = EvalVectorInput(c, in_enc_);
  const Eigen::Vector3d F = EvalVectorInput(c, in_f_);
  const BioTacFrame& frame = EvalAbstractInput<BioTacFrame>(c, in_frame_);
  auto x = next.discrete();  // starts as a copy of the current state

  Eigen::Isometry3d X_WP;
  model_.Update(enc.head<kArmJoints>(), enc.tail<kArmJoints>(), &X_WP, nullptr);
  const Eigen::Vector3d p = X_WP.translation();
  const Eigen::Quaterniond q_WP(X_WP.rotation());
  const Eigen::Vector3d n = X_WP.rotation().col(2);  // facet normal z_P in W

  auto enter = [&](Phase phase) {
    x[kPhase] = static_cast<double>(phase);
    x[kT0] = t;
  };
  auto latch_measured = [&]() {
    x.segment<3>(kP0) = p;
    WriteQuat(x, kQ0, q_WP);
  };
  auto latch_electrode_rest = [&]() {
    for (int e = 7; e <= 10; ++e) x[kERest + (e - 7)] = frame.E(e);
    x[kWaited] = 0.0;
  };
  auto stop = [&](SupervisorStopReason reason) {
    enter(Phase::kStopped);
    x[kReason] = static_cast<double>(reason);
    latch_measured();
  };

  if (x[kInit] < 0.5) {
    x[kInit] = 1.0;
    enter(Phase::kReach);
    latch_measured();
  }

  bool frame_valid = false, railed = false;  // an all-zero frame: the sensor's first frame has not arrived
  for (std::uint16_t e : frame.electrodes) {
    frame_valid = frame_valid || e != 0;
    railed = railed || e <= k.electrode_min_count || e >= k.electrode_max_count;
  }
  Phase phase = static_cast<Phase>(static_cast<int>(x[kPhase]));
  if (phase != Phase::kStopped && phase != Phase::kDone) {
    if ((frame_valid && railed) || !F.allFinite()) {
      stop(SupervisorStopReason::kEstimatorSaturated);
    } else if (F.norm() > k.max_force_N) {
      stop(SupervisorStopReason::kForceOverLimit);
    } else if (phase == Phase::kPress || phase == Phase::kHold) {
      // Lost only if the fluid pressure agrees: a contact found by PDC (soft objects) starts with an electrode
      // estimate still below lost_contact_force_N, which must not end the press before it has loaded the skin.
      const bool pdc_contact = frame_valid && x[kPdcRest] >= 0 && frame.pdc - x[kPdcRest] >= k.contact_pdc_counts;
      x[kLostTimer] = F.z() < k.lost_contact_force_N && !pdc_contact ? x[kLostTimer] + dt_ : 0.0;
      if (x[kLostTimer] >= k.lost_contact_time_s) stop(SupervisorStopReason::kLostContact);
    }
    phase = static_cast<Phase>(static_cast<int>(x[kPhase]));
  }

  const double elapsed = t - x[kT0];  // durations are compared half a tick early: t is a sum of ticks
  const Eigen::Vector3d p_app = k.approach_pose.translation();
  const Eigen::Quaterniond q_app(k.approach_pose.rotation());
  const Eigen::Vector3d n_app = k.approach_pose.rotation().col(2);
  Eigen::Vector3d pos_d = x.segment<3>(kP0), vel_d = Eigen::Vector3d::Zero(), omega_d = Eigen::Vector3d::Zero();
  Eigen::Quaterniond ori_d = ReadQuat(x, kQ0);
  bool force_on = false, servo_on = false;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();

  // The pressing outputs (press, hold, unloading): see the class comment for why p_d follows p along n.
  auto pressing = [&]() {
    if (k.tangential_admittance > 0 && F.allFinite()) {
      // F is the fingertip's force on the object: move the contact point the other way, in the facet's plane.
      Eigen::Vector3d v_t = -k.tangential_admittance * (X_WP.rotation() * Eigen::Vector3d(F.x(), F.y(), 0.0));
      const double speed = v_t.norm();
      if (speed > k.tangential_max_speed) v_t *= k.tangential_max_speed / speed;
      x.segment<3>(kP0) += v_t * dt_;
    }
    const Eigen::Vector3d p_c = x.segment<3>(kP0);
    pos_d = p_c + n * n.dot(p - p_c);
    force_on = servo_on = true;
    axis = n;
  };

  switch (phase) {
    case Phase::kReach: {
      double s, sdot;
      MinimumJerk(elapsed / k.reach_duration_s, k.reach_duration_s, &s, &sdot);
      const Eigen::Vector3d p0 = x.segment<3>(kP0);
      const Eigen::Quaterniond q0 = ReadQuat(x, kQ0);
      pos_d = p0 + s * (p_app - p0);
      vel_d = sdot * (p_app - p0);
      ori_d = q0.slerp(s, q_app);
      const Eigen::AngleAxisd rel(CanonicalQuaternion(q_app * q0.conjugate()));
      omega_d = sdot * rel.angle() * rel.axis();
      if (elapsed >= k.reach_duration_s - 0.5 * dt_) {
        enter(Phase::kApproach);
        x.segment<3>(kP0) = p_app;
        WriteQuat(x, kQ0, q_app);
        x[kPdcRest] = frame_valid ? frame.pdc : -1.0;  // -1: latch from the first real frame
        if (frame_valid) latch_electrode_rest();
      }
      break;
    }
    case Phase::kApproach: {
      const double d = k.approach_speed * elapsed;
      pos_d = p_app + n_app * d;
      vel_d = n_app * k.approach_speed;
      ori_d = q_app;
      if (x[kPdcRest] < 0 && frame_valid) {
        x[kPdcRest] = frame.pdc;
        latch_electrode_rest();
      }
      const bool pdc_contact = frame_valid && x[kPdcRest] >= 0 && frame.pdc - x[kPdcRest] >= k.contact_pdc_counts;
      const bool contact = F.z() >= k.contact_force_N || pdc_contact;
      if (contact) {
        enter(Phase::kPress);
        latch_measured();
        x[kFdes] = std::clamp(F.z(), 0.0, k.target_force_N);
        x[kLostTimer] = 0.0;
        pressing();
      } else if (d > k.approach_max_distance) {
        stop(SupervisorStopReason::kNoContact);
      }
      break;
    }
    case Phase::kPress: {
      // Wait for the facet to come normal to the surface before pressing harder (align_imbalance).
      const bool wait = k.align_imbalance > 0 && x[kFdes] >= k.align_min_force_N &&
                        x[kWaited] < k.align_max_wait_s && frame_valid && x[kERest] > 0 &&
                        PairImbalance(frame, x.segment<4>(kERest), k.align_min_drop) > k.align_imbalance;
      if (wait) {
        x[kWaited] += dt_;
      } else {
        x[kFdes] = std::min(k.target_force_N, x[kFdes] + k.force_rate_N_per_s * dt_);
      }
      pressing();
      if (x[kFdes] >= k.target_force_N) enter(Phase::kHold);
      break;
    }
    case Phase::kHold:
      x[kFdes] = k.target_force_N;
      pressing();
      if (elapsed >= k.hold_duration_s - 0.5 * dt_) {
        enter(Phase::kRetract);
        x[kUnloaded] = 0.0;
      }
      break;
    case Phase::kRetract:
      if (x[kUnloaded] < 0.5) {
        x[kFdes] = std::max(0.0, x[kFdes] - k.force_rate_N_per_s * dt_);
        pressing();
        if (x[kFdes] <= 0.0) {  // unloaded: retreat from the measured pose
          x[kUnloaded] = 1.0;
          x[kT0] = t;
          latch_measured();
        }
      } else {
        double s, sdot;
        MinimumJerk(elapsed / k.retract_duration_s, k.retract_duration_s, &s, &sdot);
        const Eigen::Quaterniond q0 = ReadQuat(x, kQ0);
        const Eigen::Vector3d back = -k.retract_distance * q0.toRotationMatrix().col(2);
        pos_d = x.segment<3>(kP0) + s * back;
        vel_d = sdot * back;
        ori_d = q0;
        if (elapsed >= k.retract_duration_s - 0.5 * dt_) {
          enter(Phase::kDone);
          x.segment<3>(kP0) += back;
        }
      }
      break;
    case Phase::kDone:
    case Phase::kStopped:
      x[kFdes] = 0.0;
      break;
  }
  if (phase == Phase::kStopped || static_cast<Phase>(static_cast<int>(x[kPhase])) == Phase::kStopped) {
    // Safe stop: hold the pose latched at the fault, no force, no servo.
    pos_d = x.segment<3>(kP0);
    ori_d = ReadQuat(x, kQ0);
    vel_d.setZero();
    omega_d.setZero();
    force_on = servo_on = false;
    axis.setZero();
    x[kFdes] = 0.0;
  }

  x.segment<3>(kPosD) = pos_d;
  x.segment<3>(kVelD) = vel_d;
  WriteQuat(x, kOriD, ori_d);
  x.segment<3>(kOmegaD) = omega_d;
  x.segment<3>(kForceD) = Eigen::Vector3d(0.0, 0.0, force_on ? x[kFdes] : 0.0);
  x[kForceEn] = force_on ? 1.0 : 0.0;
  x[kServoEn] = servo_on ? 1.0 : 0.0;
  x.segment<3>(kAxis) = axis;
}

}  // namespace palpate
