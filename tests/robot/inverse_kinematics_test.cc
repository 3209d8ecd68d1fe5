// SolveInverseKinematics on the WAM, and the stored pressing pose WamPressingPose() against its defining property.
#include "systems/robot/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

Eigen::VectorXd Vec(const std::array<double, 7>& a) { return Eigen::Map<const Eigen::VectorXd>(a.data(), 7); }

TEST(InverseKinematicsTest, ReachesAPoseOfAKnownConfigurationFromAPerturbedSeed) {
  const WamConfig c = DefaultWamConfig();
  DhRobotModel model(c);
  Eigen::VectorXd q_true(7);
  q_true << 0.3, 0.9, -0.4, 1.8, 0.5, -0.7, 0.9;
  model.SetState(q_true, Eigen::VectorXd::Zero(7));
  const int facet = model.FrameIndex("facet");
  const Eigen::Isometry3d target = model.CalcFramePose(facet);
  IkOptions o;
  o.q_min = Vec(c.q_min);
  o.q_max = Vec(c.q_max);
  const Eigen::VectorXd seed = q_true + Eigen::VectorXd::Constant(7, 0.15);
  const IkResult r = SolveInverseKinematics(model, facet, target, seed, o);
  ASSERT_TRUE(r.converged) << r.rotation_error << " " << r.position_error;
  model.SetState(r.q, Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X = model.CalcFramePose(facet);
  EXPECT_LT((X.translation() - target.translation()).norm(), 1e-10);
  EXPECT_LT((X.linear() - target.linear()).norm(), 1e-10);
}

TEST(InverseKinematicsTest, PressingPoseFacesTheFacetDownInFrontOfTheShoulder) {
  const WamConfig c = DefaultWamConfig();
  DhRobotModel model(c);
  const Eigen::VectorXd q = WamPressingPose();
  model.SetState(q, Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X_WP = model.CalcFramePose(model.FrameIndex("facet"));
  // The property: z_P straight down, the facet 0.5 m in front of the shoulder, 0.2 m below it.
  EXPECT_LT((X_WP.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  EXPECT_LT((X_WP.translation() - Eigen::Vector3d(0.5, 0, -0.2)).norm(), 1e-9);
  EXPECT_LT((X_WP.linear() - WamPressingFacetPose().linear()).norm(), 1e-9);
  // Well inside the joint limits, and away from the elbow (q4 = 0) and wrist (q6 = 0) singularities.
  for (int j = 0; j < 7; ++j) {
    EXPECT_GT(q[j] - c.q_min[j], 0.5) << "joint " << j + 1;
    EXPECT_GT(c.q_max[j] - q[j], 0.5) << "joint " << j + 1;
  }
  EXPECT_GT(std::abs(q[3]), 1.0);
  EXPECT_GT(std::abs(q[5]), 0.5);
  Eigen::MatrixXd J(6, 7);
  model.CalcFrameJacobian(model.FrameIndex("facet"), J);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  EXPECT_GT(svd.singularValues()(5), 0.1);
  // And the stored constant is what the IK finds from the documented seed and posture.
  IkOptions o;
  o.q_min = Vec(c.q_min);
  o.q_max = Vec(c.q_max);
  o.q_rest = Eigen::VectorXd(7);
  o.q_rest << 0, 0.8, 0, 1.6, 0, 0.8, 0;
  o.nullspace_gain = 0.3;
  Eigen::VectorXd seed(7);
  seed << 0, 0.5, 0, 2.1, 0, M_PI - 2.6, 0;
  const IkResult r = SolveInverseKinematics(model, model.FrameIndex("facet"), WamPressingFacetPose(), seed, o);
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace palpate
