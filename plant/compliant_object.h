#pragma once
// The objects the BioTac presses (the seed paper's aluminium plate and rubber slabs, plus a sphere, a cylinder and
// a slab with a buried rigid lump, the paper's "next steps"). Each is an elastic (Winkler) foundation: the pressure
// at a point of its surface is p = k w for an indentation w, with
//   k = E / ((1 - nu^2) h_eff)
// the foundation that carries what an elastic half-space carries under a flat punch. A rigid punch of radius a on a
// half-space takes 2 a E / (1 - nu^2) per unit depth (Johnson, Contact Mechanics, 3.4); a Winkler disc of radius a
// takes pi a^2 k; the two agree for h_eff = pi a / 2. An h_eff of about 1.2x the contact radius (about 6 mm for a
// BioTac at 10 N) reproduces the envelopment of soft samples (docs/skin-model.md); a 25.4 mm slab then behaves as a
// half-space. So h_eff = min(contact thickness (default 6 mm), the real thickness of material under the surface),
// and 6 mm matches the flat punch of radius 3.8 mm, the hard samples' contact at mid force.
// The constrained (oedometric) modulus E (1 - nu) / ((1 + nu)(1 - 2 nu)) is not used: it describes a layer that
// cannot bulge sideways, right for a layer much thinner than the contact, not for an inch-thick slab under a
// fingertip, and for nearly incompressible rubbers (nu 0.49) it is several times stiffer than the half-space. This
// foundation indents neoprene 0.4 mm, 30A 0.9 mm, 50 00 3.0 mm and 30 00 4.5 mm with the facet pressed normal at
// 10 N (tests/plant/skin_contact_press_test.cc, FiveMaterialsOrderAsInThePaper), the scale of the materials' Hertz
// estimate. Aluminium gets k ~ 1.3e13 Pa/m: huge but finite, so the same series solve treats it as rigid without a
// special case.
// Objects are static in W; their pose X_WO is what the controllers are never told.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plant/materials.h"

namespace palpate {

/// Default effective foundation thickness h_eff (m): about 1.2x a 5 mm contact radius (docs/skin-model.md).
inline constexpr double kDefaultContactThickness = 6.0e-3;
/// The seed paper's samples are one inch thick.
inline constexpr double kDefaultSlabThickness = 25.4e-3;

/// Winkler stiffness per unit area (Pa/m), E / ((1 - nu^2) h), for modulus E (Pa), Poisson nu and effective
/// thickness h (m): the half-space's flat-punch stiffness for a contact of radius 2 h / pi (see above).
double WinklerStiffness(double youngs_modulus, double poisson_ratio, double thickness);

/// What an object reports for one query point Q (given in O).
struct ObjectContactPoint {
  double depth = 0.0;  ///< penetration of Q below the surface along normal_O (m); <0 outside
  Eigen::Vector3d normal_O = Eigen::Vector3d::UnitZ();  ///< outward unit surface normal at the foot of Q, frame O
  double stiffness = 0.0;                               ///< local foundation stiffness k (Pa/m)
};

/// An elastic object at a fixed pose X_WO, made of one material. Queries are const, allocation-free, thread-safe.
class CompliantObject {
 public:
  virtual ~CompliantObject() = default;

  const Material& material() const { return material_; }
  const Eigen::Isometry3d& X_WO() const { return X_WO_; }
  void set_X_WO(const Eigen::Isometry3d& X_WO) { X_WO_ = X_WO; }
  /// h_eff (m) far from any buried feature.
  double effective_thickness() const { return h_eff_; }
  /// k of the bulk (Pa/m), for h_eff.
  double foundation_stiffness() const { return k_; }
  /// Short name of the shape ("slab", "sphere", ...), for messages.
  virtual const char* shape_name() const = 0;

  /// Penetration, normal and local stiffness for the point p_OQ (in O). The depth must change by no more than the
  /// query point moves, |depth(p) - depth(q)| <= |p - q| (a signed distance to the surface, or to its tangent plane,
  /// as for every object here): SkinContact relies on it to rule out a whole cluster of patches with one query at
  /// the cluster's centre.
  virtual ObjectContactPoint CalcContactPoint(const Eigen::Vector3d& p_OQ) const = 0;

