#include "plant/compliant_object.h"

#include <cmath>

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(CompliantObjectTest, WinklerStiffnessIsTheFlatPunchOnAHalfSpace) {
  // k = E / ((1 - nu^2) h).
  EXPECT_NEAR(WinklerStiffness(1e6, 0.3, 0.01), 1e6 / (0.91 * 0.01), 1e-6);
  EXPECT_NEAR(WinklerStiffness(0.9e6, 0.49, 0.006), 0.9e6 / ((1.0 - 0.49 * 0.49) * 0.006), 1e-6);
  // A Winkler disc of radius a = 2 h / pi carries what a rigid flat punch of that radius carries on a half-space,
  // 2 a E / (1 - nu^2) per metre of depth (Johnson 1985, eq. 3.36 integrated).
  const double E = 0.08e6, nu = 0.49, h = 6e-3, a = 2.0 * h / M_PI;
  EXPECT_NEAR(M_PI * a * a * WinklerStiffness(E, nu, h), 2.0 * a * E / (1.0 - nu * nu), 1e-9);
}

TEST(CompliantObjectTest, SlabReportsDepthAlongItsNormal) {
  const CompliantSlab slab(MaterialByName("polyurethane_30a"));
  EXPECT_DOUBLE_EQ(slab.thickness(), 25.4e-3);
  EXPECT_DOUBLE_EQ(slab.effective_thickness(), 6e-3);  // a 25.4 mm slab acts as a half-space: h_eff = 6 mm
  const ObjectContactPoint c = slab.CalcContactPoint(Eigen::Vector3d(0.3, -2.0, -1.5e-3));
  EXPECT_DOUBLE_EQ(c.depth, 1.5e-3);
  EXPECT_EQ(c.normal_O, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(c.stiffness, WinklerStiffness(0.9e6, 0.49, 6e-3), 1e-6);
  EXPECT_LT(slab.CalcContactPoint(Eigen::Vector3d(0, 0, 1e-3)).depth, 0.0);
  // A thin sheet on a rigid table: h_eff is its thickness.
  const CompliantSlab thin(MaterialByName("polyurethane_30a"), Eigen::Isometry3d::Identity(), 2e-3);
  EXPECT_NEAR(thin.foundation_stiffness(), 3.0 * slab.foundation_stiffness(), 1e-6 * slab.foundation_stiffness());
}

TEST(CompliantObjectTest, AluminumPlateIsEffectivelyRigid) {
  const AluminumPlate plate;
  const CompliantSlab rubber(MaterialByName("polyurethane_30oo"));
  EXPECT_GT(plate.foundation_stiffness(), 1e13);  // 10 N over 50 mm^2 indents it by ~1e-8 m
  EXPECT_GT(plate.foundation_stiffness() / rubber.foundation_stiffness(), 1e5);
  EXPECT_EQ(plate.material().name, "aluminum");
}

TEST(CompliantObjectTest, SphereAndCylinderDepthAndNormal) {
  const CompliantSphere sphere(MaterialByName("neoprene_50a"), 0.02);
  const ObjectContactPoint s = sphere.CalcContactPoint(Eigen::Vector3d(0.0, 0.0099, 0.0099 * std::sqrt(3.0)));
  EXPECT_NEAR(s.depth, 0.02 - 0.0198, 1e-12);
  EXPECT_NEAR(s.normal_O.dot(Eigen::Vector3d(0, 0.5, std::sqrt(3.0) / 2)), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(sphere.effective_thickness(), 6e-3);
  const CompliantCylinder cyl(MaterialByName("neoprene_50a"), 0.004);
  const ObjectContactPoint c = cyl.CalcContactPoint(Eigen::Vector3d(0.7, 0.0, 0.0035));
  EXPECT_NEAR(c.depth, 0.0005, 1e-12);
  EXPECT_NEAR(c.normal_O.z(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(cyl.effective_thickness(), 4e-3);  // thinner than 6 mm: its radius
  EXPECT_THROW(CompliantSphere(MaterialByName("neoprene_50a"), -1.0), std::invalid_argument);
}

TEST(CompliantObjectTest, BuriedLumpStiffensThePatchesAboveIt) {
  // A 4 mm radius lump whose top is 2 mm under the surface of a 50 00 slab.
  const SlabWithBuriedLump slab(MaterialByName("polyurethane_50oo"), 4e-3, 6e-3, Eigen::Vector2d(0.01, 0.0));
  const double k_far = slab.CalcContactPoint(Eigen::Vector3d(-0.03, 0.0, -1e-3)).stiffness;
  const double k_above = slab.CalcContactPoint(Eigen::Vector3d(0.01, 0.0, -1e-3)).stiffness;
  const double k_side = slab.CalcContactPoint(Eigen::Vector3d(0.01, 0.005, -1e-3)).stiffness;
  EXPECT_NEAR(k_far, slab.foundation_stiffness(), 1e-3 * k_far);
  // Above: h_local = (6^-4 + 2^-4)^-1/4 mm = 1.99 mm, so about 3x stiffer.
  EXPECT_NEAR(k_above / k_far, 6.0 / 1.9938, 0.01);
  EXPECT_GT(k_above, k_side);
  EXPECT_GT(k_side, k_far);
  // Depth and normal are those of the plain slab.
  EXPECT_DOUBLE_EQ(slab.CalcContactPoint(Eigen::Vector3d(0.01, 0.0, -1e-3)).depth, 1e-3);
  EXPECT_THROW(SlabWithBuriedLump(MaterialByName("polyurethane_50oo"), 4e-3, 3e-3), std::invalid_argument);
}

TEST(CompliantObjectTest, PoseIsKeptAndBadMaterialThrows) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  CompliantSlab slab(MaterialByName("aluminum"), X);
  EXPECT_EQ(slab.X_WO().translation(), X.translation());
  Material bad = MaterialFromModulus(1.0);
  bad.poisson_ratio = 0.5;
  EXPECT_THROW(CompliantSlab{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace palpate
