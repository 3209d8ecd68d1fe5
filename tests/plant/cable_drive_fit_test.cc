// FitCableStiffness: the linear fit reproduces the default drives. FitCableDrive: the fit reproduces WamConfig's stored cable laws and its two target deflections, and the same
// deflections measured independently through the Simbody plant (WamMultibody) agree.
#include "plant/cable_drive_fit.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "plant/wam_multibody.h"
#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using State = Eigen::Matrix<double, 28, 1>;

// The default (linear) drives' fit: s = kCableLinearScale, DefaultWamConfig's stiffnesses and 13.5 mm at 10 N.
TEST(CableDriveFitTest, LinearFitGivesTheDefaultDrivesAndThirteenAndAHalfMillimetres) {
  const WamConfig c = DefaultWamConfig();
  const CableFitResult fit = FitCableStiffness(c, WamPressingPose());
  std::printf("linear cable fit: s = %.6f 1/rad, deflection %.4f mm, %d iterations\n", fit.scale, 1e3 * fit.deflection,
              fit.iterations);
  EXPECT_NEAR(fit.deflection, 0.0135, 1e-8);
  EXPECT_NEAR(fit.scale, kCableLinearScale, 1e-5 * kCableLinearScale);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(fit.stiffness[j], c.cable_stiffness[j], 1e-5 * c.cable_stiffness[j]);
  // Linear drives: ten times the force is about ten times the deflection (10.65: the geometric stiffness of the force
  // and of gravity soften the arm a little as it yields), where the soft-seat drives give 4.
  const double d1 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 1.0);
  EXPECT_GT(fit.deflection / d1, 10.0);
  EXPECT_LT(fit.deflection / d1, 11.0);
  EXPECT_THROW(FitCableStiffness(c, WamPressingPose(), 10.0, -1.0), std::invalid_argument);
}

// The fit, and the same deflections measured independently through Simbody: drives locked at the gravity-holding
// angles, the force pushing the facet back along its normal, Newton on the link accelerations.
TEST(CableDriveFitTest, FitGivesTheTargetDeflectionsSoftFirstThenStiff) {
  const WamConfig c = WithSoftSeatCableDrives(DefaultWamConfig());
  const CableDriveFitResult fit = FitCableDrive(c, WamPressingPose());
  std::printf("cable fit: s = %.6f 1/rad, b = %.6f, r = %.3f; %.4f mm at %.1f N, %.4f mm at %.1f N; %d iterations\n",
              fit.scale, fit.slack_fraction, kCableSoftRatio, 1e3 * fit.deflection_low, kCableFitForceLow,
              1e3 * fit.deflection_high, kCableFitForceHigh, fit.iterations);
  std::printf("k_hi:");
  for (double k : fit.stiffness) std::printf(" %.2f", k);
  std::printf(" N m/rad\nk_lo:");
  for (double k : fit.soft_stiffness) std::printf(" %.3f", k);
  std::printf(" N m/rad\ntau0:");
  for (double t : fit.slack_torque) std::printf(" %.4f", t);
  std::printf(" N m\nseat:");
  for (double t : fit.seat_torque) std::printf(" %.4f", t);
  std::printf(" N m\n");
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(fit.seat_torque[j], c.cable_seat_torque[j], 1e-3);
  EXPECT_NEAR(fit.deflection_low, kCableFitDeflectionLow, 1e-8);
  EXPECT_NEAR(fit.deflection_high, kCableFitDeflectionHigh, 1e-8);
  EXPECT_NEAR(fit.scale, kCableScale, 1e-5 * kCableScale);
  EXPECT_NEAR(fit.slack_fraction, kCableSlackFraction, 1e-5 * kCableSlackFraction);
  for (int j = 0; j < 7; ++j) {
    EXPECT_NEAR(fit.stiffness[j], c.cable_stiffness[j], 1e-5 * c.cable_stiffness[j]);
    EXPECT_NEAR(fit.soft_stiffness[j], c.cable_soft_stiffness[j], 1e-5 * c.cable_soft_stiffness[j]);
    EXPECT_NEAR(fit.slack_torque[j], c.cable_slack_torque[j], 1e-5 * c.cable_slack_torque[j]);
  }
  // Soft first, then stiff: the facet's compliance over the first newton is several times that over the last five.
  const double d1 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 1.0);
  const double d5 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 5.0);
  const double d10 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 10.0);
  std::printf("locked-drive deflection: %.3f mm at 1 N, %.3f at 5 N, %.3f at 10 N\n", 1e3 * d1, 1e3 * d5, 1e3 * d10);
  EXPECT_GT(d1 / 1.0, 3.0 * (d10 - d5) / 5.0);

  WamMultibody plant(c, WamMultibodyOptions{false, false});
  DhRobotModel model(c);
  const int facet = model.FrameIndex("facet");
  State x;
  Eigen::VectorXd tau(7);
  plant.MakeRestState(WamPressingPose(), x.data(), tau);
  model.SetState(WamPressingPose(), Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X0 = model.CalcFramePose(facet);
  const Eigen::Vector3d n = X0.linear().col(2);
  for (double force : {kCableFitForceLow, kCableFitForceHigh}) {
    const Eigen::Vector3d F = -force * n;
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
    for (int it = 0; it < 60; ++it) {
      const Eigen::VectorXd r = udot(q);
      if (r.norm() < 1e-10) break;
      Eigen::MatrixXd D(7, 7);
      for (int j = 0; j < 7; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += 1e-7;
        qm[j] -= 1e-7;
        D.col(j) = (udot(qp) - udot(qm)) / 2e-7;
      }
      Eigen::VectorXd step = D.lu().solve(r);
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > 0.05) step *= 0.05 / largest;
      q -= step;
    }
    model.SetState(q, Eigen::VectorXd::Zero(7));
    const double deflection = -(model.CalcFramePose(facet).translation() - X0.translation()).dot(n);
    std::printf("deflection through Simbody with the drives locked at %.1f N: %.4f mm\n", force, 1e3 * deflection);
    EXPECT_NEAR(deflection, force == kCableFitForceLow ? kCableFitDeflectionLow : kCableFitDeflectionHigh, 1e-6);
  }
}

