#include "plant/articulated_body_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "plant/wam_simbody_model.h"

namespace palpate {
namespace {

using Vector6d = ArticulatedBodyDynamics::Vector6d;
using Matrix6d = ArticulatedBodyDynamics::Matrix6d;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Motion cross product v x m, v = [w; v_o], m = [m_w; m_o].
Vector6d CrossMotion(const Vector6d& v, const Vector6d& m) {
  Vector6d out;
  out.head<3>() = v.head<3>().cross(m.head<3>());
  out.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}

// Force cross product v x* f, f = [torque; force].
Vector6d CrossForce(const Vector6d& v, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = v.head<3>().cross(f.tail<3>());
  return out;
}

Eigen::Matrix3d ToEigen(const SimTK::Mat33& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  return out;
}

Eigen::Vector3d ToEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// Inertia about the centre of mass from the inertia about a point at offset c from it: I_o = I_c + m (|c|^2 1 - c c^T).
Eigen::Matrix3d ShiftInertia(const Eigen::Matrix3d& I, double m, const Eigen::Vector3d& c, double sign) {
  return I + sign * m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

}  // namespace

ArticulatedBodyDynamics::ArticulatedBodyDynamics(const WamSimbodyModel& model) {
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  const SimTK::State& state = model.state();
  const char* where = "ArticulatedBodyDynamics (plant/articulated_body_dynamics.cc)";
  if (state.getSystemStage() < SimTK::Stage::Instance)
    throw std::logic_error(fmt::format("{}: the Simbody state is not realized to Instance", where));
  if (matter.getNumConstraints() > 0)
    throw std::invalid_argument(fmt::format("{}: the model has {} constraints; only open trees are supported", where,
                                            matter.getNumConstraints()));

  // Each Simbody body -> (group, X_GB): the jointed body it moves with and its pose in that body's frame.
  const int nb = matter.getNumBodies();
  std::vector<int> group(static_cast<std::size_t>(nb), -1);
  std::vector<Eigen::Isometry3d> X_GB(static_cast<std::size_t>(nb), Eigen::Isometry3d::Identity());
  // Mass properties accumulated per group about the group's frame origin: sum m, sum m c, sum I_o.
  struct Accumulated {
    double m = 0.0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();
    Eigen::Matrix3d I_o = Eigen::Matrix3d::Zero();
  };
  std::vector<Accumulated> acc;
  for (SimTK::MobilizedBodyIndex b(1); b < nb; ++b) {
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(b);
    const int parent_body = mobod.getParentMobilizedBody().getMobilizedBodyIndex();
    const Eigen::Isometry3d X_PF = palpate::ToEigen(mobod.getInboardFrame(state));
    const Eigen::Isometry3d X_BM = palpate::ToEigen(mobod.getOutboardFrame(state));
    const std::size_t ib = static_cast<std::size_t>(static_cast<int>(b));
    if (matter.isUsingQuaternion(state, b) || mobod.getNumQ(state) != mobod.getNumU(state))
      throw std::invalid_argument(
          fmt::format("{}: body {} uses quaternions; only Pin and Weld are supported", where, static_cast<int>(b)));
    if (SimTK::MobilizedBody::Pin::isInstanceOf(mobod)) {
      if (n_ >= kMaxDofs)
        throw std::invalid_argument(
            fmt::format("{}: more than kMaxDofs = {} pin joints (body {})", where, kMaxDofs, static_cast<int>(b)));
      if (mobod.getFirstUIndex(state) != n_ || mobod.getFirstQIndex(state) != n_)
        throw std::invalid_argument(
            fmt::format("{}: body {}'s pin has q index {} and u index {}; the recursion "
                        "needs joint i at q[i] and u[i]",
                        where, static_cast<int>(b), static_cast<int>(mobod.getFirstQIndex(state)),
                        static_cast<int>(mobod.getFirstUIndex(state))));
      if (mobod.getQMotionMethod(state) != SimTK::Motion::Free || mobod.getUMotionMethod(state) != SimTK::Motion::Free)
        throw std::invalid_argument(
            fmt::format("{}: body {} has prescribed or locked motion; not supported", where, static_cast<int>(b)));
      Body body;
      body.parent = group[static_cast<std::size_t>(parent_body)];
      const Eigen::Isometry3d X_GF = X_GB[static_cast<std::size_t>(parent_body)] * X_PF;
      body.R_PJ = X_GF.linear();
      body.p_PJ = X_GF.translation();
      const Eigen::Isometry3d X_MB = X_BM.inverse();
      body.R_MB = X_MB.linear();
      body.p_MB = X_MB.translation();
      bodies_.push_back(body);
      acc.emplace_back();
      group[ib] = n_;
      X_GB[ib] = Eigen::Isometry3d::Identity();
      ++n_;
    } else if (SimTK::MobilizedBody::Weld::isInstanceOf(mobod)) {
      group[ib] = group[static_cast<std::size_t>(parent_body)];
      X_GB[ib] = X_GB[static_cast<std::size_t>(parent_body)] * X_PF * X_BM.inverse();
    } else {
      throw std::invalid_argument(fmt::format(
          "{}: body {} has a mobilizer with {} mobilities that is neither Pin nor Weld; the recursion supports only "
          "those",
          where, static_cast<int>(b), mobod.getNumU(state)));
    }
    // Mass properties about the body origin, in B, moved into the group frame G.
    const SimTK::MassProperties& mp = mobod.getBodyMassProperties(state);
    const int g = group[ib];
    const double m = mp.getMass();
    if (g < 0) continue;  // welded to Ground: moves with nothing
    const Eigen::Vector3d c_B = ToEigen(mp.getMassCenter());
    const Eigen::Matrix3d I_com_B = ShiftInertia(ToEigen(mp.getInertia().toMat33()), m, c_B, -1.0);
    const Eigen::Matrix3d& R = X_GB[ib].linear();
    const Eigen::Vector3d c_G = X_GB[ib] * c_B;
    Accumulated& a = acc[static_cast<std::size_t>(g)];
    a.m += m;
    a.mc += m * c_G;
    a.I_o += ShiftInertia(R * I_com_B * R.transpose(), m, c_G, +1.0);
  }
  if (n_ == 0) throw std::invalid_argument(fmt::format("{}: the model has no pin joints", where));
  for (int i = 0; i < n_; ++i) {
    const Accumulated& a = acc[static_cast<std::size_t>(i)];
    Body& body = bodies_[static_cast<std::size_t>(i)];
    if (!(a.m > 0.0)) throw std::invalid_argument(fmt::format("{}: jointed body group {} has no mass", where, i));
    body.mass = a.m;
    body.com_B = a.mc / a.m;
    body.I_com_B = ShiftInertia(a.I_o, a.m, body.com_B, -1.0);
  }

  for (const WamSimbodyModel::Frame& f : model.frames()) {
    const std::size_t ib = static_cast<std::size_t>(static_cast<int>(f.body));
    frames_.push_back({f.name, group[ib], X_GB[ib] * palpate::ToEigen(f.X_BF)});
  }

  // Forces: the uniform gravity is part of the recursion; the model's Custom force is the channel through which
  // its owner applies what the caller passes here (tau, F); anything else would be silently missing.
  const SimTK::GeneralForceSubsystem& forces = model.forces();
  int num_gravity = 0;
  for (SimTK::ForceIndex i(0); i < forces.getNumForces(); ++i) {
    const SimTK::Force& force = forces.getForce(i);
    if (SimTK::Force::Gravity::isInstanceOf(force)) {
      const SimTK::Force::Gravity& gravity = SimTK::Force::Gravity::downcast(force);
      gravity_ = ToEigen(gravity.getGravityVector(state));
      for (SimTK::MobilizedBodyIndex b(1); b < nb; ++b) {
        if (gravity.getBodyIsExcluded(state, b))
          throw std::invalid_argument(
              fmt::format("{}: gravity excludes body {}; not supported", where, static_cast<int>(b)));
      }
      ++num_gravity;
    } else if (!SimTK::Force::Custom::isInstanceOf(force)) {
      throw std::invalid_argument(fmt::format(
          "{}: force element {} is neither Gravity nor the applied-force Custom force", where, static_cast<int>(i)));
    }
  }
  if (num_gravity > 1)
    throw std::invalid_argument(fmt::format("{}: {} gravity elements; expected at most one", where, num_gravity));

  kin_.resize(static_cast<std::size_t>(n_));
  work_.resize(static_cast<std::size_t>(n_));
  u_ = VectorNd::Zero(n_);
  M_ = MatrixNd::Zero(n_, n_);
  h_ = VectorNd::Zero(n_);
  CheckAgainstSimbody(model);
  VectorNd zero = VectorNd::Zero(n_);
  SetState(zero.data(), zero.data());
}

ArticulatedBodyDynamics::~ArticulatedBodyDynamics() = default;

void ArticulatedBodyDynamics::CheckAgainstSimbody(const WamSimbodyModel& model) {
  // A configuration with every joint away from zero, so that a wrong axis, sign or frame shows.
  VectorNd q(n_), u(n_);
  for (int i = 0; i < n_; ++i) {
    q[i] = 0.3 + 0.17 * i;
    u[i] = 0.5 - 0.13 * i;
  }
  SimTK::State s = model.state();
  for (int i = 0; i < n_; ++i) {
    s.updQ()[i] = q[i];
    s.updU()[i] = u[i];
  }
  model.system().realize(s, SimTK::Stage::Velocity);
  SetState(q.data(), u.data());
  double worst = 0.0;
  for (std::size_t k = 0; k < model.frames().size(); ++k) {
    const WamSimbodyModel::Frame& f = model.frames()[k];
    const Eigen::Isometry3d X_simbody =
        palpate::ToEigen(model.matter().getMobilizedBody(f.body).getBodyTransform(s) * f.X_BF);
    worst = std::max(worst, (X_simbody.matrix() - CalcFramePose(static_cast<int>(k)).matrix()).cwiseAbs().maxCoeff());
  }
  SimTK::Matrix M_simbody;
  model.matter().calcM(s, M_simbody);
  MatrixNd M;
  CalcMassMatrix(&M);
  const double scale = M.cwiseAbs().maxCoeff();
  for (int r = 0; r < n_; ++r)
    for (int c = 0; c < n_; ++c) worst = std::max(worst, std::abs(M(r, c) - M_simbody(r, c)) / scale);
  if (!(worst < 1e-9)) {
    throw std::logic_error(fmt::format(
        "ArticulatedBodyDynamics (plant/articulated_body_dynamics.cc): the compiled recursion disagrees with Simbody "
        "by {:.3g} (frame poses, mass matrix relative) at the check configuration",
        worst));
  }
}

const std::string& ArticulatedBodyDynamics::frame_name(int frame) const {
  return frames_.at(static_cast<std::size_t>(frame)).name;
}

int ArticulatedBodyDynamics::FrameIndex(const std::string& name) const {
  std::string known;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].name == name) return static_cast<int>(i);
    known += (i ? ", " : "") + frames_[i].name;
  }
  throw std::invalid_argument(
      fmt::format("ArticulatedBodyDynamics: no frame named '{}' (the model has: {})", name, known));
}

