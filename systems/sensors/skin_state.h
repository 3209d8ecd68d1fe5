#pragma once
// The skin state: what the plant's distributed skin contact (plant/skin_contact.h) hands the BioTac sensor model
// (systems/sensors/biotac_sensor.h). It lives in systems/ so the sensor model needs nothing of plant/.
// SI units; positions and directions in the BioTac frame B of docs/conventions.md (+x toward the tip, -z toward
// the pad).

#include <memory>
#include <vector>

#include <Eigen/Core>

namespace palpate {

/// The fixed geometry of the skin patches over the rigid core, in frame B. Shared (never copied) between the plant
/// and every copy of a SkinState.
struct SkinMesh {
  int num_patches() const { return static_cast<int>(area.size()); }
  Eigen::Matrix3Xd position;   ///< patch centre on the core surface (m), frame B
  Eigen::Matrix3Xd normal;     ///< outward unit normal of the core at the patch, frame B
  Eigen::VectorXd area;        ///< patch area on the core surface (m^2)
  Eigen::VectorXd outer_area;  ///< patch area on the undeformed outer skin surface (m^2), where objects press; larger
                               ///< than `area` on the curved parts (empty: taken equal to `area`)
  /// Optional sub-patch quadrature on the outer skin, with which the contact integrates partial contact of a patch:
  /// column/entry i * quadrature_points + j is point j of patch i: its offset from the patch's outer point (m,
  /// frame B), its outer-skin normal, and its weight (the weights of a patch sum to 1). 0 points: one per patch.
  int quadrature_points = 0;
  Eigen::Matrix3Xd quadrature_offset;
  Eigen::Matrix3Xd quadrature_normal;
  Eigen::VectorXd quadrature_weight;
  double fluid_gap = 1.0e-3;       ///< undeformed fluid gap g0 between skin and core (m)
  double skin_thickness = 0.6e-3;  ///< elastomer thickness over the gap (m); g0 + this = outer radius - core radius
};

/// The deformation of the skin at one instant.
struct SkinState {
  std::shared_ptr<const SkinMesh> mesh;
  Eigen::VectorXd compression;       ///< per patch: inward displacement of the skin toward the core (m), >= 0
  Eigen::VectorXd contact_pressure;  ///< per patch: object-on-skin pressure (Pa), >= 0
  double fluid_pressure = 0.0;       ///< gauge pressure of the sealed fluid (Pa)
  double displaced_volume = 0.0;     ///< fluid volume pushed out of the compressed patches (m^3)
  Eigen::Vector3d shear_displacement = Eigen::Vector3d::Zero();  ///< lumped tangential skin displacement over the
                                                                 ///< core (m), frame B
  Eigen::Vector3d shear_velocity = Eigen::Vector3d::Zero();      ///< its rate (m/s), frame B
  bool sticking = true;            ///< lumped friction state: true while the skin sticks to the object
  double contact_area = 0.0;       ///< area of patches in contact (m^2)
  double object_effusivity = 0.0;  ///< thermal effusivity of the touched object, sqrt(k rho c) (W s^0.5 / m^2 K)
  double object_temperature_K = 295.15;

  /// Sizes the per-patch vectors for mesh (allocates: call once, not in a step).
  void Resize(std::shared_ptr<const SkinMesh> m) {
    mesh = std::move(m);
    compression.setZero(mesh->num_patches());
    contact_pressure.setZero(mesh->num_patches());
  }
};

}  // namespace palpate
