// SimbodyRobotModel (Simbody, tool bodies welded) against DhRobotModel (Eigen, tool bodies lumped into link 7).
#include "plant/simbody_robot_model.h"

#include <random>

#include <gtest/gtest.h>

#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

void CompareAt100RandomStates(const WamConfig& c, unsigned seed) {
  DhRobotModel dh(c);
  SimbodyRobotModel sb(c);
  ASSERT_EQ(dh.num_frames(), sb.num_frames());
  for (int f = 0; f < dh.num_frames(); ++f) ASSERT_EQ(dh.FrameName(f), sb.FrameName(f));
  std::mt19937 rng(seed);
  double e_fk = 0, e_J = 0, e_a = 0, e_M = 0, e_g = 0, e_h = 0;
  Eigen::MatrixXd J1(6, 7), J2(6, 7), M1(7, 7), M2(7, 7);
  Eigen::VectorXd a1(6), a2(6), g1(7), g2(7), h1(7), h2(7);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(7), v(7);
    for (int j = 0; j < 7; ++j) {
      q[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(rng);
      v[j] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    }
    dh.SetState(q, v);
    sb.SetState(q, v);
    for (int f = 0; f < dh.num_frames(); ++f) {
      const Eigen::Isometry3d X1 = dh.CalcFramePose(f), X2 = sb.CalcFramePose(f);
      e_fk = std::max(e_fk, (X1.matrix() - X2.matrix()).cwiseAbs().maxCoeff());
      dh.CalcFrameJacobian(f, J1);
      sb.CalcFrameJacobian(f, J2);
      e_J = std::max(e_J, (J1 - J2).cwiseAbs().maxCoeff());
      dh.CalcFrameBiasAcceleration(f, a1);
      sb.CalcFrameBiasAcceleration(f, a2);
      e_a = std::max(e_a, (a1 - a2).cwiseAbs().maxCoeff());
    }
    dh.CalcMassMatrix(M1);
    sb.CalcMassMatrix(M2);
    dh.CalcGravityTorques(g1);
    sb.CalcGravityTorques(g2);
    dh.CalcBiasTorques(h1);
    sb.CalcBiasTorques(h2);
    e_M = std::max(e_M, (M1 - M2).cwiseAbs().maxCoeff());
    e_g = std::max(e_g, (g1 - g2).cwiseAbs().maxCoeff());
    e_h = std::max(e_h, (h1 - h2).cwiseAbs().maxCoeff());
  }
  std::printf("max |Simbody - DhRobotModel| (include_hand=%d): FK %.2e J %.2e Jdot*v %.2e M %.2e g %.2e h %.2e\n",
              c.include_hand, e_fk, e_J, e_a, e_M, e_g, e_h);
  EXPECT_LT(e_fk, 1e-9);
  EXPECT_LT(e_J, 1e-9);
  EXPECT_LT(e_a, 1e-9);
  EXPECT_LT(e_M, 1e-9);
  EXPECT_LT(e_g, 1e-9);
  EXPECT_LT(e_h, 1e-9);
}

TEST(SimbodyRobotModelTest, AgreesWithDhRobotModelAt100RandomConfigurations) {
  CompareAt100RandomStates(DefaultWamConfig(), 5);
}

TEST(SimbodyRobotModelTest, BareArmAgreesToo) {
  WamConfig c = DefaultWamConfig();
  c.include_hand = false;
  CompareAt100RandomStates(c, 6);
}

}  // namespace
}  // namespace palpate
