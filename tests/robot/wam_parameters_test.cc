// The WAM/BH8-280/BioTac parameters: sign convention of the inertia tensors, masses, and the tool frames.
#include "systems/robot/wam_parameters.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

namespace palpate {
namespace {

const Eigen::Vector3d kE7(4.763e-3, 0, -2.33e-3), kE8(3.031e-3, -1.95e-3, -3.33e-3), kE9(3.031e-3, 1.95e-3, -3.33e-3),
    kE10(1.299e-3, 0, -4.33e-3);  // electrodes.csv rows 7-10 (mm -> m), frame B

TEST(WamParametersTest, InertiaTensorsArePhysicalAndSignCorrected) {
  const WamConfig c = DefaultWamConfig();
  for (int i = 0; i < 7; ++i) {
    const Eigen::Matrix3d& I = c.links[i].I_com;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 0.0) << "link " << i + 1;
    EXPECT_LE(ev.maxCoeff(), ev.sum() - ev.maxCoeff() + 1e-12) << "triangle inequality, link " << i + 1;
  }
  // libbarrett prints link 1's Ixy = -0.00213041 (SolidWorks sign); the tensor element is +0.00213041.
  EXPECT_DOUBLE_EQ(c.links[0].I_com(0, 1), 0.00213041);
  EXPECT_DOUBLE_EQ(c.links[3].I_com(0, 2), 0.00135557);
}

TEST(WamParametersTest, HandFingerAndBioTacMasses) {
  const WamConfig c = DefaultWamConfig();
  double tool = 0.0;
  for (const auto& b : WamToolBodies(c)) tool += b.inertia.mass;
  EXPECT_NEAR(tool, 1.201 + c.biotac.mass, 1e-9);  // 0.664 base + 3 x 0.179 fingers + the BioTac
  EXPECT_NEAR(c.palm.mass, 1.201 - c.finger.inner_link_mass - c.finger.distal_link_mass, 1e-12);
  WamConfig bare = c;
  bare.include_hand = false;
  EXPECT_TRUE(WamToolBodies(bare).empty());
  EXPECT_TRUE(WamToolFrames(bare).empty());
}

TEST(WamParametersTest, FacetFrameSitsOnTheFacetElectrodes) {
  const WamConfig c = DefaultWamConfig();
  const Eigen::Isometry3d X_BP = FacetInBioTac(c);
  EXPECT_LT((X_BP.linear().transpose() * X_BP.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(X_BP.linear().determinant(), 1.0, 1e-15);
  EXPECT_LT((X_BP.translation() - 0.25 * (kE7 + kE8 + kE9 + kE10)).norm(), 1e-6);
  const Eigen::Vector3d z = X_BP.linear().col(2), y = X_BP.linear().col(1), x = X_BP.linear().col(0);
  for (const auto& e : {kE7, kE8, kE9, kE10}) EXPECT_NEAR((e - X_BP.translation()).dot(z), 0.0, 2e-6);
  EXPECT_GT((kE7 - kE10).dot(y), 3.9e-3);  // y_P from E10 toward E7
  EXPECT_GT((kE9 - kE8).dot(x), 3.8e-3);   // x_P from E8 toward E9
}

TEST(WamParametersTest, BioTacContinuesTheDistalLinkWithThePadOnTheGraspSide) {
  const WamConfig c = DefaultWamConfig();
  const Eigen::Isometry3d X_DB = BioTacInDistal(c);
  EXPECT_LT((X_DB.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-15);  // +x_B along the link
  EXPECT_LT((X_DB.linear().col(2) + Eigen::Vector3d::UnitY()).norm(), 1e-15);  // pad (-z_B) toward +y_D
  EXPECT_NEAR(X_DB.translation().x(), c.finger.A3 + c.biotac.offset_along_link, 1e-15);
  // The fingertip tip-frame offset D3 points to the same (pad) side.
  EXPECT_GT(FingerTipInDistal(c.finger).translation().y(), 0.0);
}

// The cable law (CableSpringTorque): soft (k_lo) about its seat, stiff (k_hi) away from it, its inverse, its slope
// and its energy consistent with each other, on the soft-seat wrist (J6) and shoulder (J2) drives.
TEST(WamParametersTest, CableLawIsSoftAboutItsSeatAndStiffAway) {
  const WamConfig c = WithSoftSeatCableDrives(DefaultWamConfig());
  for (int j : {1, 5}) {
    const CableLaw law = CableLawOf(c, j);
    const double d_s = CableStretchForTorque(law, law.seat);
    EXPECT_NEAR(CableSpringTorque(law, d_s), law.seat, 1e-12 * (1.0 + std::abs(law.seat)));
    EXPECT_NEAR(CableTangentStiffness(law, d_s), law.k_lo, 1e-9 * law.k_lo);
    const double far = d_s + 50.0 * law.slack_torque / law.k_lo;
    EXPECT_NEAR(CableTangentStiffness(law, far), law.k_hi, 1e-6 * law.k_hi);
    EXPECT_NEAR(CableTangentStiffness(law, 2.0 * d_s - far), law.k_hi, 1e-6 * law.k_hi);
    for (double x : {-3.0, -1.0, -0.3, 0.0, 0.2, 0.7, 1.5, 4.0}) {
      const double d = d_s + x * law.slack_torque / law.k_lo;
      const double tau = CableSpringTorque(law, d);
      EXPECT_NEAR(CableStretchForTorque(law, tau), d, 1e-12 * (std::abs(d) + 1e-3));
      const double h = 1e-4 * law.slack_torque / law.k_lo;
      const double slope = (CableSpringTorque(law, d + h) - CableSpringTorque(law, d - h)) / (2 * h);
      EXPECT_NEAR(slope, CableTangentStiffness(law, d), 1e-6 * law.k_hi);
      EXPECT_GE(slope, law.k_lo * (1 - 1e-9));
      EXPECT_LE(slope, law.k_hi * (1 + 1e-9));
      const double force = (CableSpringEnergy(law, d + h) - CableSpringEnergy(law, d - h)) / (2 * h);
      EXPECT_NEAR(force, tau, 1e-6 * (std::abs(tau) + law.slack_torque)) << "joint " << j + 1 << " at " << x;
    }
    EXPECT_NEAR(CableSpringEnergy(law, 0.0), 0.0, 1e-15);
  }
  // A linear drive: k_lo = k_hi, or no slack.
  CableLaw linear{100.0, 100.0, 0.5, 3.0};
  EXPECT_DOUBLE_EQ(CableSpringTorque(linear, 0.02), 2.0);
  linear = CableLaw{100.0, 10.0, 0.0, 3.0};
  EXPECT_DOUBLE_EQ(CableSpringTorque(linear, 0.02), 2.0);
  EXPECT_DOUBLE_EQ(CableSpringEnergy(linear, 0.02), 0.02);
  WamConfig bad = c;
  bad.cable_soft_stiffness[3] = 2.0 * bad.cable_stiffness[3];
  EXPECT_THROW(CheckCableLaws(bad, "test"), std::invalid_argument);
  bad = c;
  bad.cable_slack_torque[4] = -1.0;
  EXPECT_THROW(CheckCableLaws(bad, "test"), std::invalid_argument);
}

// The default drives are the linear springs k = kCableLinearScale tau_cont^2: the law gives k d exactly, its damping
// slope is k, and WithSoftSeatCableDrives changes only the four cable fields.
TEST(WamParametersTest, DefaultCableDrivesAreLinearAndSoftSeatIsAnOption) {
  const WamConfig c = DefaultWamConfig();
  const WamConfig soft = WithSoftSeatCableDrives(c);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(c.cable_stiffness[j], 0.663115 * CableStiffnessRule(c.continuous_torque[j]));
    EXPECT_EQ(c.cable_soft_stiffness[j], c.cable_stiffness[j]);
    EXPECT_EQ(c.cable_slack_torque[j], 0.0);
    EXPECT_EQ(c.cable_seat_torque[j], 0.0);
    const CableLaw law = CableLawOf(c, j);
    for (double d : {-0.03, -1e-4, 0.0, 2e-5, 0.01}) {
      EXPECT_EQ(CableSpringTorque(law, d), c.cable_stiffness[j] * d);
      EXPECT_EQ(CableTangentStiffness(law, d), c.cable_stiffness[j]);
      EXPECT_EQ(CableStretchForTorque(law, c.cable_stiffness[j] * d), c.cable_stiffness[j] * d / c.cable_stiffness[j]);
    }
    EXPECT_EQ(soft.cable_stiffness[j], kCableScale * CableStiffnessRule(c.continuous_torque[j]));
    EXPECT_EQ(soft.cable_soft_stiffness[j], kCableSoftRatio * soft.cable_stiffness[j]);
    EXPECT_EQ(soft.cable_slack_torque[j], kCableSlackFraction * c.continuous_torque[j]);
    EXPECT_EQ(soft.cable_seat_torque[j], kCableSeatTorque[j]);
    EXPECT_LT(soft.cable_soft_stiffness[j], soft.cable_stiffness[j]);
    EXPECT_EQ(soft.reflected_inertia[j], c.reflected_inertia[j]);
    EXPECT_EQ(soft.kp[j], c.kp[j]);
  }
  EXPECT_EQ(soft.cable_damping_ratio, c.cable_damping_ratio);
}

}  // namespace
}  // namespace palpate
