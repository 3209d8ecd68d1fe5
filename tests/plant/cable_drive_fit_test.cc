// FitCableStiffness: the fit reproduces WamConfig's stored stiffnesses and 13.5 mm, and the same deflection measured
// independently through the Simbody plant (WamMultibody) agrees.
#include "plant/cable_drive_fit.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "plant/wam_multibody.h"
#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using State = Eigen::Matrix<double, 28, 1>;

// The fit, and the same deflection measured independently through Simbody: drives locked at the gravity-holding
// angles, 10 N pushing the facet back along its normal, Newton on the link accelerations.
TEST(CableDriveFitTest, FitGivesThirteenAndAHalfMillimetresAtTenNewtons) {
  const WamConfig c = DefaultWamConfig();
  const CableFitResult fit = FitCableStiffness(c, WamPressingPose());
  std::printf("cable fit: s = %.6f 1/rad, deflection %.4f mm, %d iterations; k =", fit.scale, 1e3 * fit.deflection,
              fit.iterations);
  for (double k : fit.stiffness) std::printf(" %.1f", k);
  std::printf(" N m/rad\n");
  EXPECT_NEAR(fit.deflection, 0.0135, 1e-8);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(fit.stiffness[j], c.cable_stiffness[j], 1e-5 * c.cable_stiffness[j]);

  WamMultibody plant(c, WamMultibodyOptions{false, false});
  DhRobotModel model(c);
  const int facet = model.FrameIndex("facet");
  State x;
  Eigen::VectorXd tau(7);
  plant.MakeRestState(WamPressingPose(), x.data(), tau);
  model.SetState(WamPressingPose(), Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X0 = model.CalcFramePose(facet);
  const Eigen::Vector3d n = X0.linear().col(2), F = -10.0 * n;
  auto udot = [&](const Eigen::VectorXd& q) {
    State y = x;
    y.head<7>() = q;
    const Eigen::Isometry3d X_WB = plant.CalcBioTacPose(y.data());
    model.SetState(q, Eigen::VectorXd::Zero(7));
    const Eigen::Vector3d p_BoP = model.CalcFramePose(facet).translation() - X_WB.translation();
    Vector6d F_Bo;
    F_Bo << p_BoP.cross(F), F;
    State ydot;
    plant.CalcDerivatives(y.data(), tau, F_Bo, ydot.data());
    return Eigen::VectorXd(ydot.segment<7>(7));
  };
  Eigen::VectorXd q = WamPressingPose();
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd r = udot(q);
    if (r.norm() < 1e-10) break;
    Eigen::MatrixXd D(7, 7);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += 1e-7;
      qm[j] -= 1e-7;
      D.col(j) = (udot(qp) - udot(qm)) / 2e-7;
    }
    q -= D.lu().solve(r);
  }
  model.SetState(q, Eigen::VectorXd::Zero(7));
  const double deflection = -(model.CalcFramePose(facet).translation() - X0.translation()).dot(n);
  std::printf("deflection through Simbody with the drives locked: %.4f mm\n", 1e3 * deflection);
  EXPECT_NEAR(deflection, 0.0135, 1e-6);
}

TEST(CableDriveFitTest, DeflectionScalesInverselyWithStiffness) {
  WamConfig c = DefaultWamConfig();
  const double d1 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 10.0);
  for (double& k : c.cable_stiffness) k *= 2.0;
  const double d2 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 10.0);
  // Not exactly 1/2: gravity's stiffness and the force's geometric stiffness do not scale with k.
  EXPECT_NEAR(d2 / d1, 0.5, 0.05);
  EXPECT_NEAR(d1, 0.0135, 1e-7);
}

}  // namespace
}  // namespace palpate