// The law's stretch under given torques scales as 1/s (k_hi and 1/d0 both scale with s): doubling s nearly halves the
// deflection. Not exactly: gravity's stiffness and the force's geometric stiffness do not scale with s.
TEST(CableDriveFitTest, DeflectionScalesInverselyWithTheScale) {
  const WamConfig c = WithSoftSeatCableDrives(DefaultWamConfig());
  const double d1 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 10.0);
  const double d2 = CalcLockedDriveFacetDeflection(
      WithCableRules(c, 2.0 * kCableScale, kCableSoftRatio, kCableSlackFraction), WamPressingPose(), 10.0);
  EXPECT_NEAR(d2 / d1, 0.5, 0.05);
  EXPECT_NEAR(d1, kCableFitDeflectionHigh, 1e-7);
}

// A linear drive (r = 1) has no soft zone: the deflection is then proportional to the force.
TEST(CableDriveFitTest, LinearDriveDeflectsInProportion) {
  const WamConfig c =
      WithCableRules(WithSoftSeatCableDrives(DefaultWamConfig()), kCableScale, 1.0, kCableSlackFraction);
  const double d1 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 1.0);
  const double d10 = CalcLockedDriveFacetDeflection(c, WamPressingPose(), 10.0);
  EXPECT_NEAR(d10 / d1, 10.0, 0.6);
}

TEST(CableDriveFitTest, RefusesTargetsItCannotMeet) {
  CableDriveFitTargets t;
  t.deflection_low = t.deflection_high + 1e-3;
  EXPECT_THROW(FitCableDrive(DefaultWamConfig(), WamPressingPose(), t), std::invalid_argument);
  t = CableDriveFitTargets{};
  t.soft_ratio = 1.0;  // a linear drive cannot be softer at first
  t.deflection_low = 0.5 * t.deflection_high;
  EXPECT_THROW(FitCableDrive(DefaultWamConfig(), WamPressingPose(), t), std::runtime_error);
}

}  // namespace
}  // namespace palpate
