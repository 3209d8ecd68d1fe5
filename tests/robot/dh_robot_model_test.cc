// DhRobotModel against Orocos KDL built here from the same WAM parameters (the tool bodies as KDL fixed segments,
// so the lumping into link 7 is checked too), the allocation-free claim, and the gravity model against libbarrett's
// calibration.
#include "systems/robot/dh_robot_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

KDL::RigidBodyInertia ToKdl(const RigidBodyParameters& b) {
  const Eigen::Matrix3d& I = b.I_com;
  return KDL::RigidBodyInertia(b.mass, KDL::Vector(b.p_com.x(), b.p_com.y(), b.p_com.z()),
                               KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

// The arm's 7 revolute segments (Frame::DH(a, alpha, d, 0) after the RotZ joint), then the tool bodies welded to
// link 7 as fixed segments carrying their own inertia, and optionally a massless fixed segment ending at X_7F.
KDL::Chain MakeKdlChain(const WamConfig& c, const Eigen::Isometry3d* X_7F) {
  KDL::Chain chain;
  for (int j = 0; j < 7; ++j) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(c.dh[j].a, c.dh[j].alpha, c.dh[j].d, 0),
                                  ToKdl(c.links[j])));
  }
  Eigen::Isometry3d X_7prev = Eigen::Isometry3d::Identity();
  for (const auto& b : WamToolBodies(c)) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(X_7prev.inverse() * b.X_LB), ToKdl(b.inertia)));
    X_7prev = b.X_LB;
  }
  if (X_7F) chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(X_7prev.inverse() * *X_7F)));
  return chain;
}

Eigen::VectorXd RandomQ(std::mt19937& rng, const WamConfig& c) {
  Eigen::VectorXd q(7);
  for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(rng);
  return q;
}

