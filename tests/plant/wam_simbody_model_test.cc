// WamSimbodyModel (plant/wam_simbody_model.h): the Simbody WAM built from a WamConfig: its bodies and named frames,
// link poses that are the DH chain computed here by hand, gravity body forces that are m g at each centre of mass,
// the Eigen <-> SimTK conversions and a massless link refused.
#include "plant/wam_simbody_model.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace palpate {
namespace {

std::vector<std::string> FrameNames(const WamSimbodyModel& m) {
  std::vector<std::string> names;
  for (const auto& f : m.frames()) names.push_back(f.name);
  return names;
}

TEST(WamSimbodyModelTest, BodiesAndFramesWithAndWithoutTheHand) {
  WamConfig c = DefaultWamConfig();
  c.include_hand = true;
  const WamSimbodyModel with(c);
  EXPECT_EQ(with.matter().getNumMobilities(), 7);  // the tool bodies are welded
  EXPECT_EQ(with.matter().getNumBodies(), 1 + 7 + static_cast<int>(WamToolBodies(c).size()));
  EXPECT_EQ(FrameNames(with), (std::vector<std::string>{"base", "link1", "link2", "link3", "link4", "link5", "link6",
                                                        "link7", "hand", "finger_tip", "biotac", "facet"}));
  EXPECT_NE(with.biotac_body(), SimTK::GroundIndex);
  c.include_hand = false;
  const WamSimbodyModel bare(c);
  EXPECT_EQ(bare.frames().size(), 8u);
  EXPECT_EQ(bare.biotac_body(), SimTK::GroundIndex);
}

// X_{i-1,i} = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i) (standard DH), from the base.
std::vector<Eigen::Isometry3d> DhChain(const WamConfig& c, const Eigen::Matrix<double, 7, 1>& q) {
  std::vector<Eigen::Isometry3d> X(7);
  Eigen::Isometry3d X_0i = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    X_0i.rotate(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()));
    X_0i.translate(Eigen::Vector3d(c.dh[i].a, 0, c.dh[i].d));
    X_0i.rotate(Eigen::AngleAxisd(c.dh[i].alpha, Eigen::Vector3d::UnitX()));
    X[i] = X_0i;
  }
  return X;
}

TEST(WamSimbodyModelTest, LinkPosesAreTheDhChain) {
  const WamConfig c = DefaultWamConfig();
  WamSimbodyModel model(c);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 7, 1> q;
    for (int j = 0; j < 7; ++j) q[j] = c.q_min[j] + u(rng) * (c.q_max[j] - c.q_min[j]);
    for (int j = 0; j < 7; ++j) model.state().updQ()[j] = q[j];
    model.system().realize(model.state(), SimTK::Stage::Position);
    const std::vector<Eigen::Isometry3d> X = DhChain(c, q);
    for (int i = 0; i < 7; ++i) {
      const Eigen::Isometry3d X_sim = ToEigen(model.link(i).getBodyTransform(model.state()));
      worst = std::max(worst, (X_sim.matrix() - X[i].matrix()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(WamSimbodyModelTest, GravityBodyForcesAreMgAtEachCentreOfMass) {
  WamConfig c = DefaultWamConfig();
  WamSimbodyModel model(c);
  for (int j = 0; j < 7; ++j) model.state().updQ()[j] = 0.3 * (j + 1) - 1.0;
  model.system().realize(model.state(), SimTK::Stage::Position);
  SimTK::Vector_<SimTK::SpatialVec> f;
  model.CalcGravityBodyForces(f);
  ASSERT_EQ(f.size(), model.matter().getNumBodies());
  EXPECT_EQ(f[0][1].norm(), 0.0);  // Ground
  double total_mass = 0, total_force_z = 0;
  for (int b = 1; b < f.size(); ++b) {
    const SimTK::MobilizedBody& body = model.matter().getMobilizedBody(SimTK::MobilizedBodyIndex(b));
    const double m = body.getBodyMass(model.state());
    total_mass += m;
    total_force_z += f[b][1][2];
    EXPECT_NEAR(f[b][1][2], -m * c.gravity, 1e-12);
    EXPECT_EQ(f[b][1][0], 0.0);
    // The moment about the body origin: (R p_com) x m g, so it is perpendicular to gravity.
    EXPECT_NEAR(f[b][0][2], 0.0, 1e-12);
  }
  double config_mass = 0;
  for (const auto& l : c.links) config_mass += l.mass;
  for (const auto& t : WamToolBodies(c)) config_mass += t.inertia.mass;
  EXPECT_NEAR(total_mass, config_mass, 1e-12);
  EXPECT_NEAR(total_force_z, -config_mass * c.gravity, 1e-10);
}

TEST(WamSimbodyModelTest, ConversionsRoundTripAndShiftInertiaToTheOrigin) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Eigen::Isometry3d back = ToEigen(ToSimTK(X));
  EXPECT_LT((back.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  // A point mass of 2 kg at (0.1, 0, 0): about the origin Ixx = 0, Iyy = Izz = m x^2 = 0.02.
  RigidBodyParameters point;
  point.mass = 2.0;
  point.p_com = Eigen::Vector3d(0.1, 0, 0);
  point.I_com = Eigen::Matrix3d::Zero();
  const SimTK::MassProperties mp = ToSimTK(point);
  EXPECT_EQ(mp.getMass(), 2.0);
  EXPECT_NEAR(mp.getMassCenter()[0], 0.1, 1e-15);
  const SimTK::Vec3 moments = mp.calcInertia().getMoments();  // about the body origin
  EXPECT_NEAR(moments[0], 0.0, 1e-15);
  EXPECT_NEAR(moments[1], 0.02, 1e-15);
  EXPECT_NEAR(moments[2], 0.02, 1e-15);
}

TEST(WamSimbodyModelTest, AMasslessLinkIsRefusedNamingIt) {
  WamConfig c = DefaultWamConfig();
  c.links[3].mass = 0.0;
  try {
    WamSimbodyModel model(c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WamConfig.links[3].mass must be > 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace palpate