void ArticulatedBodyDynamics::SetState(const double* q, const double* u) {
  for (int i = 0; i < n_; ++i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    Kinematics& k = kin_[static_cast<std::size_t>(i)];
    u_[i] = u[i];
    Eigen::Matrix3d R_WF;
    Eigen::Vector3d p_WF;
    Vector6d v_parent;
    if (b.parent < 0) {
      R_WF = b.R_PJ;
      p_WF = b.p_PJ;
      v_parent.setZero();
    } else {
      const Kinematics& kp = kin_[static_cast<std::size_t>(b.parent)];
      R_WF.noalias() = kp.R_WB * b.R_PJ;
      p_WF = kp.p_WB + kp.R_WB * b.p_PJ;
      v_parent = kp.v;
    }
    // X_FM = Rz(q): the pin turns about the common z axis of F and M.
    const double cq = std::cos(q[i]), sq = std::sin(q[i]);
    Eigen::Matrix3d R_WM;
    R_WM.col(0) = cq * R_WF.col(0) + sq * R_WF.col(1);
    R_WM.col(1) = -sq * R_WF.col(0) + cq * R_WF.col(1);
    R_WM.col(2) = R_WF.col(2);
    k.R_WB.noalias() = R_WM * b.R_MB;
    k.p_WB = p_WF + R_WM * b.p_MB;
    const Eigen::Vector3d axis = R_WF.col(2);
    k.S.head<3>() = axis;
    k.S.tail<3>() = p_WF.cross(axis);
    const Vector6d vJ = k.S * u[i];
    k.v = v_parent + vJ;
    k.c = CrossMotion(k.v, vJ);
    // Spatial inertia about W's origin: [I_o, m [c]x; -m [c]x, m 1].
    const Eigen::Vector3d c = k.p_WB + k.R_WB * b.com_B;
    const Eigen::Matrix3d I_o = ShiftInertia(k.R_WB * b.I_com_B * k.R_WB.transpose(), b.mass, c, +1.0);
    const Eigen::Matrix3d mC = b.mass * Skew(c);
    k.I.topLeftCorner<3, 3>() = I_o;
    k.I.topRightCorner<3, 3>() = mC;
    k.I.bottomLeftCorner<3, 3>() = -mC;
    k.I.bottomRightCorner<3, 3>() = b.mass * Eigen::Matrix3d::Identity();
    k.Iv.noalias() = k.I * k.v;
    k.bias = CrossForce(k.v, k.Iv);
  }
}

