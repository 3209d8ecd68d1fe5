#include "plant/simbody_robot_model.h"

#include <stdexcept>

#include "plant/wam_simbody_model.h"

namespace palpate {

struct SimbodyRobotModel::Impl {
  explicit Impl(const WamConfig& c) : model(c) {}
  WamSimbodyModel model;
  // Preallocated Simbody work storage (Simbody still allocates internally).
  mutable SimTK::Matrix J;
  mutable SimTK::Matrix M;
  mutable SimTK::Vector tau, zero_u;
  mutable SimTK::Vector_<SimTK::SpatialVec> gravity;

  const WamSimbodyModel::Frame& frame(int i) const {
    if (i < 0 || i >= static_cast<int>(model.frames().size())) {
      throw std::out_of_range("SimbodyRobotModel: frame index " + std::to_string(i) + " out of range 0.." +
                              std::to_string(model.frames().size() - 1));
    }
    return model.frames()[static_cast<std::size_t>(i)];
  }
};

SimbodyRobotModel::SimbodyRobotModel(const WamConfig& config) : impl_(std::make_unique<Impl>(config)) {
  impl_->J.resize(6, 7);
  impl_->M.resize(7, 7);
  impl_->tau.resize(7);
  impl_->zero_u = SimTK::Vector(7, 0.0);
  SetState(Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7));
}

SimbodyRobotModel::~SimbodyRobotModel() = default;

int SimbodyRobotModel::num_frames() const { return static_cast<int>(impl_->model.frames().size()); }

int SimbodyRobotModel::FrameIndex(const std::string& name) const {
  const auto& frames = impl_->model.frames();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const std::string& SimbodyRobotModel::FrameName(int frame) const { return impl_->frame(frame).name; }

void SimbodyRobotModel::SetState(const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (q.size() != 7 || v.size() != 7) {
    throw std::invalid_argument("SimbodyRobotModel::SetState: q and v must have 7 entries (got " +
                                std::to_string(q.size()) + ", " + std::to_string(v.size()) + ")");
  }
  SimTK::State& s = impl_->model.state();
  for (int j = 0; j < 7; ++j) {
    s.updQ()[j] = q[j];
    s.updU()[j] = v[j];
  }
  impl_->model.system().realize(s, SimTK::Stage::Velocity);
}

Eigen::Isometry3d SimbodyRobotModel::CalcFramePose(int frame) const {
  const auto& f = impl_->frame(frame);
  const SimTK::MobilizedBody& b = impl_->model.matter().getMobilizedBody(f.body);
  return ToEigen(b.getBodyTransform(impl_->model.state()) * f.X_BF);
}

void SimbodyRobotModel::CalcFrameJacobian(int frame, Eigen::Ref<Eigen::MatrixXd> J) const {
  const auto& f = impl_->frame(frame);
  impl_->model.matter().calcFrameJacobian(impl_->model.state(), f.body, f.X_BF.p(), impl_->J);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 7; ++c) J(r, c) = impl_->J(r, c);
}

void SimbodyRobotModel::CalcFrameBiasAcceleration(int frame, Eigen::Ref<Eigen::VectorXd> Jdot_v) const {
  const auto& f = impl_->frame(frame);
  const SimTK::SpatialVec a = impl_->model.matter().calcBiasForFrameJacobian(impl_->model.state(), f.body, f.X_BF.p());
  for (int k = 0; k < 3; ++k) {
    Jdot_v[k] = a[0][k];
    Jdot_v[k + 3] = a[1][k];
  }
}

void SimbodyRobotModel::CalcMassMatrix(Eigen::Ref<Eigen::MatrixXd> M) const {
  impl_->model.matter().calcM(impl_->model.state(), impl_->M);
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) M(r, c) = impl_->M(r, c);
}

void SimbodyRobotModel::CalcBiasTorques(Eigen::Ref<Eigen::VectorXd> h) const {
  // Residual of M*0 + C v - J^T F_gravity: the torques that hold the arm at zero acceleration.
  impl_->model.CalcGravityBodyForces(impl_->gravity);
  impl_->model.matter().calcResidualForceIgnoringConstraints(impl_->model.state(), SimTK::Vector(), impl_->gravity,
                                                             impl_->zero_u, impl_->tau);
  for (int j = 0; j < 7; ++j) h[j] = impl_->tau[j];
}

void SimbodyRobotModel::CalcGravityTorques(Eigen::Ref<Eigen::VectorXd> g) const {
  impl_->model.CalcGravityBodyForces(impl_->gravity);
  impl_->model.matter().multiplyBySystemJacobianTranspose(impl_->model.state(), impl_->gravity, impl_->tau);
  for (int j = 0; j < 7; ++j) g[j] = -impl_->tau[j];
}

}  // namespace palpate
