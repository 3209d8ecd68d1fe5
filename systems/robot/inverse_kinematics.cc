#include "systems/robot/inverse_kinematics.h"

#include <stdexcept>

#include <Eigen/Dense>

namespace palpate {
namespace {

// Pose error [rotation vector; translation] of the target relative to the current pose, both in W.
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_target) {
  Eigen::Matrix<double, 6, 1> e;
  const Eigen::AngleAxisd aa(X_target.linear() * X.linear().transpose());
  e.head<3>() = aa.angle() * aa.axis();
  e.tail<3>() = X_target.translation() - X.translation();
  return e;
}

}  // namespace

IkResult SolveInverseKinematics(RobotModel& model, int frame, const Eigen::Isometry3d& X_WF_target,
                                const Eigen::VectorXd& q_seed, const IkOptions& o) {
  const int n = model.num_joints();
  if (q_seed.size() != n) {
    throw std::invalid_argument("SolveInverseKinematics: q_seed has " + std::to_string(q_seed.size()) +
                                " entries, the model " + std::to_string(n) + " joints");
  }
  if (frame < 0 || frame >= model.num_frames()) {
    throw std::invalid_argument("SolveInverseKinematics: frame index " + std::to_string(frame) + " out of range");
  }
  const bool limits = o.q_min.size() == n && o.q_max.size() == n;
  const Eigen::VectorXd q_rest = (o.q_rest.size() == n) ? o.q_rest : q_seed;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  IkResult r;
  r.q = q_seed;
  Eigen::MatrixXd J(6, n);
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    model.SetState(r.q, zero);
    const Eigen::Matrix<double, 6, 1> e = PoseError(model.CalcFramePose(frame), X_WF_target);
    r.rotation_error = e.head<3>().norm();
    r.position_error = e.tail<3>().norm();
    if (r.rotation_error + r.position_error < o.tolerance) {
      r.converged = true;
      break;
    }
    model.CalcFrameJacobian(frame, J);
    const Eigen::MatrixXd JJt = J * J.transpose() + o.damping * o.damping * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(JJt);
    Eigen::VectorXd dq = J.transpose() * ldlt.solve(e);
    if (o.nullspace_gain > 0.0) {
      // Exact null-space projector (I - V_r V_r^T, V_r the right singular vectors of J with non-zero singular
      // values): a damped projector would leak the posture pull into the task and stall the convergence.
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
      const Eigen::VectorXd pull = o.nullspace_gain * (q_rest - r.q);
      const int rank = static_cast<int>((svd.singularValues().array() > 1e-9).count());
      const Eigen::MatrixXd Vr = svd.matrixV().leftCols(rank);
      dq += pull - Vr * (Vr.transpose() * pull);
    }
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > o.max_step) dq *= o.max_step / biggest;
    r.q += dq;
    if (limits) r.q = r.q.cwiseMax(o.q_min).cwiseMin(o.q_max);
  }
  model.SetState(r.q, zero);
  return r;
}

}  // namespace palpate