Eigen::Isometry3d ArticulatedBodyDynamics::CalcFramePose(int frame) const {
  const Frame& f = frames_[static_cast<std::size_t>(frame)];
  if (f.body < 0) return f.X_BF;
  const Kinematics& k = kin_[static_cast<std::size_t>(f.body)];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().noalias() = k.R_WB * f.X_BF.linear();
  X.translation() = k.p_WB + k.R_WB * f.X_BF.translation();
  return X;
}

ArticulatedBodyDynamics::Vector6d ArticulatedBodyDynamics::CalcFrameVelocity(int frame) const {
  const Frame& f = frames_[static_cast<std::size_t>(frame)];
  Vector6d V = Vector6d::Zero();
  if (f.body < 0) return V;
  const Kinematics& k = kin_[static_cast<std::size_t>(f.body)];
  const Eigen::Vector3d p = k.p_WB + k.R_WB * f.X_BF.translation();
  V.head<3>() = k.v.head<3>();
  V.tail<3>() = k.v.tail<3>() + k.v.head<3>().cross(p);
  return V;
}

void ArticulatedBodyDynamics::CalcFrameJacobian(int frame, Matrix6Nd* J) const {
  J->setZero(6, n_);
  const Frame& f = frames_[static_cast<std::size_t>(frame)];
  if (f.body < 0) return;
  const Kinematics& kb = kin_[static_cast<std::size_t>(f.body)];
  const Eigen::Vector3d p = kb.p_WB + kb.R_WB * f.X_BF.translation();
  for (int j = f.body; j >= 0; j = bodies_[static_cast<std::size_t>(j)].parent) {
    const Vector6d& S = kin_[static_cast<std::size_t>(j)].S;
    J->col(j).head<3>() = S.head<3>();
    J->col(j).tail<3>() = S.tail<3>() + S.head<3>().cross(p);
  }
}

