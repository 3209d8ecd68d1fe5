// ArticulatedBodyDynamics against Simbody, the model it is compiled from, at random states: mass matrix, bias
// forces, forward dynamics (both schemes), frame poses, velocities and Jacobians, energies; and no heap allocation
// per evaluation.
#include "plant/articulated_body_dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "plant/wam_simbody_model.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using Vector6d = ArticulatedBodyDynamics::Vector6d;

// |a - b| / max(|b|, floor): the relative difference of two arrays, the floor keeping entries that are zero by
// structure from dividing by zero.
template <typename A, typename B>
double RelativeDifference(const A& a, const B& b, double floor = 1e-12) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

struct Sample {
  Eigen::VectorXd q, u, tau;
  Vector6d F;
};

Sample RandomSample(const WamConfig& c, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Sample s{Eigen::VectorXd(7), Eigen::VectorXd(7), Eigen::VectorXd(7), Vector6d()};
  for (int j = 0; j < 7; ++j) {
    s.q[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(*rng);
    s.u[j] = 2.0 * unit(*rng);
    s.tau[j] = 10.0 * unit(*rng);
  }
  for (int k = 0; k < 6; ++k) s.F[k] = 5.0 * unit(*rng);
  return s;
}

class ArticulatedBodyDynamicsTest : public ::testing::TestWithParam<bool> {};

TEST_P(ArticulatedBodyDynamicsTest, MatchesSimbodyAtRandomStates) {
  WamConfig c = DefaultWamConfig();
  c.include_hand = GetParam();
  WamSimbodyModel model(c);
  ArticulatedBodyDynamics abd(model);
  ASSERT_EQ(abd.num_dofs(), 7);
  EXPECT_NEAR(abd.gravity().z(), -c.gravity, 1e-15);
  // The model's applied-force channel acts on the BioTac body; the bare arm has none (frame -1: no force).
  const int force_frame = c.include_hand ? abd.FrameIndex("biotac") : -1;
  if (force_frame >= 0) { ASSERT_EQ(model.frames()[static_cast<std::size_t>(force_frame)].X_BF.p().norm(), 0.0); }

  std::mt19937 rng(11);
  double worst_M = 0, worst_h = 0, worst_aba = 0, worst_crb = 0, worst_pose = 0, worst_J = 0, worst_V = 0,
         worst_energy = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Sample s = RandomSample(c, &rng);
    if (force_frame < 0) s.F.setZero();
    SimTK::State& state = model.state();
    for (int j = 0; j < 7; ++j) {
      state.updQ()[j] = s.q[j];
      state.updU()[j] = s.u[j];
    }
    for (int j = 0; j < 7; ++j) model.applied_forces().mobility[j] = s.tau[j];
    model.applied_forces().biotac =
        SimTK::SpatialVec(SimTK::Vec3(s.F[0], s.F[1], s.F[2]), SimTK::Vec3(s.F[3], s.F[4], s.F[5]));
    model.system().realize(state, SimTK::Stage::Acceleration);
    abd.SetState(s.q.data(), s.u.data());

    // Mass matrix.
    SimTK::Matrix M_sb;
    model.matter().calcM(state, M_sb);
    ArticulatedBodyDynamics::MatrixNd M;
    abd.CalcMassMatrix(&M);
    Eigen::MatrixXd M_ref(7, 7);
    for (int r = 0; r < 7; ++r)
      for (int k = 0; k < 7; ++k) M_ref(r, k) = M_sb(r, k);
    worst_M = std::max(worst_M, RelativeDifference(M, M_ref));

    // Bias forces: Simbody's inverse dynamics at udot = 0 with gravity as the only applied force gives
    // C(q, u) u - J^T F_gravity = C u + g.
    SimTK::Vector_<SimTK::SpatialVec> gravity_forces;
    model.CalcGravityBodyForces(gravity_forces);
    SimTK::Vector residual;
    model.matter().calcResidualForce(state, SimTK::Vector(7, 0.0), gravity_forces, SimTK::Vector(7, 0.0),
                                     SimTK::Vector(), residual);
    ArticulatedBodyDynamics::VectorNd h;
    abd.CalcBiasForces(&h);
    Eigen::VectorXd h_ref(7);
    for (int j = 0; j < 7; ++j) h_ref[j] = residual[j];
    worst_h = std::max(worst_h, RelativeDifference(h, h_ref));

    // Forward dynamics of tau and F on the BioTac body (Simbody: its Custom force channel).
    Eigen::VectorXd udot_ref(7), udot_aba(7), udot_crb(7);
    for (int j = 0; j < 7; ++j) udot_ref[j] = state.getUDot()[j];
    abd.CalcForwardDynamics(s.tau.data(), force_frame, s.F, udot_aba.data());
    abd.CalcForwardDynamicsCrb(s.tau.data(), force_frame, s.F, udot_crb.data());
    worst_aba = std::max(worst_aba, RelativeDifference(udot_aba, udot_ref));
    worst_crb = std::max(worst_crb, RelativeDifference(udot_crb, udot_ref));

    // Every named frame: pose, velocity, Jacobian.
    for (int f = 0; f < abd.num_frames(); ++f) {
      const WamSimbodyModel::Frame& frame = model.frames()[static_cast<std::size_t>(f)];
      ASSERT_EQ(abd.frame_name(f), frame.name);
      const SimTK::MobilizedBody& body = model.matter().getMobilizedBody(frame.body);
      const Eigen::Isometry3d X_ref = ToEigen(body.getBodyTransform(state) * frame.X_BF);
      worst_pose = std::max(worst_pose, RelativeDifference(abd.CalcFramePose(f).matrix(), X_ref.matrix(), 1.0));
      SimTK::RowVector_<SimTK::SpatialVec> J_sb;
      model.matter().calcFrameJacobian(state, frame.body, frame.X_BF.p(), J_sb);
      Eigen::Matrix<double, 6, 7> J_ref;
      for (int j = 0; j < 7; ++j)
        for (int k = 0; k < 3; ++k) {
          J_ref(k, j) = J_sb[j][0][k];
          J_ref(3 + k, j) = J_sb[j][1][k];
        }
      ArticulatedBodyDynamics::Matrix6Nd J;
      abd.CalcFrameJacobian(f, &J);
      if (frame.body != SimTK::GroundIndex) {
        worst_J = std::max(worst_J, RelativeDifference(J, J_ref));
        const SimTK::Vec3 w = body.getBodyAngularVelocity(state);
        const SimTK::Vec3 v = body.findStationVelocityInGround(state, frame.X_BF.p());
        Vector6d V_ref;
        V_ref << w[0], w[1], w[2], v[0], v[1], v[2];
        worst_V = std::max(worst_V, RelativeDifference(abd.CalcFrameVelocity(f), V_ref));
        EXPECT_LT(RelativeDifference(abd.CalcFrameVelocity(f), Eigen::Matrix<double, 6, 1>(J_ref * s.u)), 1e-12);
      } else {
        EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);
      }
    }

    // Energies (Simbody's gravity potential has its zero at W's origin height).
    model.system().realize(state, SimTK::Stage::Dynamics);
    const double ke = model.system().calcKineticEnergy(state), pe = model.system().calcPotentialEnergy(state);
    worst_energy = std::max(worst_energy, std::abs(abd.CalcKineticEnergy() - ke) / std::max(1.0, std::abs(ke)));
    worst_energy =
        std::max(worst_energy, std::abs(abd.CalcGravityPotentialEnergy() - pe) / std::max(1.0, std::abs(pe)));
  }
  std::printf(
      "%s, 50 random states, max relative difference from Simbody: M %.1e, h %.1e, udot(ABA) %.1e, "
      "udot(CRB) %.1e, frame poses %.1e, Jacobians %.1e, frame velocities %.1e, energies %.1e\n",
      c.include_hand ? "arm + hand + BioTac" : "bare arm", worst_M, worst_h, worst_aba, worst_crb, worst_pose, worst_J,
      worst_V, worst_energy);
  EXPECT_LT(worst_M, 1e-9);
  EXPECT_LT(worst_h, 1e-9);
  EXPECT_LT(worst_aba, 1e-9);
  EXPECT_LT(worst_crb, 1e-9);
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_J, 1e-9);
  EXPECT_LT(worst_V, 1e-9);
  EXPECT_LT(worst_energy, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutHand, ArticulatedBodyDynamicsTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? std::string("WithHand") : std::string("BareArm");
                         });

