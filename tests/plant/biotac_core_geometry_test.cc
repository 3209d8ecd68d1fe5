#include "plant/biotac_core_geometry.h"

#include <cmath>

#include <gtest/gtest.h>

namespace palpate {
namespace {

// Electrodes of ../shared/data/biotac/electrodes.csv (rows 1-19, mm): position and normal.
struct Electrode {
  double x, y, z, nx, ny, nz;
};
const Electrode kElectrodes[19] = {{0.993, -4.855, -1.116, 0.196, -0.956, -0.22},
                                   {-2.7, -3.513, -3.67, 0, -0.692, -0.722},
                                   {-6.2, -3.513, -3.67, 0, -0.692, -0.722},
                                   {-8.0, -4.956, -1.116, 0, -0.976, -0.22},
                                   {-10.5, -3.513, -3.67, 0, -0.692, -0.722},
                                   {-13.4, -4.956, -1.116, 0, -0.976, -0.22},
                                   {4.763, 0.0, -2.33, 0.5, 0, -0.866},
                                   {3.031, -1.95, -3.33, 0.5, 0, -0.866},
                                   {3.031, 1.95, -3.33, 0.5, 0, -0.866},
                                   {1.299, 0.0, -4.33, 0.5, 0, -0.866},
                                   {0.993, 4.855, -1.116, 0.196, 0.956, -0.22},
                                   {-2.7, 3.513, -3.67, 0, 0.692, -0.722},
                                   {-6.2, 3.513, -3.67, 0, 0.692, -0.722},
                                   {-8.0, 4.956, -1.116, 0, 0.976, -0.22},
                                   {-10.5, 3.513, -3.67, 0, 0.692, -0.722},
                                   {-13.4, 4.956, -1.116, 0, 0.976, -0.22},
                                   {-2.8, 0.0, -5.08, 0, 0, -1},
                                   {-9.8, 0.0, -5.08, 0, 0, -1},
                                   {-13.6, 0.0, -5.08, 0, 0, -1}};

TEST(BioTacCoreGeometryTest, EveryElectrodeLiesOnTheCoreWithItsNormal) {
  const BioTacCoreGeometry core;
  for (int e = 0; e < 19; ++e) {
    const Electrode& el = kElectrodes[e];
    const Eigen::Vector3d p = 1e-3 * Eigen::Vector3d(el.x, el.y, el.z);
    const Eigen::Vector3d n_csv = Eigen::Vector3d(el.nx, el.ny, el.nz).normalized();
    // The csv rounds positions to ~1 um and normals to 3 digits.
    EXPECT_LT(std::abs(core.SignedDistance(p)), 0.02e-3) << "E" << e + 1;
    EXPECT_GT(core.Normal(p).dot(n_csv), std::cos(0.02)) << "E" << e + 1;
  }
}

TEST(BioTacCoreGeometryTest, FacetIsFlatOverAllOfE7ToE10) {
  // The prototype's pitfall: with a plain hemisphere cut, E7 is off the flat. Here a 0.5 mm disc around each of
  // E7-E10 lies exactly on the plane n.p = 4.399 mm with the facet normal.
  const BioTacCoreGeometry core;
  const Eigen::Vector3d n = Eigen::Vector3d(0.5, 0, -0.866).normalized();
  const Eigen::Vector3d y_P(0.866, 0, 0.5), x_P(0, 1, 0);
  for (int e = 6; e < 10; ++e) {
    const Eigen::Vector3d c = 1e-3 * Eigen::Vector3d(kElectrodes[e].x, kElectrodes[e].y, kElectrodes[e].z);
    for (int k = 0; k < 8; ++k) {
      const double a = k * 3.14159265358979 / 4;
      const Eigen::Vector3d p = c + 0.45e-3 * (std::cos(a) * x_P + std::sin(a) * y_P);
      Eigen::Vector3d normal;
      const Eigen::Vector3d s = core.ClosestPoint(p, &normal);
      EXPECT_NEAR(n.dot(s), 4.399e-3 / n.norm() * n.norm(), 2e-6) << "E" << e + 1 << " k " << k;
      EXPECT_GT(normal.dot(n), 1.0 - 1e-6) << "E" << e + 1 << " k " << k;
    }
  }
}

TEST(BioTacCoreGeometryTest, ClosestPointIsOnTheSurfaceAlongTheNormal) {
  const BioTacCoreGeometry core;
  const Eigen::Vector3d queries[] = {
      {0.008, 0.001, 0.002}, {-0.005, 0.0, -0.0075}, {0.003, 0.0, -0.006}, {-0.012, 0.004, 0.004}, {0.0, 0.0, -0.004}};
  for (const Eigen::Vector3d& q : queries) {
    Eigen::Vector3d n;
    const Eigen::Vector3d s = core.ClosestPoint(q, &n);
    EXPECT_LT(std::abs(core.ImplicitValue(s)), 1e-12);
    const Eigen::Vector3d d = q - s;
    EXPECT_LT((d - d.dot(n) * n).norm(), 1e-9);
  }
  // On the plain cylinder far from the facet the closest point is radial.
  EXPECT_NEAR(core.SignedDistance(Eigen::Vector3d(-0.010, 0.0, 0.007)), 0.007 - 5.08e-3, 1e-9);
}

TEST(BioTacCoreGeometryTest, MeshHasTheRequestedSizeAndTheRightAreas) {
  const BioTacCoreGeometry core;
  for (int target : {200, 800, 2000}) {
    SkinMeshOptions opt;
    opt.num_patches = target;
    opt.max_normal_z = 1.0;  // whole surface: compare with the analytic capsule area
    const auto mesh = core.MakeSkinMesh(opt);
    EXPECT_NEAR(mesh->num_patches(), target, 0.03 * target);
    const double R = 5.08e-3, L = opt.shaft_coverage, H = 1.6e-3;
    // The facet removes a cap and the bump adds a little: the total stays within 3% of the capsule's area.
    const double A_capsule = 2 * M_PI * R * R + 2 * M_PI * R * L;
    EXPECT_NEAR(mesh->area.sum(), A_capsule, 0.03 * A_capsule) << target;
    const double A_outer = 2 * M_PI * (R + H) * (R + H) + 2 * M_PI * (R + H) * L;
    EXPECT_NEAR(mesh->outer_area.sum(), A_outer, 0.04 * A_outer) << target;
    int folded = 0;
    for (int i = 0; i < mesh->num_patches(); ++i) {
      EXPECT_LT(std::abs(core.ImplicitValue(mesh->position.col(i))), 1e-9);
      EXPECT_NEAR(mesh->normal.col(i).norm(), 1.0, 1e-9);
      if (mesh->outer_area[i] < 0.5 * mesh->area[i]) ++folded;
    }
    // Only the narrow concave blend at the facet's distal rim folds the 1.6 mm offset.
    EXPECT_LE(folded, std::max(2, mesh->num_patches() / 100)) << target;
  }
  // Default coverage leaves out the dorsal side.
  const auto mesh = core.MakeSkinMesh();
  EXPECT_NEAR(mesh->num_patches(), 800, 24);
  EXPECT_LE(mesh->normal.row(2).maxCoeff(), 0.6);
}

TEST(BioTacCoreGeometryTest, BadParametersThrowWithTheirName) {
  BioTacCoreGeometry::Params p;
  p.core_radius = -1;
  try {
    BioTacCoreGeometry g(p);
    FAIL();
  } catch (const std::invalid_argument& e) { EXPECT_NE(std::string(e.what()).find("core_radius"), std::string::npos); }
  SkinMeshOptions o;
  o.num_patches = 3;
  EXPECT_THROW(BioTacCoreGeometry().MakeSkinMesh(o), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
