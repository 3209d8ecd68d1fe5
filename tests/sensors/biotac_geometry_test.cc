#include "systems/sensors/biotac_geometry.h"

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(BioTacGeometryTest, FacetFrameAndNormals) {
  const Eigen::Matrix3d R = BioTacGeometry::R_BP();
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(0.5, 0, -0.866), 1e-3));
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(0.866, 0, 0.5), 1e-3));
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(0, 1, 0), 1e-9));
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(BioTacGeometry::p_BP().isApprox(Eigen::Vector3d(3.031e-3, 0, -3.330e-3), 1e-6));
  for (int i = 0; i < 19; ++i) EXPECT_NEAR(BioTacGeometry::N().col(i).norm(), 1.0, 1e-12);
  // E8 and E9 lie along x_P, E7 and E10 along y_P (the servo pairs), all four in the facet plane.
  const Eigen::Isometry3d X_PB = BioTacGeometry::X_BP().inverse();
  const auto p_P = [&](int k) { return X_PB * BioTacGeometry::electrode_position(BioTacGeometry::Index(k)); };
  EXPECT_NEAR(p_P(8).x(), -1.95e-3, 1e-6);
  EXPECT_NEAR(p_P(9).x(), 1.95e-3, 1e-6);
  EXPECT_NEAR(p_P(7).y(), 2.0e-3, 1e-5);
  EXPECT_NEAR(p_P(10).y(), -2.0e-3, 1e-5);
  for (int k = 7; k <= 10; ++k) EXPECT_NEAR(p_P(k).z(), 0.0, 1e-5);
}

TEST(BioTacGeometryTest, ElectrodeNames) {
  EXPECT_EQ(BioTacGeometry::ElectrodeName(0), "E1");
  EXPECT_EQ(BioTacGeometry::ElectrodeName(16), "E17");
  EXPECT_EQ(BioTacGeometry::ElectrodeIndex("E17"), 16);
  EXPECT_EQ(BioTacGeometry::ElectrodeIndex("e07"), 6);
  EXPECT_THROW(BioTacGeometry::ElectrodeIndex("E20"), std::invalid_argument);
  EXPECT_THROW(BioTacGeometry::ElectrodeIndex("PDC"), std::invalid_argument);
  EXPECT_THROW(BioTacGeometry::ElectrodeName(19), std::out_of_range);
}

}  // namespace
}  // namespace palpate