TEST(DhRobotModelTest, AgreesWithKdlAt100RandomConfigurations) {
  const WamConfig c = DefaultWamConfig();
  DhRobotModel model(c);
  std::vector<std::string> frames = {"link1", "link4", "link7", "hand", "finger_tip", "biotac", "facet"};
  std::vector<KDL::Chain> chains;
  const auto tool = WamToolFrames(c);
  for (const auto& name : frames) {
    Eigen::Isometry3d X_7F = Eigen::Isometry3d::Identity();
    for (const auto& f : tool)
      if (f.name == name) X_7F = f.X_LF;
    if (name == "link1" || name == "link4") {
      KDL::Chain arm;
      const int n = name == "link1" ? 1 : 4;
      for (int j = 0; j < n; ++j)
        arm.addSegment(
            KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(c.dh[j].a, c.dh[j].alpha, c.dh[j].d, 0)));
      chains.push_back(arm);
    } else {
      chains.push_back(MakeKdlChain(c, &X_7F));
    }
  }
  const KDL::Chain dyn_chain = MakeKdlChain(c, nullptr);
  KDL::ChainDynParam dyn(dyn_chain, KDL::Vector(0, 0, -c.gravity));

  std::mt19937 rng(4);
  double err_fk = 0, err_J = 0, err_M = 0, err_g = 0, err_h = 0;
  Eigen::MatrixXd J(6, 7), M(7, 7);
  Eigen::VectorXd g(7), h(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = RandomQ(rng, c);
    Eigen::VectorXd v(7);
    for (int j = 0; j < 7; ++j) v[j] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    model.SetState(q, v);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const KDL::Chain& chain = chains[k];
      KDL::JntArray qk(chain.getNrOfJoints());
      for (unsigned j = 0; j < chain.getNrOfJoints(); ++j) qk(j) = q[j];
      KDL::Frame F;
      KDL::ChainFkSolverPos_recursive(chain).JntToCart(qk, F);
      KDL::Jacobian Jk(chain.getNrOfJoints());
      KDL::ChainJntToJacSolver(chain).JntToJac(qk, Jk);
      const int frame = model.FrameIndex(frames[k]);
      ASSERT_GE(frame, 0) << frames[k];
      const Eigen::Isometry3d X = model.CalcFramePose(frame);
      for (int r = 0; r < 3; ++r) {
        err_fk = std::max(err_fk, std::abs(X.translation()[r] - F.p(r)));
        for (int s = 0; s < 3; ++s) err_fk = std::max(err_fk, std::abs(X.linear()(r, s) - F.M(r, s)));
      }
      model.CalcFrameJacobian(frame, J);
      for (int j = 0; j < 7; ++j) {
        for (int r = 0; r < 3; ++r) {
          const double lin = j < static_cast<int>(chain.getNrOfJoints()) ? Jk(r, j) : 0.0;
          const double ang = j < static_cast<int>(chain.getNrOfJoints()) ? Jk(r + 3, j) : 0.0;
          err_J = std::max(err_J, std::abs(J(r, j) - ang));  // ours [angular; linear], KDL [linear; angular]
          err_J = std::max(err_J, std::abs(J(r + 3, j) - lin));
        }
      }
    }
    KDL::JntArray qk(7), vk(7), gk(7), ck(7);
    for (int j = 0; j < 7; ++j) {
      qk(j) = q[j];
      vk(j) = v[j];
    }
    KDL::JntSpaceInertiaMatrix Mk(7);
    dyn.JntToMass(qk, Mk);
    dyn.JntToGravity(qk, gk);
    dyn.JntToCoriolis(qk, vk, ck);
    model.CalcMassMatrix(M);
    model.CalcGravityTorques(g);
    model.CalcBiasTorques(h);
    err_M = std::max(err_M, (M - Mk.data).cwiseAbs().maxCoeff());
    err_g = std::max(err_g, (g - gk.data).cwiseAbs().maxCoeff());
    err_h = std::max(err_h, (h - (ck.data + gk.data)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(err_fk, 1e-9);
  EXPECT_LT(err_J, 1e-9);
  EXPECT_LT(err_M, 1e-9);
  EXPECT_LT(err_g, 1e-9);
  EXPECT_LT(err_h, 1e-9);
  std::printf("max |DhRobotModel - KDL|: FK %.2e  J %.2e  M %.2e  g %.2e  h %.2e\n", err_fk, err_J, err_M, err_g,
              err_h);
}

TEST(DhRobotModelTest, BiasAccelerationMatchesFiniteDifferenceOfJacobian) {
  const WamConfig c = DefaultWamConfig();
  DhRobotModel model(c);
  std::mt19937 rng(7);
  const int facet = model.FrameIndex("facet");
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomQ(rng, c);
    Eigen::VectorXd v(7);
    for (int j = 0; j < 7; ++j) v[j] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
    // d/dt (J v) at vdot = 0, by central differences along q(t) = q + t v.
    const double dt = 1e-6;
    Eigen::MatrixXd Jp(6, 7), Jm(6, 7);
    model.SetState(q + dt * v, v);
    model.CalcFrameJacobian(facet, Jp);
    model.SetState(q - dt * v, v);
    model.CalcFrameJacobian(facet, Jm);
    const Eigen::VectorXd fd = (Jp - Jm) * v / (2 * dt);
    model.SetState(q, v);
    Eigen::VectorXd a(6);
    model.CalcFrameBiasAcceleration(facet, a);
    // The classical acceleration of a point includes w x v_F, which the time derivative of J v already holds.
    EXPECT_LT((a - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "trial " << trial;
  }
}

TEST(DhRobotModelTest, InverseDynamicsIsMassMatrixTimesAccelerationPlusBias) {
  const WamConfig c = DefaultWamConfig();
  DhRobotModel model(c, DhRobotModelOptions{true});
  std::mt19937 rng(11);
  const Eigen::VectorXd q = RandomQ(rng, c), v = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  const Eigen::VectorXd vdot = Eigen::VectorXd::LinSpaced(7, 2.0, -3.0);
  model.SetState(q, v);
  Eigen::MatrixXd M(7, 7);
  Eigen::VectorXd h(7), tau(7);
  model.CalcMassMatrix(M);
  model.CalcBiasTorques(h);
  model.CalcInverseDynamics(vdot, tau);
  EXPECT_LT((tau - (M * vdot + h)).norm(), 1e-10);
  DhRobotModel rigid(c);
  rigid.SetState(q, v);
  Eigen::MatrixXd M0(7, 7);
  rigid.CalcMassMatrix(M0);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(M(j, j) - M0(j, j), c.reflected_inertia[j], 1e-12);
}

TEST(DhRobotModelTest, QueriesAllocateNothing) {
  DhRobotModel model(DefaultWamConfig());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3), v = Eigen::VectorXd::Constant(7, -0.2);
  Eigen::MatrixXd J(6, 7), M(7, 7);
  Eigen::VectorXd a(6), h(7), g(7), tau(7);
  const int facet = model.FrameIndex("facet");
  palpate::test::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    q[0] += 0.01;
    model.SetState(q, v);
    const Eigen::Isometry3d X = model.CalcFramePose(facet);
    model.CalcFrameJacobian(facet, J);
    model.CalcFrameBiasAcceleration(facet, a);
    model.CalcMassMatrix(M);
    model.CalcBiasTorques(h);
    model.CalcGravityTorques(g);
    model.CalcInverseDynamics(g, tau);  // any acceleration vector
    EXPECT_GT(X.translation().norm(), 0.0);
  }
  EXPECT_EQ(counter.count(), 0);
}

