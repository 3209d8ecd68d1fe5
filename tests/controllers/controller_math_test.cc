#include "systems/controllers/controller_math.h"

#include <cmath>

#include <gtest/gtest.h>

namespace palpate {
namespace {

Eigen::Quaterniond Q(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

TEST(QuaternionError, KnownRotations) {
  // Current Rz(0.4), desired identity: e_o = vec(q q_d^*) = sin(0.2) z.
  Eigen::Vector3d e = QuaternionError(Q(0.4, Eigen::Vector3d::UnitZ()), Eigen::Quaterniond::Identity());
  EXPECT_NEAR(e.x(), 0, 1e-15);
  EXPECT_NEAR(e.y(), 0, 1e-15);
  EXPECT_NEAR(e.z(), std::sin(0.2), 1e-15);
  // Current identity, desired Rx(0.3): e_o = -sin(0.15) x, so omega = -K_o e_o turns about +x toward it.
  e = QuaternionError(Eigen::Quaterniond::Identity(), Q(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(e.x(), -std::sin(0.15), 1e-15);
  EXPECT_NEAR(e.norm(), std::sin(0.15), 1e-15);
  // General rotations: sin(theta/2) times the axis (in W) of R R_d^T.
  const Eigen::Quaterniond q = Q(1.1, Eigen::Vector3d(1, -2, 0.5)), q_d = Q(-0.7, Eigen::Vector3d(0.3, 1, 1));
  const Eigen::AngleAxisd rel(q * q_d.conjugate());
  e = QuaternionError(q, q_d);
  const Eigen::Vector3d expected = std::sin(rel.angle() / 2) * rel.axis();
  EXPECT_NEAR((e - expected).norm(), 0, 1e-14) << e.transpose() << " vs " << expected.transpose();
  // Equation 2 written out with the paper's skew matrix.
  Eigen::Matrix3d S;
  S << 0, -q_d.z(), q_d.y(), q_d.z(), 0, -q_d.x(), -q_d.y(), q_d.x(), 0;
  const Eigen::Vector3d paper = q_d.w() * q.vec() - q.w() * q_d.vec() + S * q.vec();
  EXPECT_NEAR((e - paper).norm(), 0, 1e-15);
}

TEST(QuaternionError, SignAmbiguity) {
  const Eigen::Quaterniond q = Q(0.5, Eigen::Vector3d(0, 1, 1)), q_d = Q(0.2, Eigen::Vector3d(1, 0, 0));
  Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  Eigen::Quaterniond minus_qd(-q_d.w(), -q_d.x(), -q_d.y(), -q_d.z());
  const Eigen::Vector3d e = QuaternionError(q, q_d);
  EXPECT_GT(e.norm(), 0.1);
  EXPECT_NEAR((QuaternionError(minus_q, q_d) - e).norm(), 0, 1e-15);
  EXPECT_NEAR((QuaternionError(q, minus_qd) - e).norm(), 0, 1e-15);
  EXPECT_NEAR((QuaternionError(minus_q, minus_qd) - e).norm(), 0, 1e-15);
  // The bare formula flips with one sign: the short-way handling is what keeps the error the same.
  const Eigen::Vector3d raw = q_d.w() * minus_q.vec() - minus_q.w() * q_d.vec() + q_d.vec().cross(minus_q.vec());
  EXPECT_NEAR((raw + e).norm(), 0, 1e-15);
  // Across +-pi: current Rz(170 deg), desired Rz(-170 deg) are 20 deg apart; the error must turn the short way
  // (omega_z = -K e_z > 0: from 170 deg up through 180 deg).
  const Eigen::Vector3d e2 =
      QuaternionError(Q(170 * M_PI / 180, Eigen::Vector3d::UnitZ()), Q(-170 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(e2.z(), -std::sin(10 * M_PI / 180), 1e-12);
}

TEST(QuaternionError, EquationOneConverges) {
  // Integrating omega = -K_o e_o (equation 1 with omega_d = 0) brings any orientation to the desired one.
  Eigen::Quaterniond q = Q(2.5, Eigen::Vector3d(1, 2, 3));
  const Eigen::Quaterniond q_d = Q(-1.0, Eigen::Vector3d(0, 1, -1));
  const double K = 5, dt = 1e-3;
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3d w = -K * QuaternionError(q, q_d);
    q = (Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.norm() > 0 ? w.normalized() : w)) * q).normalized();
  }
  EXPECT_LT(q.angularDistance(q_d), 1e-6);
}

TEST(LocalPitchRoll, SignsOfTable1) {
  // z_P points into the object. +beta (about y_P) moves the -x_P side (E8) deeper, +gamma (about x_P) the +y_P
  // side (E7) deeper.
  const double a = 0.1;
  EXPECT_GT((LocalPitchRoll(a, 0) * Eigen::Vector3d(-1, 0, 0)).z(), 0.09);
  EXPECT_LT((LocalPitchRoll(a, 0) * Eigen::Vector3d(1, 0, 0)).z(), -0.09);
  EXPECT_GT((LocalPitchRoll(0, a) * Eigen::Vector3d(0, 1, 0)).z(), 0.09);
  EXPECT_LT((LocalPitchRoll(0, a) * Eigen::Vector3d(0, -1, 0)).z(), -0.09);
  EXPECT_NEAR((LocalPitchRoll(0.2, 0.3) - Eigen::Matrix3d(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                                          Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())))
                  .norm(),
              0, 1e-15);
}

}  // namespace
}  // namespace palpate