 protected:
  /// Throws std::invalid_argument (naming `what`) unless the material is usable and h_eff > 0.
  CompliantObject(const char* what, Material material, const Eigen::Isometry3d& X_WO, double h_eff);

 private:
  Material material_;
  Eigen::Isometry3d X_WO_;
  double h_eff_;
  double k_;
};

/// A slab of given thickness whose top surface is the plane z_O = 0 (material below, outward normal +z_O), of
/// unbounded lateral extent. h_eff = min(contact_thickness, thickness).
class CompliantSlab : public CompliantObject {
 public:
  explicit CompliantSlab(Material material, const Eigen::Isometry3d& X_WO = Eigen::Isometry3d::Identity(),
                         double thickness = kDefaultSlabThickness, double contact_thickness = kDefaultContactThickness);
  double thickness() const { return thickness_; }
  const char* shape_name() const override { return "slab"; }
  ObjectContactPoint CalcContactPoint(const Eigen::Vector3d& p_OQ) const override;

 private:
  double thickness_;
};

/// The seed paper's aluminium plate: a slab of aluminium, effectively rigid against the fingertip.
class AluminumPlate : public CompliantSlab {
 public:
  explicit AluminumPlate(const Eigen::Isometry3d& X_WO = Eigen::Isometry3d::Identity(),
                         double thickness = kDefaultSlabThickness);
  const char* shape_name() const override { return "aluminum plate"; }
};

/// A solid sphere of given radius centred at O. h_eff = min(contact_thickness, radius).
class CompliantSphere : public CompliantObject {
 public:
  CompliantSphere(Material material, double radius, const Eigen::Isometry3d& X_WO = Eigen::Isometry3d::Identity(),
                  double contact_thickness = kDefaultContactThickness);
  double radius() const { return radius_; }
  const char* shape_name() const override { return "sphere"; }
  ObjectContactPoint CalcContactPoint(const Eigen::Vector3d& p_OQ) const override;

 private:
  double radius_;
};

/// A solid circular cylinder of given radius whose axis is the x_O axis (unbounded length).
/// h_eff = min(contact_thickness, radius).
class CompliantCylinder : public CompliantObject {
 public:
  CompliantCylinder(Material material, double radius, const Eigen::Isometry3d& X_WO = Eigen::Isometry3d::Identity(),
                    double contact_thickness = kDefaultContactThickness);
  double radius() const { return radius_; }
  const char* shape_name() const override { return "cylinder"; }
  ObjectContactPoint CalcContactPoint(const Eigen::Vector3d& p_OQ) const override;

 private:
  double radius_;
};

/// A slab (top z_O = 0) with a rigid sphere of radius r buried with its centre at (x, y, -depth) in O. The elastic
/// material between a surface point and the lump is thinner than h_eff near the lump, so the foundation there is
/// stiffer: the local thickness is the smooth minimum (p-norm, p = 4) of h_eff and the distance D from the surface
/// point to the lump's surface, D = sqrt(rho^2 + depth^2) - r. Smooth everywhere, D = depth - r right above it.
class SlabWithBuriedLump : public CompliantSlab {
 public:
  SlabWithBuriedLump(Material material, double lump_radius, double lump_depth,
                     const Eigen::Vector2d& lump_xy = Eigen::Vector2d::Zero(),
                     const Eigen::Isometry3d& X_WO = Eigen::Isometry3d::Identity(),
                     double thickness = kDefaultSlabThickness, double contact_thickness = kDefaultContactThickness);
  double lump_radius() const { return lump_radius_; }
  double lump_depth() const { return lump_depth_; }
  const char* shape_name() const override { return "slab with buried lump"; }
  ObjectContactPoint CalcContactPoint(const Eigen::Vector3d& p_OQ) const override;
  /// Local effective thickness above the surface point (x, y) of O (m).
  double LocalThickness(double x, double y) const;

 private:
  double lump_radius_;
  double lump_depth_;
  Eigen::Vector2d lump_xy_;
};

}  // namespace palpate
