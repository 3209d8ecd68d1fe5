#pragma once
// A small synthetic SkinMesh for the sensor tests and the benchmark: a flat grid of patches over the facet (normal
// z_P) and a grid on the ventral side around E17 (normal -z_B). Not the plant's mesh: just enough skin to drive
// the sensor model without the contact solver.

#include <memory>
#include <vector>

#include "systems/sensors/biotac_geometry.h"
#include "systems/sensors/skin_state.h"

namespace palpate::test {

struct SyntheticSkin {
  std::shared_ptr<SkinMesh> mesh;
  std::vector<int> facet;    ///< indices of the facet patches
  std::vector<int> ventral;  ///< indices of the ventral patches
};

/// spacing in m (0.5 mm gives about 500 patches, 0.37 mm about 800). Without the ventral grid the mesh is
/// symmetric about the facet centre (E7/E10 and E8/E9 see mirror-image footprints).
inline SyntheticSkin MakeSyntheticSkin(double spacing = 0.5e-3, bool with_ventral = true) {
  SyntheticSkin s;
  std::vector<Eigen::Vector3d> p, n;
  const Eigen::Isometry3d& X_BP = BioTacGeometry::X_BP();
  const Eigen::Vector3d x_P = X_BP.linear().col(0), y_P = X_BP.linear().col(1), z_P = X_BP.linear().col(2);
  // Facet: x_P in [-4, 4] mm, y_P in [-3.5, 3.5] mm (its proximal edge meets the ventral plane z = -5.08 mm).
  for (double a = -4e-3; a <= 4e-3 + 1e-9; a += spacing) {
    for (double b = -3.5e-3; b <= 3.5e-3 + 1e-9; b += spacing) {
      s.facet.push_back(static_cast<int>(p.size()));
      p.push_back(X_BP.translation() + a * x_P + b * y_P);
      n.push_back(z_P);
    }
  }
  // Ventral side around E17: x in [-7.5, -0.5] mm, y in [-3, 3] mm on z = -5.08 mm.
  for (double x = -7.5e-3; with_ventral && x <= -0.5e-3 + 1e-9; x += spacing) {
    for (double y = -3e-3; y <= 3e-3 + 1e-9; y += spacing) {
      s.ventral.push_back(static_cast<int>(p.size()));
      p.push_back(Eigen::Vector3d(x, y, -5.08e-3));
      n.push_back(Eigen::Vector3d(0, 0, -1));
    }
  }
  auto mesh = std::make_shared<SkinMesh>();
  const int np = static_cast<int>(p.size());
  mesh->position.resize(3, np);
  mesh->normal.resize(3, np);
  mesh->area = Eigen::VectorXd::Constant(np, spacing * spacing);
  for (int j = 0; j < np; ++j) {
    mesh->position.col(j) = p[j];
    mesh->normal.col(j) = n[j];
  }
  s.mesh = mesh;
  return s;
}

/// A SkinState on skin's mesh at rest (no compression, no pressure).
inline SkinState RestingState(const SyntheticSkin& skin) {
  SkinState state;
  state.Resize(skin.mesh);
  return state;
}

}  // namespace palpate::test