ArticulatedBodyDynamics::Vector6d ArticulatedBodyDynamics::ForceAboutOrigin(int frame, const Vector6d& F) const {
  const Eigen::Isometry3d X = CalcFramePose(frame);
  Vector6d out;
  out.head<3>() = F.head<3>() + X.translation().cross(F.tail<3>());
  out.tail<3>() = F.tail<3>();
  return out;
}

void ArticulatedBodyDynamics::CalcForwardDynamics(const double* tau, int frame, const Vector6d& F_Fo_W, double* udot) {
  for (int i = 0; i < n_; ++i) {
    Work& w = work_[static_cast<std::size_t>(i)];
    const Kinematics& k = kin_[static_cast<std::size_t>(i)];
    w.IA = k.I;
    w.pA = k.bias;
  }
  const int force_body = frame >= 0 ? frames_[static_cast<std::size_t>(frame)].body : -1;
  if (force_body >= 0) work_[static_cast<std::size_t>(force_body)].pA -= ForceAboutOrigin(frame, F_Fo_W);
  // Inward: articulated inertias and bias forces.
  for (int i = n_ - 1; i >= 0; --i) {
    Work& w = work_[static_cast<std::size_t>(i)];
    const Kinematics& k = kin_[static_cast<std::size_t>(i)];
    w.U.noalias() = w.IA * k.S;
    w.D = k.S.dot(w.U);
    w.uu = tau[i] - k.S.dot(w.pA);
    const int p = bodies_[static_cast<std::size_t>(i)].parent;
    if (p < 0) continue;
    Work& wp = work_[static_cast<std::size_t>(p)];
    const double inv_D = 1.0 / w.D;
    w.IA.noalias() -= (inv_D * w.U) * w.U.transpose();
    wp.IA += w.IA;
    wp.pA.noalias() += w.pA + w.IA * k.c + (w.uu * inv_D) * w.U;
  }
  // Outward: accelerations; Ground accelerates up at g (gravity as a base acceleration).
  Vector6d a0;
  a0.head<3>().setZero();
  a0.tail<3>() = -gravity_;
  for (int i = 0; i < n_; ++i) {
    Work& w = work_[static_cast<std::size_t>(i)];
    const Kinematics& k = kin_[static_cast<std::size_t>(i)];
    const int p = bodies_[static_cast<std::size_t>(i)].parent;
    const Vector6d a = (p < 0 ? a0 : work_[static_cast<std::size_t>(p)].a) + k.c;
    udot[i] = (w.uu - w.U.dot(a)) / w.D;
    w.a = a + k.S * udot[i];
  }
}

