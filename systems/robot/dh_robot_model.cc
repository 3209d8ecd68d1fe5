#include "systems/robot/dh_robot_model.h"

#include <cmath>
#include <stdexcept>

namespace palpate {
namespace {

using Vector6d = DhRobotModel::Vector6d;
using Matrix6d = DhRobotModel::Matrix6d;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Spatial inertia [angular; linear] about the frame origin of a body with COM c and inertia Ic about the COM, all
// in that frame.
Matrix6d SpatialInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  const Eigen::Matrix3d C = Skew(c);
  Matrix6d I;
  I.topLeftCorner<3, 3>() = Ic + m * C * C.transpose();
  I.topRightCorner<3, 3>() = m * C;
  I.bottomLeftCorner<3, 3>() = m * C.transpose();
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

// The same inertia re-expressed in W about W's origin, given X_WL.
Matrix6d ToWorld(const Matrix6d& I_L, const Eigen::Isometry3d& X_WL) {
  // Force transform from L to W: [R 0; [p]R R]; I_W = Xf I_L Xf^T... applied blockwise.
  const Eigen::Matrix3d R = X_WL.linear();
  const Eigen::Matrix3d P = Skew(X_WL.translation());
  Matrix6d X;
  X.topLeftCorner<3, 3>() = R;
  X.topRightCorner<3, 3>() = P * R;
  X.bottomLeftCorner<3, 3>().setZero();
  X.bottomRightCorner<3, 3>() = R;
  return X * I_L * X.transpose();
}

// Motion cross product v x m.
Vector6d CrossMotion(const Vector6d& v, const Vector6d& m) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(m.head<3>());
  r.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return r;
}

// Force cross product v x* f.
Vector6d CrossForce(const Vector6d& v, const Vector6d& f) {
  Vector6d r;
  r.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  r.tail<3>() = v.head<3>().cross(f.tail<3>());
  return r;
}

Eigen::Isometry3d DhTransform(const DhRow& r, double q) {
  const double cq = std::cos(q), sq = std::sin(q), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << cq, -sq * ca, sq * sa, sq, cq * ca, -cq * sa, 0, sa, ca;
  X.translation() << r.a * cq, r.a * sq, r.d;
  return X;
}

}  // namespace

DhChainDescription MakeWamChainDescription(const WamConfig& c) {
  DhChainDescription chain;
  chain.dh.assign(c.dh.begin(), c.dh.end());
  chain.links.assign(c.links.begin(), c.links.end());
  chain.links[6] = CombineBodies(c.links[6], WamToolBodies(c));
  chain.frames = WamToolFrames(c);
  chain.gravity_W = Eigen::Vector3d(0.0, 0.0, -c.gravity);
  chain.reflected_inertia.assign(c.reflected_inertia.begin(), c.reflected_inertia.end());
  return chain;
}

DhRobotModel::DhRobotModel(const DhChainDescription& chain, const Options& options)
    : n_(static_cast<int>(chain.dh.size())), options_(options), dh_(chain.dh), gravity_W_(chain.gravity_W) {
  if (n_ == 0 || chain.links.size() != chain.dh.size()) {
    throw std::invalid_argument("DhRobotModel (systems/robot/dh_robot_model.cc): DhChainDescription has " +
                                std::to_string(chain.dh.size()) + " DH rows and " + std::to_string(chain.links.size()) +
                                " link bodies; give one body per DH row (at least one)");
  }
  if (!chain.reflected_inertia.empty() && chain.reflected_inertia.size() != chain.dh.size()) {
    throw std::invalid_argument("DhRobotModel: DhChainDescription.reflected_inertia has " +
                                std::to_string(chain.reflected_inertia.size()) + " entries; give 0 or " +
                                std::to_string(n_));
  }
  if (options_.include_reflected_inertia && chain.reflected_inertia.empty()) {
    throw std::invalid_argument(
        "DhRobotModel: Options.include_reflected_inertia is set but "
        "DhChainDescription.reflected_inertia is empty");
  }
  reflected_ = Eigen::VectorXd::Zero(n_);
  for (std::size_t j = 0; j < chain.reflected_inertia.size(); ++j) reflected_[j] = chain.reflected_inertia[j];
  for (const auto& b : chain.links) I_body_.push_back(SpatialInertia(b.mass, b.p_com, b.I_com));

  names_.push_back("base");
  frame_link_.push_back(0);
  X_LF_.push_back(Eigen::Isometry3d::Identity());
  for (int i = 1; i <= n_; ++i) {
    names_.push_back("link" + std::to_string(i));
    frame_link_.push_back(i);
    X_LF_.push_back(Eigen::Isometry3d::Identity());
  }
  for (const auto& f : chain.frames) {
    if (f.link < 0 || f.link > n_) {
      throw std::invalid_argument("DhRobotModel: frame '" + f.name + "' is on link " + std::to_string(f.link) +
                                  "; links are 0 (base) .. " + std::to_string(n_));
    }
    if (FrameIndex(f.name) >= 0) {
      throw std::invalid_argument("DhRobotModel: frame name '" + f.name + "' is used twice; names must be unique");
    }
    names_.push_back(f.name);
    frame_link_.push_back(f.link);
    X_LF_.push_back(f.X_LF);
  }

  q_ = Eigen::VectorXd::Zero(n_);
  v_ = Eigen::VectorXd::Zero(n_);
  X_W_.assign(n_ + 1, Eigen::Isometry3d::Identity());
  S_.assign(n_, Vector6d::Zero());
  V_.assign(n_, Vector6d::Zero());
  I_W_.assign(n_, Matrix6d::Zero());
  a_.assign(n_, Vector6d::Zero());
  f_.assign(n_, Vector6d::Zero());
  Ic_.assign(n_, Matrix6d::Zero());
  SetState(q_, v_);
}

