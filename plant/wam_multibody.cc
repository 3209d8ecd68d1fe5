#include "plant/wam_multibody.h"

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "plant/articulated_body_dynamics.h"
#include "plant/wam_simbody_model.h"
#include "systems/common/text_parse.h"

namespace palpate {

WamDynamics ParseWamDynamics(const std::string& text, const std::string& what) {
  return ParseChoice(text, what, {"simbody", "fast"}) == "fast" ? WamDynamics::kFast : WamDynamics::kSimbody;
}

const char* WamDynamicsName(WamDynamics dynamics) { return dynamics == WamDynamics::kFast ? "fast" : "simbody"; }

struct WamMultibody::Impl {
  explicit Impl(const WamConfig& c) : model(c), fast(model) {
    biotac_frame = c.include_hand ? fast.FrameIndex("biotac") : -1;
  }
  WamSimbodyModel model;
  // Compiled from `model` (so it must follow it here); used when options.dynamics is kFast.
  ArticulatedBodyDynamics fast;
  int biotac_frame = -1;
  std::array<double, kNumJoints> link_force{};
  SimTK::Vector_<SimTK::SpatialVec> gravity;
  SimTK::Vector tau;
  // The q and u last written into the Simbody state (valid once set): writing them again, even unchanged, would
  // invalidate every realized stage, and one right-hand side asks for the pose, the velocity and the accelerations
  // of the same state.
  std::array<double, 2 * kNumJoints> qu{};
  bool qu_valid = false;
  // The same for the fast recursion's state.
  std::array<double, 2 * kNumJoints> fast_qu{};
  bool fast_qu_valid = false;
};

WamMultibody::WamMultibody(const WamConfig& config, const WamMultibodyOptions& options)
    : config_(config), options_(options), impl_(std::make_unique<Impl>(config)) {
  CheckCableLaws(config, "WamMultibody (plant/wam_multibody.cc)");
  for (int j = 0; j < kNumJoints; ++j) {
    if (!(config.reflected_inertia[j] > 0.0)) {
      throw std::invalid_argument("WamMultibody (plant/wam_multibody.cc): WamConfig.reflected_inertia[" +
                                  std::to_string(j) + "] must be > 0 (got " +
                                  std::to_string(config.reflected_inertia[j]) + ")");
    }
    laws_[j] = CableLawOf(config, j);
    linear_[j] = laws_[j].k_lo == laws_[j].k_hi || !(laws_[j].slack_torque > 0.0);
    linear_damping_[j] = 2.0 * config.cable_damping_ratio * std::sqrt(laws_[j].k_hi * config.reflected_inertia[j]);
  }
  impl_->tau.resize(kNumJoints);
}

WamMultibody::~WamMultibody() = default;

void WamMultibody::SetSimbodyState(const double* x) {
  if (impl_->qu_valid && std::memcmp(impl_->qu.data(), x, sizeof(double) * 2 * kNumJoints) == 0) return;
  std::memcpy(impl_->qu.data(), x, sizeof(double) * 2 * kNumJoints);
  impl_->qu_valid = true;
  SimTK::State& s = impl_->model.state();
  SimTK::Vector& q = s.updQ();
  for (int j = 0; j < kNumJoints; ++j) q[j] = x[j];
  SimTK::Vector& u = s.updU();
  for (int j = 0; j < kNumJoints; ++j) u[j] = x[kNumJoints + j];
}

void WamMultibody::SetFastState(const double* x) {
  if (impl_->fast_qu_valid && std::memcmp(impl_->fast_qu.data(), x, sizeof(double) * 2 * kNumJoints) == 0) return;
  std::memcpy(impl_->fast_qu.data(), x, sizeof(double) * 2 * kNumJoints);
  impl_->fast_qu_valid = true;
  impl_->fast.SetState(x, x + kNumJoints);
}

double WamMultibody::DriveDamping(int j, double spring_torque) const {
  if (linear_[j]) return linear_damping_[j];
  return 2.0 * config_.cable_damping_ratio *
         std::sqrt(CableTangentStiffnessAtTorque(laws_[j], spring_torque) * config_.reflected_inertia[j]);
}

double WamMultibody::CalcCableTorque(int j, double stretch, double stretch_rate) const {
  double tau = CableSpringTorque(laws_[j], stretch);
  if (options_.damping) tau += DriveDamping(j, tau) * stretch_rate;
  return tau;
}

void WamMultibody::CalcDerivatives(const double* x, const Eigen::Ref<const Eigen::VectorXd>& tau_cmd,
                                   const Vector6d& F_Bo_W, double* xdot) {
  const double* q = x;
  const double* u = x + 7;
  const double* th = x + 14;
  const double* om = x + 21;
  WamAppliedForces& f = impl_->model.applied_forces();
  for (int j = 0; j < kNumJoints; ++j) {
    // The law (CableSpringTorque, wam_parameters.h); the damping follows its tangent stiffness, so every drive mode
    // keeps its damping ratio wherever the drive is along its law.
    double cable = CableSpringTorque(laws_[j], th[j] - q[j]);
    if (options_.damping) cable += DriveDamping(j, cable) * (om[j] - u[j]);
    double link = cable;
    if (options_.friction) {
      link -= config_.viscous_friction[j] * u[j] +
              config_.coulomb_friction[j] * std::tanh(u[j] / config_.coulomb_velocity_scale);
    }
    impl_->link_force[j] = link;
    xdot[14 + j] = om[j];
    xdot[21 + j] = (tau_cmd[j] - cable) / config_.reflected_inertia[j];
  }
  for (int j = 0; j < kNumJoints; ++j) xdot[j] = u[j];  // pin joints: qdot = u
  if (options_.dynamics == WamDynamics::kFast) {
    SetFastState(x);
    impl_->fast.CalcForwardDynamics(impl_->link_force.data(), impl_->biotac_frame, F_Bo_W, xdot + 7);
    return;
  }
  for (int j = 0; j < kNumJoints; ++j) f.mobility[j] = impl_->link_force[j];
  f.biotac =
      SimTK::SpatialVec(SimTK::Vec3(F_Bo_W[0], F_Bo_W[1], F_Bo_W[2]), SimTK::Vec3(F_Bo_W[3], F_Bo_W[4], F_Bo_W[5]));
  SetSimbodyState(x);
  // The applied forces changed whether or not the state did: Dynamics and Acceleration are realized anew.
  impl_->model.state().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  impl_->model.system().realize(impl_->model.state(), SimTK::Stage::Acceleration);
  const SimTK::Vector& udot = impl_->model.state().getUDot();
  for (int j = 0; j < kNumJoints; ++j) xdot[7 + j] = udot[j];
}

Eigen::Isometry3d WamMultibody::CalcBioTacPose(const double* x) {
  if (options_.dynamics == WamDynamics::kFast) {
    Eigen::Isometry3d X_WB;
    Vector6d V_WB;
    CalcBioTacKinematics(x, &X_WB, &V_WB);
    return X_WB;
  }
  SetSimbodyState(x);
  impl_->model.system().realize(impl_->model.state(), SimTK::Stage::Position);
  const auto& b = impl_->model.matter().getMobilizedBody(impl_->model.biotac_body());
  return ToEigen(b.getBodyTransform(impl_->model.state()));
}

WamMultibody::Vector6d WamMultibody::CalcBioTacVelocity(const double* x) {
  if (options_.dynamics == WamDynamics::kFast) {
    Eigen::Isometry3d X_WB;
    Vector6d V_WB;
    CalcBioTacKinematics(x, &X_WB, &V_WB);
    return V_WB;
  }
  SetSimbodyState(x);
  impl_->model.system().realize(impl_->model.state(), SimTK::Stage::Velocity);
  const auto& b = impl_->model.matter().getMobilizedBody(impl_->model.biotac_body());
  const SimTK::SpatialVec V = b.getBodyVelocity(impl_->model.state());
  Vector6d out;
  out << V[0][0], V[0][1], V[0][2], V[1][0], V[1][1], V[1][2];
  return out;
}

void WamMultibody::CalcBioTacKinematics(const double* x, Eigen::Isometry3d* X_WB, Vector6d* V_WB) {
  if (options_.dynamics == WamDynamics::kFast) {
    SetFastState(x);
    // Without the hand the BioTac "body" is Ground, as in the Simbody model.
    *X_WB = impl_->biotac_frame >= 0 ? impl_->fast.CalcFramePose(impl_->biotac_frame) : Eigen::Isometry3d::Identity();
    *V_WB = impl_->biotac_frame >= 0 ? impl_->fast.CalcFrameVelocity(impl_->biotac_frame) : Vector6d::Zero();
    return;
  }
  SetSimbodyState(x);
  impl_->model.system().realize(impl_->model.state(), SimTK::Stage::Velocity);
  const auto& b = impl_->model.matter().getMobilizedBody(impl_->model.biotac_body());
  *X_WB = ToEigen(b.getBodyTransform(impl_->model.state()));
  const SimTK::SpatialVec V = b.getBodyVelocity(impl_->model.state());
  *V_WB << V[0][0], V[0][1], V[0][2], V[1][0], V[1][1], V[1][2];
}

double WamMultibody::CalcTotalEnergy(const double* x) {
  SetSimbodyState(x);
  SimTK::MultibodySystem& system = impl_->model.system();
  // The applied forces may have changed since the state was last realized.
  impl_->model.state().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  system.realize(impl_->model.state(), SimTK::Stage::Dynamics);
  double e = system.calcKineticEnergy(impl_->model.state()) + system.calcPotentialEnergy(impl_->model.state());
  for (int j = 0; j < kNumJoints; ++j) {
    const double stretch = x[14 + j] - x[j];
    e += 0.5 * config_.reflected_inertia[j] * x[21 + j] * x[21 + j] + CableSpringEnergy(laws_[j], stretch);
  }
  return e;
}

void WamMultibody::MakeRestState(const Eigen::Ref<const Eigen::VectorXd>& q, double* x,
                                 Eigen::Ref<Eigen::VectorXd> tau_hold) {
  if (q.size() != kNumJoints || tau_hold.size() != kNumJoints) {
    throw std::invalid_argument("WamMultibody::MakeRestState: q and tau_hold must have 7 entries");
  }
  for (int j = 0; j < kNumJoints; ++j) {
    x[j] = q[j];
    x[7 + j] = 0.0;
    x[21 + j] = 0.0;
  }
  SetSimbodyState(x);
  impl_->model.system().realize(impl_->model.state(), SimTK::Stage::Position);
  impl_->model.CalcGravityBodyForces(impl_->gravity);
  impl_->model.matter().multiplyBySystemJacobianTranspose(impl_->model.state(), impl_->gravity, impl_->tau);
  for (int j = 0; j < kNumJoints; ++j) {
    tau_hold[j] = -impl_->tau[j];
    x[14 + j] = q[j] + CableStretchForTorque(laws_[j], tau_hold[j]);
  }
}

}  // namespace palpate
