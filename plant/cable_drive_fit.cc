#include "plant/cable_drive_fit.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

// Link-side static residual with the drives locked at theta: k (theta - q) - g(q) + J_P(q)^T [0; F].
Eigen::VectorXd Residual(DhRobotModel& model, int facet, const Eigen::VectorXd& k, const Eigen::VectorXd& theta,
                         const Eigen::VectorXd& q, const Eigen::Vector3d& F) {
  model.SetState(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd g(7);
  model.CalcGravityTorques(g);
  Eigen::MatrixXd J(6, 7);
  model.CalcFrameJacobian(facet, J);
  return k.cwiseProduct(theta - q) - g + J.bottomRows<3>().transpose() * F;
}

}  // namespace

double CalcLockedDriveFacetDeflection(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q0,
                                      double force) {
  DhRobotModel model(config);
  const int facet = model.FrameIndex("facet");
  if (facet < 0) {
    throw std::invalid_argument(
        "CalcLockedDriveFacetDeflection (plant/cable_drive_fit.cc): the config has no "
        "facet frame (include_hand is false)");
  }
  const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(config.cable_stiffness.data(), 7);
  model.SetState(q0, Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X0 = model.CalcFramePose(facet);
  const Eigen::Vector3d n = X0.linear().col(2);  // outward facet normal z_P
  Eigen::VectorXd g0(7);
  model.CalcGravityTorques(g0);
  const Eigen::VectorXd theta = q0 + g0.cwiseQuotient(k);  // the drives hold the arm at q0
  const Eigen::Vector3d F = -force * n;
  Eigen::VectorXd q = q0;
  for (int it = 0; it < 50; ++it) {
    const Eigen::VectorXd r = Residual(model, facet, k, theta, q, F);
    if (r.norm() < 1e-11) break;
    Eigen::MatrixXd D(7, 7);
    const double h = 1e-7;
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      D.col(j) = (Residual(model, facet, k, theta, qp, F) - Residual(model, facet, k, theta, qm, F)) / (2 * h);
    }
    q -= D.lu().solve(r);
  }
  model.SetState(q, Eigen::VectorXd::Zero(7));
  return -(model.CalcFramePose(facet).translation() - X0.translation()).dot(n);
}

CableFitResult FitCableStiffness(const WamConfig& config, const Eigen::Ref<const Eigen::VectorXd>& q_press,
                                 double force, double target) {
  if (!(target > 0.0) || !(force > 0.0)) {
    throw std::invalid_argument("FitCableStiffness: force and target deflection must be > 0");
  }
  WamConfig c = config;
  CableFitResult result;
  double s = 1.0;
  for (result.iterations = 1; result.iterations <= 50; ++result.iterations) {
    for (int j = 0; j < 7; ++j) c.cable_stiffness[j] = s * CableStiffnessRule(c.continuous_torque[j]);
    const double d = CalcLockedDriveFacetDeflection(c, q_press, force);
    if (!(d > 0.0)) {
      throw std::runtime_error("FitCableStiffness: the facet does not yield under the force (deflection " +
                               std::to_string(d) + " m at s = " + std::to_string(s) + "); check the pose");
    }
    result.scale = s;
    result.deflection = d;
    if (std::abs(d - target) < 1e-9 * target) break;
    s *= d / target;  // deflection ~ 1/s: a fixed point that converges in a few steps
  }
  if (std::abs(result.deflection - target) > 1e-6 * target) {
    throw std::runtime_error("FitCableStiffness: no convergence (deflection " + std::to_string(result.deflection) +
                             " m, target " + std::to_string(target) + " m)");
  }
  for (int j = 0; j < 7; ++j) result.stiffness[j] = result.scale * CableStiffnessRule(c.continuous_torque[j]);
  return result;
}

}  // namespace palpate