// The tool bodies are welded, so they are folded into link 7: the compiled model must carry their mass. Without
// the hand, link 7 alone; with it, the tool's extra mass shows in the gravity torques.
TEST(ArticulatedBodyDynamicsCompileTest, WeldedToolBodiesAddTheirMass) {
  WamConfig with = DefaultWamConfig(), without = DefaultWamConfig();
  without.include_hand = false;
  WamSimbodyModel model_with(with), model_without(without);
  ArticulatedBodyDynamics abd_with(model_with), abd_without(model_without);
  const Eigen::Matrix<double, 7, 1> q = WamPressingPose(), u = Eigen::Matrix<double, 7, 1>::Zero();
  abd_with.SetState(q.data(), u.data());
  abd_without.SetState(q.data(), u.data());
  ArticulatedBodyDynamics::VectorNd g_with, g_without;
  abd_with.CalcBiasForces(&g_with);
  abd_without.CalcBiasForces(&g_without);
  std::printf("gravity torque on J2 in the pressing pose: %.3f N m with the tool, %.3f N m without\n", g_with[1],
              g_without[1]);
  EXPECT_GT(std::abs(g_with[1] - g_without[1]), 1.0);
  EXPECT_THROW(abd_with.FrameIndex("no_such_frame"), std::invalid_argument);
  try {
    abd_with.FrameIndex("no_such_frame");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("biotac"), std::string::npos) << e.what();
  }
}

TEST(ArticulatedBodyDynamicsAllocationTest, NoHeapAllocationPerEvaluation) {
  WamSimbodyModel model(DefaultWamConfig());
  ArticulatedBodyDynamics abd(model);
  const int frame = abd.FrameIndex("biotac");
  double q[7] = {0.1, 0.5, -0.2, 2.0, 0.3, -0.4, 0.2}, u[7] = {0.1, -0.2, 0.3, 0.1, -0.5, 0.2, 0.7};
  double tau[7] = {1, 2, 3, 4, 5, 6, 7}, udot[7];
  Vector6d F;
  F << 0.1, 0.2, 0.3, 1.0, -2.0, 5.0;
  ArticulatedBodyDynamics::MatrixNd M(7, 7);
  ArticulatedBodyDynamics::VectorNd h(7);
  ArticulatedBodyDynamics::Matrix6Nd J(6, 7);
  double sink = 0.0;
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    q[0] += 1e-3;
    abd.SetState(q, u);
    abd.CalcForwardDynamics(tau, frame, F, udot);
    sink += udot[0];
    abd.CalcForwardDynamicsCrb(tau, frame, F, udot);
    sink += udot[0];
    abd.CalcMassMatrix(&M);
    abd.CalcBiasForces(&h);
    abd.CalcFrameJacobian(frame, &J);
    sink += M(0, 0) + h[0] + J(0, 0) + abd.CalcFramePose(frame).translation().x() + abd.CalcFrameVelocity(frame)[0];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace palpate