// libbarrett's calibrated gravity model (wam7_control_libbarrett.csv "gravity compensation", src/cdlbt/calgrav.c):
// t_j = g_j x mu_j + R_(j+1 -> j) t_(j+1), tau_j = z-component of R_(j -> j-1) t_j (bt_calgrav_eval), g_j gravity in DH frame j, mu_j from
// wam7_gravity_mus.csv set libbarrett_wam7w_gravitycal (kg m).
TEST(DhRobotModelTest, BareArmGravityAgainstLibbarrettCalibration) {
  WamConfig c = DefaultWamConfig();
  c.include_hand = false;
  DhRobotModel model(c);
  Eigen::VectorXd q(7);
  q << 0, -M_PI / 2, 0, M_PI / 2, 0, 0, 0;
  model.SetState(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd g(7);
  model.CalcGravityTorques(g);

  const double mu[7][3] = {
      {-0.4619813284, -8.777142616e-19, -0.0001650712715},  {0.09324682625, -0.1429915845, 2.3827622},
      {0.09102604107, 0.1774000857, 0.1094180014},          {-0.1263857613, -0.05701896802, 0.5415280943},
      {0.002226522425, 0.01362529161, -0.00101195702},      {-0.0008998072939, -0.00499246526, 0.02592270061},
      {-3.960032732e-05, -7.543236065e-05, 1.303052607e-05}};
  std::vector<Eigen::Matrix3d> R(8);
  R[0] = Eigen::Matrix3d::Identity();
  for (int j = 0; j < 7; ++j) R[j + 1] = model.CalcFramePose(j + 1).linear();
  Eigen::VectorXd tau_cal(7);
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (int j = 6; j >= 0; --j) {
    const Eigen::Matrix3d& R_Wj = R[j + 1];
    const Eigen::Vector3d g_j = R_Wj.transpose() * Eigen::Vector3d(0, 0, -c.gravity);
    const Eigen::Matrix3d R_next_to_j =
        (j < 6) ? Eigen::Matrix3d(R_Wj.transpose() * R[j + 2]) : Eigen::Matrix3d::Identity();
    t = g_j.cross(Eigen::Vector3d(mu[j][0], mu[j][1], mu[j][2])) + R_next_to_j * t;
    tau_cal[j] = (R[j].transpose() * R_Wj * t).z();  // moved into the previous frame: about joint j's axis
  }
  std::printf("bare-arm gravity torques at q = (0, -pi/2, 0, pi/2, 0, 0, 0):\n");
  std::printf("  model:      %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f\n", g[0], g[1], g[2], g[3], g[4], g[5], g[6]);
  std::printf("  calibrated: %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f\n", tau_cal[0], tau_cal[1], tau_cal[2],
              tau_cal[3], tau_cal[4], tau_cal[5], tau_cal[6]);
  EXPECT_NEAR(g[1], 24.10, 0.01);
  EXPECT_NEAR(tau_cal[1], 22.85, 0.01);
  EXPECT_NEAR(g[2], tau_cal[2], 0.7);
  EXPECT_NEAR(g[3], tau_cal[3], 0.7);
}

}  // namespace
}  // namespace palpate
