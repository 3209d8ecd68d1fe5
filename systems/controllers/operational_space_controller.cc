#include "systems/controllers/operational_space_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace palpate {

OperationalSpaceController::OperationalSpaceController(const OperationalSpaceControllerConfig& config,
                                                       std::shared_ptr<const RobotModel> model)
    : config_(config), model_(std::move(model), config.frame_name, "OperationalSpaceController") {
  if (!(config_.rate_hz > 0.0))
    throw std::invalid_argument(
        fmt::format("OperationalSpaceController: rate_hz = {} must be positive", config_.rate_hz));
  if (config_.damping_max < 0 || config_.singular_threshold <= 0 || config_.qddot_cutoff_hz <= 0 ||
      config_.max_joint_speed <= 0 || config_.max_tracking_error <= 0)
    throw std::invalid_argument(
        "OperationalSpaceController: damping_max must be >= 0 and singular_threshold, qddot_cutoff_hz, "
        "max_joint_speed, max_tracking_error > 0");
  dt_ = 1.0 / config_.rate_hz;
  in_enc_ = DeclareVectorInputPort("encoders", 2 * kArmJoints);
  in_p_ = DeclareVectorInputPort("position_d", 3);
  in_v_ = DeclareVectorInputPort("velocity_d", 3);
  in_q_ = DeclareVectorInputPort("orientation_d", 4, {"w", "x", "y", "z"});
  in_w_ = DeclareVectorInputPort("omega_d", 3);
  in_axis_ = DeclareVectorInputPort("compliant_axis", 3);
  x_.q_d = DeclareDiscreteState<7>("q_d", Vector7d::Zero());
  x_.qdot_d = DeclareDiscreteState<7>("qdot_d", Vector7d::Zero());
  x_.qddot_d = DeclareDiscreteState<7>("qddot_d", Vector7d::Zero());
  x_.tau = DeclareDiscreteState<7>("tau", Vector7d::Zero());
  x_.q_post = DeclareDiscreteState<7>("q_post", Vector7d::Zero());
  x_.task_error = DeclareDiscreteState<6>("task_error", Vector6d::Zero());
  x_.initialized = DeclareDiscreteState("initialized", 0.0);
  DeclarePeriodicDiscreteUpdate(dt_, 0.0, [this](const LeafContext& c, State& next) { Update(c, next); });
  tau_out_ = DeclareVectorOutputPort(
      "tau", kArmJoints, [this](const LeafContext& c, VectorRef y) { y = x_.tau(c.discrete_state()); },
      Dependencies::StateOnly(), {}, "joint_torque");
  qdot_d_out_ = DeclareVectorOutputPort(
      "qdot_d", kArmJoints, [this](const LeafContext& c, VectorRef y) { y = x_.qdot_d(c.discrete_state()); },
      Dependencies::StateOnly());
  task_error_out_ = DeclareVectorOutputPort(
      "task_error", 6, [this](const LeafContext& c, VectorRef y) { y = x_.task_error(c.discrete_state()); },
      Dependencies::StateOnly());
}

