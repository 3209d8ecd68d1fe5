// WamMultibody: derivatives against DhRobotModel, the gravity-holding rest state, the drive-mode eigenvalues, and
// energy conservation under palpate's ARKODE integrator. (The cable fit through Simbody: cable_drive_fit_test.cc.)
#include "plant/wam_multibody.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "systems/analysis/integrator.h"
#include "systems/robot/dh_robot_model.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using State = Eigen::Matrix<double, 28, 1>;

TEST(WamMultibodyTest, LinkAndDriveAccelerationsMatchDhRobotModel) {
  const WamConfig c = DefaultWamConfig();
  WamMultibody plant(c);
  DhRobotModel model(c);
  const int biotac = model.FrameIndex("biotac");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    State x;
    for (int j = 0; j < 7; ++j) {
      x[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(rng);
      x[7 + j] = unit(rng);
      x[14 + j] = x[j] + 0.02 * unit(rng);
      x[21 + j] = unit(rng);
    }
    Eigen::VectorXd tau(7);
    for (int j = 0; j < 7; ++j) tau[j] = 5.0 * unit(rng);
    Vector6d F;
    for (int k = 0; k < 6; ++k) F[k] = 3.0 * unit(rng);
    State xdot;
    plant.CalcDerivatives(x.data(), tau, F, xdot.data());

    // Independent: M udot = tau_cable + tau_friction + J_B^T F - h, from DhRobotModel.
    const Eigen::VectorXd q = x.head<7>(), u = x.segment<7>(7);
    model.SetState(q, u);
    Eigen::MatrixXd M(7, 7), J(6, 7);
    Eigen::VectorXd h(7);
    model.CalcMassMatrix(M);
    model.CalcBiasTorques(h);
    model.CalcFrameJacobian(biotac, J);
    Eigen::VectorXd gen = J.transpose() * F - h, rotor(7);
    for (int j = 0; j < 7; ++j) {
      // The law's reference functions (wam_parameters.h), which CalcDerivatives inlines.
      const CableLaw law = CableLawOf(c, j);
      const double stretch = x[14 + j] - x[j];
      const double cable = CableSpringTorque(law, stretch) +
                           2.0 * c.cable_damping_ratio *
                               std::sqrt(CableTangentStiffness(law, stretch) * c.reflected_inertia[j]) *
                               (x[21 + j] - x[7 + j]);
      EXPECT_NEAR(plant.CalcCableTorque(j, stretch, x[21 + j] - x[7 + j]), cable, 1e-12 * (1.0 + std::abs(cable)));
      gen[j] +=
          cable - c.viscous_friction[j] * u[j] - c.coulomb_friction[j] * std::tanh(u[j] / c.coulomb_velocity_scale);
      rotor[j] = (tau[j] - cable) / c.reflected_inertia[j];
    }
    const Eigen::VectorXd udot = M.ldlt().solve(gen);
    worst = std::max(worst, (xdot.segment<7>(7) - udot).cwiseAbs().maxCoeff() / (1.0 + udot.cwiseAbs().maxCoeff()));
    EXPECT_LT((xdot.head<7>() - u).norm(), 1e-15);
    EXPECT_LT((xdot.segment<7>(14) - x.segment<7>(21)).norm(), 1e-15);
    EXPECT_LT((xdot.segment<7>(21) - rotor).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + rotor.cwiseAbs().maxCoeff()));
    // BioTac pose and velocity against the "biotac" frame of the Eigen model.
    const Eigen::Isometry3d X_WB = plant.CalcBioTacPose(x.data());
    EXPECT_LT((X_WB.matrix() - model.CalcFramePose(biotac).matrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((plant.CalcBioTacVelocity(x.data()) - J * u).cwiseAbs().maxCoeff(), 1e-12);
  }
  std::printf("max relative |udot(Simbody) - udot(DhRobotModel)| = %.2e\n", worst);
  EXPECT_LT(worst, 1e-9);
}

// One right-hand side realizes Simbody's state once (CalcBioTacKinematics, then CalcDerivatives at the same x), and
// a controller tick changes only the torque at an unchanged state. Both must give what a fresh WamMultibody gives:
// the accelerations of the new forces, never those cached from the last ones.
TEST(WamMultibodyTest, ReusedRealizationSeesNewForcesAndNewStates) {
  const WamConfig c = DefaultWamConfig();
  WamMultibody reused(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  State x;
  for (int j = 0; j < 7; ++j) {
    x[j] = 0.5 * (c.q_min[j] + c.q_max[j]) + 0.3 * unit(rng);
    x[7 + j] = unit(rng);
    x[14 + j] = x[j] + 0.02 * unit(rng);
    x[21 + j] = unit(rng);
  }
  for (int trial = 0; trial < 6; ++trial) {
    if (trial % 2 == 0) x[3] += 0.01;  // every other trial a new state; in between only the forces change
    Eigen::VectorXd tau(7);
    for (int j = 0; j < 7; ++j) tau[j] = 5.0 * unit(rng);
    Vector6d F;
    for (int k = 0; k < 6; ++k) F[k] = 3.0 * unit(rng);
    Eigen::Isometry3d X_WB;
    Vector6d V_WB;
    reused.CalcBioTacKinematics(x.data(), &X_WB, &V_WB);
    State xdot, xdot_fresh;
    reused.CalcDerivatives(x.data(), tau, F, xdot.data());
    WamMultibody fresh(c);
    fresh.CalcDerivatives(x.data(), tau, F, xdot_fresh.data());
    EXPECT_LT((xdot - xdot_fresh).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    EXPECT_LT((X_WB.matrix() - fresh.CalcBioTacPose(x.data()).matrix()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((V_WB - fresh.CalcBioTacVelocity(x.data())).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(WamMultibodyTest, RestStateHoldsTheArmAgainstGravity) {
  WamMultibody plant(DefaultWamConfig());
  State x, xdot;
  Eigen::VectorXd tau(7);
  plant.MakeRestState(WamPressingPose(), x.data(), tau);
  plant.CalcDerivatives(x.data(), tau, Vector6d::Zero(), xdot.data());
  std::printf("rest state in the pressing pose: max |xdot| = %.2e, cable stretch (theta_m - q):",
              xdot.cwiseAbs().maxCoeff());
  for (int j = 0; j < 7; ++j) std::printf(" %.4f", x[14 + j] - x[j]);
  std::printf(" rad; holding torques");
  for (int j = 0; j < 7; ++j) std::printf(" %.2f", tau[j]);
  std::printf(" N m\n");
  EXPECT_LT(xdot.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(std::abs(tau[1]), 10.0);  // J2 really carries the arm: the check is not trivially zero
}

// The stiffest modes of the linearized plant in the pressing pose, which bound an explicit integrator's step.
TEST(WamMultibodyTest, FastestEigenvalueOfTheDriveModes) {
  for (bool friction : {false, true}) {
    WamMultibody plant(DefaultWamConfig(), WamMultibodyOptions{friction, true});
    State x, xp, xm, fp, fm;
    Eigen::VectorXd tau(7);
    plant.MakeRestState(WamPressingPose(), x.data(), tau);
    Eigen::Matrix<double, 28, 28> A;
    for (int k = 0; k < 28; ++k) {
      xp = x;
      xm = x;
      xp[k] += 1e-7;
      xm[k] -= 1e-7;
      plant.CalcDerivatives(xp.data(), tau, Vector6d::Zero(), fp.data());
      plant.CalcDerivatives(xm.data(), tau, Vector6d::Zero(), fm.data());
      A.col(k) = (fp - fm) / 2e-7;
    }
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::Matrix<double, 28, 28>>(A).eigenvalues();
    int fastest = 0;
    for (int k = 1; k < 28; ++k)
      if (std::abs(ev[k]) > std::abs(ev[fastest])) fastest = k;
    // Under CONSTANT drive torques (no controller) the arm's rest pose is open-loop unstable where gravity's
    // stiffness is negative: a few slow real eigenvalues of a few 1/s may be positive. The fast modes (the drives
    // against the links, |lambda| > 20 1/s) must all be damped.
    double max_real_fast = -1e300, max_real = -1e300;
    for (int k = 0; k < 28; ++k) {
      max_real = std::max(max_real, ev[k].real());
      if (std::abs(ev[k]) > 20.0) max_real_fast = std::max(max_real_fast, ev[k].real());
    }
    std::printf(
        "EIGENVALUE (friction %s): fastest %.1f %+.1fi 1/s (|.| = %.1f); largest real part %.3g (open-loop "
        "gravity), of the modes above 20 1/s %.3g\n",
        friction ? "on" : "off", ev[fastest].real(), ev[fastest].imag(), std::abs(ev[fastest]), max_real,
        max_real_fast);
    EXPECT_LT(max_real_fast, 0.0);
    EXPECT_LT(max_real, 5.0);
    EXPECT_GT(std::abs(ev[fastest]), 100.0);
    EXPECT_LT(std::abs(ev[fastest]), 20000.0);
  }
}

class ConstantTorqueOde : public OdeSystem {
 public:
  ConstantTorqueOde(WamMultibody* plant, const Eigen::VectorXd& tau) : plant_(plant), tau_(tau) {}
  int num_states() const override { return 28; }
  bool CalcDerivatives(double, const double* x, double* xdot) override {
    plant_->CalcDerivatives(x, tau_, Vector6d::Zero(), xdot);
    return std::isfinite(xdot[7]);
  }

 private:
  WamMultibody* plant_;
  Eigen::VectorXd tau_;
};

// Friction and damping off, no contact, constant drive torques (whose work -tau . theta_m is counted as potential):
// the total energy must stay constant while the arm swings about its rest pose.
TEST(WamMultibodyTest, EnergyIsConservedWithoutFrictionAndDamping) {
  WamMultibody plant(DefaultWamConfig(), WamMultibodyOptions{false, false});
  State x;
  Eigen::VectorXd tau(7);
  plant.MakeRestState(WamPressingPose(), x.data(), tau);
  const double u0[7] = {0.6, -0.5, 0.8, 0.7, -1.0, 1.2, 1.5};
  for (int j = 0; j < 7; ++j) x[7 + j] = u0[j];
  auto energy = [&](const State& s) { return plant.CalcTotalEnergy(s.data()) - tau.dot(s.segment<7>(14)); };
  const double E0 = energy(x);
  State x_rest = x;
  x_rest.segment<7>(7).setZero();
  const double ke0 = plant.CalcTotalEnergy(x.data()) - plant.CalcTotalEnergy(x_rest.data());
  ConstantTorqueOde ode(&plant, tau);
  auto integrator = MakeIntegrator("arkode-erk");
  IntegratorSettings settings;
  settings.rtol = 1e-10;
  settings.atol = 1e-12;
  settings.max_steps_per_advance = 10000000;
  integrator->Initialize(&ode, 0.0, x.data(), settings, {});
  double worst = 0.0;
  for (int k = 1; k <= 10; ++k) {
    const AdvanceResult r = integrator->Advance(k * 1.0, k * 1.0);
    ASSERT_EQ(r.status, AdvanceStatus::kReachedTime) << integrator->error_message();
    worst = std::max(worst, std::abs(energy(x) - E0));
  }
  std::printf(
      "energy over 10 s (arkode-erk, rtol 1e-10): E0 = %.6f J, initial kinetic %.4f J, max |E - E0| = "
      "%.3e J = %.2e of |E0|, %.2e of the kinetic energy; %lld steps, %lld rhs\n",
      E0, ke0, worst, worst / std::abs(E0), worst / ke0, static_cast<long long>(integrator->stats().steps),
      static_cast<long long>(integrator->stats().rhs_evals));
  // Relative to the total energy (gravity potential referred to z_W = 0, springs, kinetic, -tau . theta_m), and,
  // stricter, to the kinetic energy that sloshes between the modes.
  EXPECT_LT(worst / std::abs(E0), 1e-6);
  EXPECT_LT(worst / ke0, 1e-5);
}

}  // namespace
}  // namespace palpate

namespace palpate {
namespace {

// The fast recursion in place of Simbody's realization: the same 28 derivatives and BioTac kinematics at random
// states, forces and torques, with and without the hand (whose BioTac "body" is then Ground in both).
TEST(WamMultibodyFastDynamicsTest, FastAndSimbodyDerivativesAgree) {
  for (bool hand : {true, false}) {
    WamConfig c = DefaultWamConfig();
    c.include_hand = hand;
    WamMultibodyOptions fast_options, simbody_options;
    fast_options.dynamics = WamDynamics::kFast;
    simbody_options.dynamics = WamDynamics::kSimbody;  // not the default
    WamMultibody simbody(c, simbody_options), fast(c, fast_options);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    double worst = 0.0, worst_kinematics = 0.0;
    for (int trial = 0; trial < 30; ++trial) {
      Eigen::Matrix<double, 28, 1> x, xdot_s, xdot_f;
      for (int j = 0; j < 7; ++j) {
        x[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(rng);
        x[7 + j] = unit(rng);
        x[14 + j] = x[j] + 0.02 * unit(rng);
        x[21 + j] = unit(rng);
      }
      Eigen::VectorXd tau(7);
      for (int j = 0; j < 7; ++j) tau[j] = 5.0 * unit(rng);
      Eigen::Matrix<double, 6, 1> F;
      for (int k = 0; k < 6; ++k) F[k] = 3.0 * unit(rng);
      simbody.CalcDerivatives(x.data(), tau, F, xdot_s.data());
      fast.CalcDerivatives(x.data(), tau, F, xdot_f.data());
      worst = std::max(worst, (xdot_f - xdot_s).cwiseAbs().maxCoeff() / xdot_s.cwiseAbs().maxCoeff());
      Eigen::Isometry3d X_s, X_f;
      Eigen::Matrix<double, 6, 1> V_s, V_f;
      simbody.CalcBioTacKinematics(x.data(), &X_s, &V_s);
      fast.CalcBioTacKinematics(x.data(), &X_f, &V_f);
      worst_kinematics = std::max(worst_kinematics, (X_f.matrix() - X_s.matrix()).cwiseAbs().maxCoeff());
      worst_kinematics = std::max(worst_kinematics, (V_f - V_s).cwiseAbs().maxCoeff() / (1.0 + V_s.norm()));
      EXPECT_LT((fast.CalcBioTacPose(x.data()).matrix() - X_s.matrix()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((fast.CalcBioTacVelocity(x.data()) - V_s).cwiseAbs().maxCoeff(), 1e-12);
    }
    std::printf("%s: max relative |xdot(fast) - xdot(Simbody)| = %.2e, BioTac pose/velocity %.2e\n",
                hand ? "with hand" : "bare arm", worst, worst_kinematics);
    EXPECT_LT(worst, 1e-9);
    EXPECT_LT(worst_kinematics, 1e-12);
  }
  EXPECT_EQ(ParseWamDynamics("fast", "test"), WamDynamics::kFast);
  EXPECT_EQ(ParseWamDynamics("simbody", "test"), WamDynamics::kSimbody);
  EXPECT_THROW(ParseWamDynamics("mujoco", "test"), std::invalid_argument);
}

// A right-hand side on the fast path allocates nothing, at new states and at a repeated state with new forces.
TEST(WamMultibodyFastDynamicsTest, RightHandSideDoesNotAllocate) {
  WamMultibodyOptions options;
  options.dynamics = WamDynamics::kFast;
  WamMultibody plant(DefaultWamConfig(), options);
  Eigen::Matrix<double, 28, 1> x, xdot;
  Eigen::VectorXd tau(7);
  plant.MakeRestState(WamPressingPose(), x.data(), tau);
  Eigen::Matrix<double, 6, 1> F;
  F << 0.0, 0.01, 0.0, 0.0, 0.0, 10.0;
  Eigen::Isometry3d X_WB;
  Eigen::Matrix<double, 6, 1> V_WB;
  double sink = 0.0;
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    if (k % 2 == 0) x[7 + k % 7] += 1e-3;
    F[5] += 0.01;
    plant.CalcBioTacKinematics(x.data(), &X_WB, &V_WB);
    plant.CalcDerivatives(x.data(), tau, F, xdot.data());
    sink += xdot[7] + X_WB.translation().x() + V_WB[0];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace palpate