void ArticulatedBodyDynamics::CalcMassMatrix(MatrixNd* M) {
  M->setZero(n_, n_);  // bodies on different branches do not couple
  for (int i = 0; i < n_; ++i) work_[static_cast<std::size_t>(i)].IA = kin_[static_cast<std::size_t>(i)].I;
  for (int i = n_ - 1; i >= 0; --i) {
    const Work& w = work_[static_cast<std::size_t>(i)];
    const Vector6d F = w.IA * kin_[static_cast<std::size_t>(i)].S;
    (*M)(i, i) = kin_[static_cast<std::size_t>(i)].S.dot(F);
    for (int j = bodies_[static_cast<std::size_t>(i)].parent; j >= 0; j = bodies_[static_cast<std::size_t>(j)].parent) {
      (*M)(i, j) = (*M)(j, i) = kin_[static_cast<std::size_t>(j)].S.dot(F);
    }
    const int p = bodies_[static_cast<std::size_t>(i)].parent;
    if (p >= 0) work_[static_cast<std::size_t>(p)].IA += w.IA;
  }
}

void ArticulatedBodyDynamics::CalcBiasForces(VectorNd* h) {
  h->resize(n_);
  Vector6d a0;
  a0.head<3>().setZero();
  a0.tail<3>() = -gravity_;
  for (int i = 0; i < n_; ++i) {
    Work& w = work_[static_cast<std::size_t>(i)];
    const Kinematics& k = kin_[static_cast<std::size_t>(i)];
    const int p = bodies_[static_cast<std::size_t>(i)].parent;
    w.a = (p < 0 ? a0 : work_[static_cast<std::size_t>(p)].a) + k.c;
    w.f.noalias() = k.I * w.a;
    w.f += k.bias;
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const Work& w = work_[static_cast<std::size_t>(i)];
    (*h)[i] = kin_[static_cast<std::size_t>(i)].S.dot(w.f);
    const int p = bodies_[static_cast<std::size_t>(i)].parent;
    if (p >= 0) work_[static_cast<std::size_t>(p)].f += w.f;
  }
}

void ArticulatedBodyDynamics::CalcForwardDynamicsCrb(const double* tau, int frame, const Vector6d& F_Fo_W,
                                                     double* udot) {
  CalcMassMatrix(&M_);
  CalcBiasForces(&h_);
  VectorNd rhs(n_);
  for (int i = 0; i < n_; ++i) rhs[i] = tau[i] - h_[i];
  const int force_body = frame >= 0 ? frames_[static_cast<std::size_t>(frame)].body : -1;
  if (force_body >= 0) {
    // J_F^T F = sum over the joints that move the frame of S_j . F about W's origin.
    const Vector6d F = ForceAboutOrigin(frame, F_Fo_W);
    for (int j = force_body; j >= 0; j = bodies_[static_cast<std::size_t>(j)].parent)
      rhs[j] += kin_[static_cast<std::size_t>(j)].S.dot(F);
  }
  llt_.compute(M_);
  Eigen::Map<VectorNd>(udot, n_) = llt_.solve(rhs);
}

double ArticulatedBodyDynamics::CalcKineticEnergy() const {
  double e = 0.0;
  for (const Kinematics& k : kin_) e += 0.5 * k.v.dot(k.Iv);
  return e;
}

double ArticulatedBodyDynamics::CalcGravityPotentialEnergy() const {
  double e = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    const Kinematics& k = kin_[static_cast<std::size_t>(i)];
    e -= b.mass * gravity_.dot(k.p_WB + k.R_WB * b.com_B);
  }
  return e;
}

}  // namespace palpate