void OperationalSpaceController::Update(const LeafContext& c, State& next) const {
  const auto enc = EvalVectorInput(c, in_enc_);
  const Vector7d q = enc.head<kArmJoints>(), v = enc.tail<kArmJoints>();
  const Eigen::Vector3d p_d = EvalVectorInput(c, in_p_), v_d = EvalVectorInput(c, in_v_);
  const auto qd_in = EvalVectorInput(c, in_q_);
  const Eigen::Vector3d omega_d = EvalVectorInput(c, in_w_);
  Eigen::Vector3d n = EvalVectorInput(c, in_axis_);
  const double n_norm = n.norm();
  const bool compliant = n_norm > 1e-9;
  if (compliant) n /= n_norm;
  const auto x = c.discrete_state();
  auto xn = next.discrete();
  const bool first = x_.initialized(x) < 0.5;

  Eigen::Isometry3d X_WF;
  Matrix67d J;
  model_.Update(q, v, &X_WF, &J);

  // Task-space reference velocity: equation 1 (orientation), equation 4's K_x term (position).
  Eigen::Quaterniond q_d(qd_in[0], qd_in[1], qd_in[2], qd_in[3]);
  const double qn = q_d.norm();
  const bool have_pose = qn > 1e-9;  // a zero quaternion: no desired pose yet (see the class comment)
  q_d = have_pose ? Eigen::Quaterniond(q_d.coeffs() / qn) : Eigen::Quaterniond(X_WF.rotation());
  const Eigen::Vector3d e_o = QuaternionError(Eigen::Quaterniond(X_WF.rotation()), q_d);
  Eigen::Vector3d e_p = have_pose ? Eigen::Vector3d(p_d - X_WF.translation()) : Eigen::Vector3d::Zero();
  if (compliant) e_p -= n * n.dot(e_p);
  Vector6d xdot_r;
  xdot_r.head<3>() = omega_d - config_.K_o.cwiseProduct(e_o);
  xdot_r.tail<3>() = v_d + config_.K_x.cwiseProduct(e_p);

  // Damped pseudo-inverse through the 6 x 6 J J^T (fixed size: no allocation).
  const Matrix6d A = J * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(A, Eigen::EigenvaluesOnly);
  const double s_min = std::sqrt(std::max(eig.eigenvalues()[0], 0.0));
  double lambda2 = 0.0;
  if (s_min < config_.singular_threshold) {
    const double r = s_min / config_.singular_threshold;
    lambda2 = config_.damping_max * config_.damping_max * (1.0 - r * r);
  }
  const Eigen::LDLT<Matrix6d> ldlt(A + lambda2 * Matrix6d::Identity());

  const Vector7d q_post = first ? (config_.q_post.allFinite() ? config_.q_post : q) : Vector7d(x_.q_post(x));
  const Vector7d z = config_.K_post.cwiseProduct(q_post - q);
  // (I - J+ J) z: exact null-space projection where lambda = 0 (away from singularities).
  const Vector7d z_null = z - J.transpose() * ldlt.solve(J * z);
  Vector7d qdot_d = J.transpose() * ldlt.solve(xdot_r) + z_null;
  const double peak = qdot_d.cwiseAbs().maxCoeff();
  if (peak > config_.max_joint_speed) qdot_d *= config_.max_joint_speed / peak;  // keeps the direction

  // Numerical integration and (filtered) differentiation of qdot_d.
  Vector7d q_des = first ? q : Vector7d(x_.q_d(x));
  const Vector7d qdot_prev = first ? qdot_d : Vector7d(x_.qdot_d(x));
  Vector7d qddot = first ? Vector7d::Zero() : Vector7d(x_.qddot_d(x));
  const double tau_f = 1.0 / (2.0 * M_PI * config_.qddot_cutoff_hz);
  const double alpha = dt_ / (tau_f + dt_);
  qddot += alpha * ((qdot_d - qdot_prev) / dt_ - qddot);
  q_des += qdot_d * dt_;
  q_des = q + (q_des - q).cwiseMax(-config_.max_tracking_error).cwiseMin(config_.max_tracking_error);

  // Equation 3.
  Matrix7d M;
  Vector7d h;
  model_.model().CalcMassMatrix(M);
  model_.model().CalcBiasTorques(h);
  Vector7d tau_kp = config_.K_p.cwiseProduct(q_des - q);
  if (compliant) {
    // The force the position feedback would exert at the frame, f = J^{+T} tau; drop its component along n.
    const Vector6d f = ldlt.solve(J * tau_kp);
    tau_kp -= J.bottomRows<3>().transpose() * (n * n.dot(f.tail<3>()));
  }
  const Vector7d tau = M * qddot + h + tau_kp + config_.K_d.cwiseProduct(qdot_d - v);

  x_.q_d(xn) = q_des;
  x_.qdot_d(xn) = qdot_d;
  x_.qddot_d(xn) = qddot;
  x_.tau(xn) = tau;
  x_.q_post(xn) = q_post;
  x_.task_error(xn) << e_o, e_p;
  x_.initialized(xn) = 1.0;
}

}  // namespace palpate