int DhRobotModel::FrameIndex(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void DhRobotModel::CheckFrame(int frame) const {
  if (frame < 0 || frame >= num_frames()) {
    throw std::out_of_range("DhRobotModel: frame index " + std::to_string(frame) + " is out of range 0.." +
                            std::to_string(num_frames() - 1));
  }
}

void DhRobotModel::SetState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (q.size() != n_ || v.size() != n_) {
    throw std::invalid_argument("DhRobotModel::SetState: q has " + std::to_string(q.size()) + " and v " +
                                std::to_string(v.size()) + " entries; the arm has " + std::to_string(n_) + " joints");
  }
  q_ = q;
  v_ = v;
  X_W_[0].setIdentity();
  Vector6d V_parent = Vector6d::Zero();
  for (int j = 0; j < n_; ++j) {
    const Eigen::Vector3d z = X_W_[j].linear().col(2);
    const Eigen::Vector3d p = X_W_[j].translation();
    S_[j].head<3>() = z;
    S_[j].tail<3>() = p.cross(z);
    X_W_[j + 1] = X_W_[j] * DhTransform(dh_[j], q_[j]);
    I_W_[j] = ToWorld(I_body_[j], X_W_[j + 1]);
    V_[j] = V_parent + S_[j] * v_[j];
    V_parent = V_[j];
  }
}

Eigen::Isometry3d DhRobotModel::CalcFramePose(int frame) const {
  CheckFrame(frame);
  return X_W_[frame_link_[frame]] * X_LF_[frame];
}

void DhRobotModel::CalcFrameJacobian(int frame, Eigen::Ref<Eigen::MatrixXd> J) const {
  CheckFrame(frame);
  const int link = frame_link_[frame];
  const Eigen::Vector3d p_WF = X_W_[link] * X_LF_[frame].translation();
  J.setZero();
  for (int j = 0; j < link; ++j) {
    J.col(j).head<3>() = S_[j].head<3>();
    J.col(j).tail<3>() = S_[j].tail<3>() + S_[j].head<3>().cross(p_WF);
  }
}

void DhRobotModel::CalcFrameBiasAcceleration(int frame, Eigen::Ref<Eigen::VectorXd> Jdot_v) const {
  CheckFrame(frame);
  const int link = frame_link_[frame];
  // Spatial acceleration of the link at vdot = 0 (no gravity), then the classical acceleration of F's origin:
  // a_F = a_O + wdot x p + w x v_F.
  Vector6d A = Vector6d::Zero();
  for (int j = 0; j < link; ++j) A += CrossMotion(V_[j], S_[j]) * v_[j];
  if (link == 0) {
    Jdot_v.setZero();
    return;
  }
  const Vector6d& V = V_[link - 1];
  const Eigen::Vector3d p = X_W_[link] * X_LF_[frame].translation();
  const Eigen::Vector3d w = V.head<3>();
  const Eigen::Vector3d v_F = V.tail<3>() + w.cross(p);
  Jdot_v.head<3>() = A.head<3>();
  Jdot_v.tail<3>() = A.tail<3>() + A.head<3>().cross(p) + w.cross(v_F);
}

void DhRobotModel::CalcMassMatrix(Eigen::Ref<Eigen::MatrixXd> M) const {
  Ic_[n_ - 1] = I_W_[n_ - 1];
  for (int j = n_ - 2; j >= 0; --j) Ic_[j] = Ic_[j + 1] + I_W_[j];
  for (int j = 0; j < n_; ++j) {
    const Vector6d F = Ic_[j] * S_[j];
    for (int i = 0; i <= j; ++i) {
      const double m = S_[i].dot(F);
      M(i, j) = m;
      M(j, i) = m;
    }
  }
  if (options_.include_reflected_inertia) M.diagonal() += reflected_;
}

void DhRobotModel::Rnea(const double* vdot, bool with_velocity, bool with_gravity,
                        Eigen::Ref<Eigen::VectorXd> tau) const {
  Vector6d A = Vector6d::Zero();
  if (with_gravity) A.tail<3>() = -gravity_W_;  // the base accelerates up at g: gravity on every body
  for (int j = 0; j < n_; ++j) {
    if (with_velocity) A += CrossMotion(V_[j], S_[j]) * v_[j];
    if (vdot) A += S_[j] * vdot[j];
    a_[j] = A;
    f_[j] = I_W_[j] * A;
    if (with_velocity) f_[j] += CrossForce(V_[j], I_W_[j] * V_[j]);
  }
  for (int j = n_ - 1; j >= 0; --j) {
    tau[j] = S_[j].dot(f_[j]);
    if (j > 0) f_[j - 1] += f_[j];
  }
}

void DhRobotModel::CalcBiasTorques(Eigen::Ref<Eigen::VectorXd> h) const { Rnea(nullptr, true, true, h); }

void DhRobotModel::CalcGravityTorques(Eigen::Ref<Eigen::VectorXd> g) const { Rnea(nullptr, false, true, g); }

void DhRobotModel::CalcInverseDynamics(const Eigen::Ref<const Eigen::VectorXd>& vdot,
                                       Eigen::Ref<Eigen::VectorXd> tau) const {
  Rnea(vdot.data(), true, true, tau);
  if (options_.include_reflected_inertia) tau += reflected_.cwiseProduct(vdot);
}

}  // namespace palpate
